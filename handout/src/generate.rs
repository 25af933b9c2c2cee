//! `cargo run -p handout`: renders every step headless and writes `index.html` (and, if
//! asked, `handout.md` and a PDF) with the PNGs beside it.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context as _, Result};
use common::{Options, Step};
use lab_render::figures;
use lab_scene::cli::Size;

use crate::layout::{Edition, Paper};
use crate::model::{
    read_pages, shader_uniforms, FigureShot, Handout, Image, StepPage, TradeTable, DEFAULT_SIZE,
};
use crate::render::Renderer;
use crate::{colour_map, html, markdown, pdf, pixel_terms, trades};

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

/// The PDF's file name for an edition and paper, e.g. `handout-student-a4.pdf`.
pub fn pdf_name(edition: Edition, paper: Paper) -> String {
    let paper = match paper {
        Paper::A4 => "a4",
        Paper::Letter => "letter",
    };
    format!("handout-{}-{paper}.pdf", edition.flag())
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
    lab_scene::files::make_folder(&config.out_dir, "the handout (--out)")?;
    let renderer = Renderer::new()?;
    let mut previous = Previous::default();
    for (page, step) in pages.iter_mut().zip(steps) {
        let started = Instant::now();
        render_page(&renderer, step, page, &mut previous, config)?;
        eprintln!(
            "rendered {} in {:.1} s",
            step.name,
            started.elapsed().as_secs_f64()
        );
    }
    let handout = Handout {
        pages,
        renderer: renderer.name(),
        size: config.size,
        closeup: config.closeup.clone(),
        edition: config.edition,
        paper: config.paper,
        overflows: Vec::new(),
        pdf: None,
    };
    write_handout(handout, config, browser.as_deref())
}

/// What a page is compared with: the step before's uniforms and default view.
#[derive(Default)]
struct Previous {
    uniforms: BTreeSet<String>,
    image: Option<image::RgbImage>,
}

/// Fills in one step's page: its default view (with the pixel, the uniforms and what
/// changed since the step before), figures, trade table and close-up.
fn render_page(
    renderer: &Renderer,
    step: &Step,
    page: &mut StepPage,
    previous: &mut Previous,
    config: &Config,
) -> Result<()> {
    let Size { width, height } = config.size;
    let default_view = Options::with_size(width, height);
    render_default_view(renderer, step, page, previous, config)?;
    page.figure_rows = figure_rows(renderer, step, &default_view, config)?;
    page.trades = TradeTable {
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
    Ok(())
}

/// The default view, its pixel term by term, the uniforms the shader reads (new or
/// not) and the map of what changed on screen; `previous` becomes this step's.
fn render_default_view(
    renderer: &Renderer,
    step: &Step,
    page: &mut StepPage,
    previous: &mut Previous,
    config: &Config,
) -> Result<()> {
    let default_view = Options::with_size(config.size.width, config.size.height);
    let (render, pixel) = renderer.render_then(step, &default_view, |lab, image| {
        pixel_terms::one_pixel(lab, image, previous.image.as_ref())
            .with_context(|| format!("{}: the pixel term by term", step.name))
    })?;
    page.pixel = pixel;
    page.images
        .push(save(&render.image, config, step.name, "Default view")?);
    page.uniforms = shader_uniforms(&page.source.shader, &render.active_uniforms);
    for uniform in &mut page.uniforms {
        uniform.new = page.diff.is_some() && !previous.uniforms.contains(&uniform.name);
    }
    previous.uniforms = page.uniforms.iter().map(|u| u.name.clone()).collect();
    report_messages(step.name, &render.messages);
    if let Some(before) = &previous.image {
        let caption = format!(
            "What changed on screen since step {}: {}",
            page.source.number - 1,
            colour_map::scale()
        );
        let map = colour_map::change_map(before, &render.image);
        page.change = Some(save(
            &map,
            config,
            &format!("{}-change", step.name),
            &caption,
        )?);
    }
    previous.image = Some(render.image);
    Ok(())
}

/// Lays the handout out and writes `index.html`, and the PDF and `handout.md` where
/// asked; what did not fit is said here and kept in the handout.
fn write_handout(mut handout: Handout, config: &Config, browser: Option<&Path>) -> Result<Handout> {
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
        pdf::print(browser, &index, &pdf)?;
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

fn save(image: &image::RgbImage, config: &Config, name: &str, caption: &str) -> Result<Image> {
    let file = format!("{name}.png");
    let path = config.out_dir.join(&file);
    lab_scene::files::save_image(image, &path)?;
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
    lab_scene::files::write_atomic(path, text.as_bytes())
}
