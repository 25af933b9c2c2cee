//! Course handouts and step diffs, made from the step crates' files as they are now.
//!
//! [`generate`] renders every step headless and writes `index.html` (and, if asked,
//! `handout.md`) with the PNGs beside it; [`terminal::print_diff`] is `handout diff A B`.
//! The texts come from disk at run time ([`source::StepSource::read`]), so an edited
//! shader is in the next handout without a rebuild.

pub mod code;
pub mod colour_map;
pub mod cover;
pub mod diff;
pub mod grade;
pub use common::exercise::heatmap;
pub mod highlight;
pub mod html;
pub mod keys;
pub mod layout;
pub mod markdown;
pub mod pdf;
pub mod pixel;
pub mod render;
pub mod sheet;
pub mod source;
pub mod student;
pub mod teacher;
pub mod terminal;
pub mod trades;

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context as _, Result};
use common::cli::Size;
use common::{figures, Options, Step};

use diff::{diff_steps, StepDiff};
pub use layout::{Edition, Paper};
use render::Renderer;
use source::{declared_uniforms, StepSource};

/// The image size when none is given: the window's 3:2.
pub const DEFAULT_SIZE: Size = Size {
    width: 640,
    height: 427,
};

pub const INDEX_HTML: &str = "index.html";
pub const HANDOUT_MD: &str = "handout.md";

/// What to make and where.
#[derive(Clone, Debug)]
pub struct Config {
    pub out_dir: PathBuf,
    pub size: Size,
    /// A settings file for a second, close-up image of every step.
    pub closeup: Option<PathBuf>,
    /// Also write `handout.md`.
    pub markdown: bool,
    pub edition: Edition,
    pub paper: Paper,
    /// Also print `index.html` to a PDF through a Chromium or Chrome found on the machine.
    pub pdf: bool,
}

impl Config {
    pub fn new(out_dir: impl Into<PathBuf>) -> Config {
        Config {
            out_dir: out_dir.into(),
            size: DEFAULT_SIZE,
            closeup: None,
            markdown: false,
            edition: Edition::default(),
            paper: Paper::default(),
            pdf: false,
        }
    }
}

/// `<workspace>/target/handout`, whatever CARGO_TARGET_DIR says.
pub fn default_out_dir() -> PathBuf {
    workspace_dir().join("target/handout")
}

pub fn workspace_dir() -> PathBuf {
    let manifest_dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    manifest_dir.parent().unwrap_or(manifest_dir).to_path_buf()
}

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
    pub pixel: Option<pixel::OnePixel>,
    /// The step's trade table at the default view (the teacher's edition shows it).
    pub trades: trades::TradeTable,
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
    pub overflows: Vec<html::Overflow>,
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

/// The PDF's file name for an edition and paper, e.g. `handout-student-a4.pdf`.
pub fn pdf_name(edition: Edition, paper: Paper) -> String {
    let paper = match paper {
        Paper::A4 => "a4",
        Paper::Letter => "letter",
    };
    format!("handout-{}-{paper}.pdf", edition.flag())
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
            trades: trades::TradeTable::default(),
        })
        .collect())
}

/// Renders every step and writes the handout into `config.out_dir`.
pub fn generate(steps: &[Step], config: &Config) -> Result<Handout> {
    // Before any rendering: a missing browser is said at once, not after the images.
    let browser = match config.pdf {
        true => {
            Some(pdf::find_browser().ok_or_else(|| anyhow::anyhow!(pdf::no_browser_message()))?)
        }
        false => None,
    };
    let mut pages = read_pages(steps)?;
    common::files::make_folder(&config.out_dir, "the handout (--out)")?;
    let renderer = Renderer::new()?;
    let Size { width, height } = config.size;
    let mut previous_uniforms = BTreeSet::new();
    let mut previous_image = None;
    for (page, step) in pages.iter_mut().zip(steps) {
        let started = Instant::now();
        let default_view = Options::with_size(width, height);
        let (render, pixel) = renderer.render_then(step, &default_view, |lab, image| {
            pixel::one_pixel(lab, image, previous_image.as_ref())
                .with_context(|| format!("{}: the pixel term by term", step.name))
        })?;
        page.pixel = pixel;
        page.images
            .push(save(&render.image, config, step.name, "Default view")?);
        page.uniforms = shader_uniforms(&page.source.shader, &render.active_uniforms);
        for uniform in &mut page.uniforms {
            uniform.new = page.diff.is_some() && !previous_uniforms.contains(&uniform.name);
        }
        previous_uniforms = page.uniforms.iter().map(|u| u.name.clone()).collect();
        report_messages(step.name, &render.messages);
        if let Some(previous) = &previous_image {
            let caption = format!(
                "What changed on screen since step {}: {}",
                page.source.number - 1,
                colour_map::scale()
            );
            let map = colour_map::change_map(previous, &render.image);
            page.change = Some(save(
                &map,
                config,
                &format!("{}-change", step.name),
                &caption,
            )?);
        }
        previous_image = Some(render.image);
        page.figure_rows = figure_rows(&renderer, step, &default_view, config)?;
        page.trades = trades::TradeTable {
            size: [width, height],
            rows: renderer.trade_rows(step, &default_view, trades::FRAMES)?,
        };

        if let Some(settings) = &config.closeup {
            let closeup = Options {
                settings: Some(settings.clone()),
                ..default_view
            };
            let render = renderer.render(step, &closeup)?;
            let name = format!("{}-closeup", step.name);
            page.images
                .push(save(&render.image, config, &name, "Close-up")?);
            report_messages(step.name, &render.messages);
        }
        eprintln!(
            "rendered {} in {:.1} s",
            step.name,
            started.elapsed().as_secs_f64()
        );
    }
    let mut handout = Handout {
        pages,
        renderer: renderer.name(),
        size: config.size,
        closeup: config.closeup.clone(),
        edition: config.edition,
        paper: config.paper,
        overflows: Vec::new(),
        pdf: None,
    };
    let (page, overflows) = html::render(&handout);
    for overflow in &overflows {
        eprintln!(
            "warning: {} does not fit one sheet of {}: left out {} (the page says so)",
            overflow.step,
            config.paper.name(),
            overflow.left_out.join("; ")
        );
    }
    handout.overflows = overflows;
    let index = config.out_dir.join(INDEX_HTML);
    write_file(&index, &page)?;
    if let Some(browser) = browser {
        let pdf = config.out_dir.join(pdf_name(config.edition, config.paper));
        pdf::print(&browser, &index, &pdf)?;
        handout.pdf = Some(pdf);
    }
    if config.markdown {
        write_file(
            &config.out_dir.join(HANDOUT_MD),
            &markdown::document(&handout),
        )?;
    }
    Ok(handout)
}

/// The step's figures rendered, in the lab's order, each comparison (a chain of
/// `beside`) on one row.
fn figure_rows(
    renderer: &Renderer,
    step: &Step,
    view: &Options,
    config: &Config,
) -> Result<Vec<Vec<FigureShot>>> {
    let figures = figures::list(step)?;
    let mut shots = Vec::new();
    for figure in &figures {
        let options = Options {
            figure: Some(figure.name.clone()),
            ..view.clone()
        };
        let render = renderer.render(step, &options)?;
        report_messages(step.name, &render.messages);
        let file = format!("{}-figure-{}", step.name, figure.name);
        shots.push(FigureShot {
            name: figure.name.clone(),
            title: figure.title.clone(),
            caption: figure.caption.clone(),
            image: save(&render.image, config, &file, &figure.title)?,
        });
    }
    let mut rows: Vec<Vec<FigureShot>> = Vec::new();
    let mut placed = BTreeSet::new();
    for (index, figure) in figures.iter().enumerate() {
        let mut row = Vec::new();
        let mut next = Some((index, figure));
        while let Some((i, f)) = next.filter(|(_, f)| placed.insert(f.name.clone())) {
            row.push(shots[i].clone());
            next = (f.beside.as_ref())
                .and_then(|b| figures.iter().enumerate().find(|(_, g)| &g.name == b));
        }
        if !row.is_empty() {
            rows.push(row);
        }
    }
    Ok(rows)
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

fn save(image: &image::RgbImage, config: &Config, name: &str, caption: &str) -> Result<Image> {
    let file = format!("{name}.png");
    let path = config.out_dir.join(&file);
    common::files::save_image(image, &path)?;
    Ok(Image {
        file,
        caption: caption.to_string(),
        width: image.width(),
        height: image.height(),
    })
}

fn report_messages(step: &str, messages: &[String]) {
    for message in messages {
        eprintln!("{step}: {message}");
    }
}

/// Whole or not at all: a reader never sees half a page.
fn write_file(path: &Path, text: &str) -> Result<()> {
    common::files::write_atomic(path, text.as_bytes())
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
