//! The lab as the variants run it: a real `Lab` with one change (another fragment
//! shader file, a material value, a program of our own), drawn into our targets.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use anyhow::Result;
use common::glow;
use common::{Options, Step};
use lab_render::Lab;

use super::images::CodeImage;
use super::targets::{ColourFormat, Target};
use super::timing::Contender;

/// The lab's window size: every measurement is at this size.
pub const WIDTH: u32 = 960;
pub const HEIGHT: u32 = 640;

/// A variant shader in `xtask/shaders/tradeoffs/`.
pub fn variant_shader(file: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("shaders/tradeoffs")
        .join(file)
}

/// The lab for `step` at the lab's size, with another fragment shader if given.
pub fn lab(gl: &Arc<glow::Context>, step: Step, fragment_shader: Option<PathBuf>) -> Result<Lab> {
    let options = Options {
        fragment_shader,
        ..Options::with_size(WIDTH, HEIGHT)
    };
    let mut lab = Lab::new(gl, step, &options)?;
    lab.messages.clear();
    Ok(lab)
}

/// Draws one frame of `lab` into `target`.
pub fn draw(gl: &Arc<glow::Context>, lab: &mut Lab, target: &Target) {
    target.bind(gl);
    lab.render(gl, target.viewport());
}

/// One frame into a new target of `format`, `width`×`height`, read back as codes.
pub fn render(
    gl: &Arc<glow::Context>,
    lab: &mut Lab,
    format: ColourFormat,
    width: u32,
    height: u32,
) -> Result<CodeImage> {
    let target = Target::new(gl, width, height, format, 0)?;
    draw(gl, lab, &target);
    let image = match format {
        ColourFormat::Float32 => CodeImage::from_linear_f32(width, height, &target.read_linear(gl)),
        _ => CodeImage::from_bytes(width, height, &target.read_codes(gl)),
    };
    report_messages(lab);
    Ok(image)
}

/// One exact (RGBA32F) frame at the lab's size, as unrounded codes.
pub fn render_exact(gl: &Arc<glow::Context>, lab: &mut Lab) -> Result<CodeImage> {
    render(gl, lab, ColourFormat::Float32, WIDTH, HEIGHT)
}

/// A uniform the variant's shader reads and nobody set is a broken measurement.
pub fn report_messages(lab: &mut Lab) {
    for message in lab.messages.drain(..) {
        eprintln!("{}: {message}", lab.step.name);
    }
}

/// A contender that draws `lab` into its own target of `format` at the lab's size, as
/// the window would (an SRGB8 framebuffer unless the variant needs another).
pub fn contender<'a>(
    gl: &Arc<glow::Context>,
    lab: &'a mut Lab,
    format: ColourFormat,
) -> Result<(Contender<'a>, Target)> {
    let target = Target::new(gl, WIDTH, HEIGHT, format, 0)?;
    let framebuffer_copy = TargetHandle::of(&target);
    let contender: Contender<'a> = Box::new(move |gl| {
        framebuffer_copy.bind(gl);
        lab.render(gl, framebuffer_copy.viewport);
    });
    Ok((contender, target))
}

/// The bits of a target a contender needs, so the target itself can be deleted later
/// by its owner.
#[derive(Clone, Copy)]
pub struct TargetHandle {
    framebuffer: glow::Framebuffer,
    pub viewport: [i32; 4],
}

impl TargetHandle {
    pub fn of(target: &Target) -> TargetHandle {
        TargetHandle {
            framebuffer: target.framebuffer(),
            viewport: target.viewport(),
        }
    }

    pub fn bind(&self, gl: &Arc<glow::Context>) {
        use common::glow::HasContext;
        // SAFETY: the target's framebuffer, made on this context and alive as long as it.
        unsafe { gl.bind_framebuffer(glow::FRAMEBUFFER, Some(self.framebuffer)) };
    }
}
