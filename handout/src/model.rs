//! The handout as data: what each step's sheet shows (its files, diffs, images, figures,
//! uniforms, one pixel and the trade table), before any layout. Read from the steps'
//! files here; the images are filled in by [`crate::generate`].

use std::collections::BTreeSet;
use std::path::PathBuf;

use anyhow::{Context as _, Result};
use common::Step;
use lab_check::trade::table::Row;
use lab_scene::cli::Size;

use crate::diff::{diff_steps, StepDiff};
use crate::layout::{Edition, Paper};
use crate::pixel_terms::OnePixel;
use crate::source::{declared_uniforms, StepSource};

/// The image size when none is given: the window's 3:2.
pub const DEFAULT_SIZE: Size = Size {
    width: 640,
    height: 427,
};

/// A rendered image of a step, a file beside the handout.
#[derive(Clone, Debug)]
pub struct Image {
    pub file: String,
    pub caption: String,
    pub width: u32,
    pub height: u32,
}

/// A uniform the step's fragment shader declares and reads.
#[derive(Clone, Debug)]
pub struct Uniform {
    pub glsl_type: String,
    pub name: String,
    /// Not read by the previous step's shader (never set on the first step).
    pub new: bool,
}

/// Everything the handout shows about one step.
#[derive(Clone, Debug)]
pub struct StepPage {
    pub source: StepSource,
    /// The changes since the previous step; none for the first.
    pub diff: Option<StepDiff>,
    pub images: Vec<Image>,
    /// The difference from the previous step's default view; none for the first.
    pub change: Option<Image>,
    /// The lab's figures for the step, one row per comparison.
    pub figure_rows: Vec<Vec<FigureShot>>,
    pub uniforms: Vec<Uniform>,
    /// One pixel of the default view, term by term; none where no pixel qualifies.
    pub pixel: Option<OnePixel>,
    /// The step's trade table at the default view (the teacher's edition shows it).
    pub trades: TradeTable,
}

/// One of the lab's figures, rendered.
#[derive(Clone, Debug)]
pub struct FigureShot {
    pub name: String,
    pub title: String,
    pub caption: String,
    pub image: Image,
}

/// A whole handout: the pages and how the images were made.
#[derive(Clone, Debug)]
pub struct Handout {
    pub pages: Vec<StepPage>,
    /// The GL renderer, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)".
    pub renderer: String,
    pub size: Size,
    pub closeup: Option<PathBuf>,
    pub edition: Edition,
    pub paper: Paper,
    /// What did not fit on a step's sheet, step by step (said on its page too).
    pub overflows: Vec<Overflow>,
    /// The PDF, when one was printed.
    pub pdf: Option<PathBuf>,
}

impl Handout {
    /// A handout of these pages with nothing rendered (no renderer named), e.g. to lay
    /// out the texts alone.
    pub fn of_pages(pages: Vec<StepPage>, edition: Edition, paper: Paper) -> Handout {
        Handout {
            pages,
            renderer: String::new(),
            size: DEFAULT_SIZE,
            closeup: None,
            edition,
            paper,
            overflows: Vec::new(),
            pdf: None,
        }
    }
}

/// What the browser cannot show of a step without a third page.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Overflow {
    pub step: String,
    pub left_out: Vec<String>,
}

/// A step's rows and the view's size they were measured at.
#[derive(Clone, Debug, Default)]
pub struct TradeTable {
    pub size: [u32; 2],
    pub rows: Vec<Row>,
}

/// The steps' files and the diffs between neighbours; no images or uniforms yet.
pub fn read_pages(steps: &[Step]) -> Result<Vec<StepPage>> {
    let sources = steps
        .iter()
        .enumerate()
        .map(|(index, step)| StepSource::read(index + 1, step))
        .collect::<Result<Vec<_>>>()?;
    Ok(sources
        .iter()
        .enumerate()
        .map(|(index, source)| StepPage {
            source: source.clone(),
            diff: index
                .checked_sub(1)
                .map(|previous| diff_steps(&sources[previous], source)),
            images: Vec::new(),
            change: None,
            figure_rows: Vec::new(),
            uniforms: Vec::new(),
            pixel: None,
            trades: TradeTable::default(),
        })
        .collect())
}

/// The uniforms the fragment shader declares that the linked program keeps, i.e. that
/// the shader reads, in the order they are declared.
pub fn shader_uniforms(shader: &str, active: &BTreeSet<String>) -> Vec<Uniform> {
    declared_uniforms(shader)
        .into_iter()
        .filter(|declaration| active.contains(&declaration.name))
        .map(|declaration| Uniform {
            glsl_type: declaration.glsl_type,
            name: declaration.name,
            new: false,
        })
        .collect()
}

/// A step by its number (`5`), crate name (`step05_specular`) or prefix (`step05`).
pub fn find_step(steps: &[Step], key: &str) -> Result<Step> {
    let found = match key.parse::<usize>() {
        Ok(number) => number.checked_sub(1).and_then(|index| steps.get(index)),
        Err(_) => steps
            .iter()
            .find(|step| step.name == key || step.name.starts_with(&format!("{key}_"))),
    };
    found.cloned().with_context(|| {
        let names: Vec<&str> = steps.iter().map(|step| step.name).collect();
        format!(
            "no step `{key}`: give a number 1 to {} or a name ({})",
            steps.len(),
            names.join(", ")
        )
    })
}
