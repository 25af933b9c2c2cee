//! Headless renders of the steps, with the uniforms each linked program reads.

use std::collections::BTreeSet;

use anyhow::{Context as _, Result};
use common::{Options, Step};
use lab_render::headless::HeadlessContext;
use lab_render::Lab;

/// One GL context for all the renders of a handout.
pub struct Renderer {
    context: HeadlessContext,
}

/// A rendered frame and what the program told us about itself.
pub struct Render {
    pub image: image::RgbImage,
    /// Every uniform the linker kept, vertex and fragment shader together.
    pub active_uniforms: BTreeSet<String>,
    /// Warnings from loading and drawing (e.g. a uniform the shader reads but nobody sets).
    pub messages: Vec<String>,
}

impl Renderer {
    pub fn new() -> Result<Renderer> {
        Ok(Renderer {
            context: HeadlessContext::new()?,
        })
    }

    /// E.g. "llvmpipe (LLVM 15.0.6, 256 bits)".
    pub fn name(&self) -> String {
        self.context.renderer()
    }

    /// One frame of the step with these options, at the size they give.
    pub fn render(&self, step: &Step, options: &Options) -> Result<Render> {
        self.render_then(step, options, |_, _| Ok(()))
            .map(|(render, ())| render)
    }

    /// The step's trade table at these options' view (see `lab_check::trade::table`).
    pub fn trade_rows(
        &self,
        step: &Step,
        options: &Options,
        frames: usize,
    ) -> Result<Vec<lab_check::trade::table::Row>> {
        let gl = &self.context.gl;
        let mut lab = Lab::new(gl, step.clone(), options)
            .with_context(|| format!("cannot load {}", step.name))?;
        let rows = lab_check::trade::table::rows(gl, &mut lab, frames, |_, _| {})
            .with_context(|| format!("{}: the trade table", step.name));
        rows
    }

    /// [`Renderer::render`], then `then` with the lab and its frame, before the lab goes.
    pub fn render_then<T>(
        &self,
        step: &Step,
        options: &Options,
        then: impl FnOnce(&Lab, &image::RgbImage) -> Result<T>,
    ) -> Result<(Render, T)> {
        let gl = &self.context.gl;
        let mut lab = Lab::new(gl, step.clone(), options)
            .with_context(|| format!("cannot load {}", step.name))?;
        let [width, height] = lab.settings.size;
        let image = lab_render::headless::render_srgb(&self.context.gl, &mut lab, width, height)
            .with_context(|| format!("cannot render {}", step.name));
        let result = image.and_then(|image| {
            let then = then(&lab, &image)?;
            let render = Render {
                image,
                active_uniforms: lab.program.active_uniforms().map(String::from).collect(),
                messages: std::mem::take(&mut lab.messages),
            };
            Ok((render, then))
        });
        result
    }
}
