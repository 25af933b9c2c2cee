//! The lab text's figures for a step: the intermediate outputs and experiments its
//! section shows. Each is a settings file in the step's `figures/` folder, named
//! `NN-name.toml` (NN orders them as the lab does), that may name a fragment shader
//! beside it: the step's own shader with the lab's intermediate output at that point.
//! Its `[figure]` table says what it shows:
//!
//! ```toml
//! fragment_shader = "incoming-intensity.glsl"
//! [figure]
//! title = "The incoming intensity as grey"
//! caption = "What the picture shows, and the lab's point."
//! beside = "incoming-intensity-close"   # optional: shown side by side with it
//! [light]
//! distance = 1.2
//! ```

use std::path::{Path, PathBuf};

use anyhow::{anyhow, bail, Context as _, Result};
use toml::{Table, Value};

use crate::step::Step;
use lab_scene::settings::Settings;
use lab_scene::settings_file;

/// One figure of a step.
#[derive(Clone, Debug, PartialEq)]
pub struct Figure {
    /// The file name without its `NN-` prefix and `.toml`, e.g. `incoming-intensity`.
    pub name: String,
    pub title: String,
    pub caption: String,
    /// Another figure of the same step to show it beside, if any.
    pub beside: Option<String>,
    /// Why the figure may look like the step's default view, if it may.
    pub like_default: Option<String>,
    /// The settings file.
    pub path: PathBuf,
    /// The settings it lays over the step's defaults (without `[figure]`).
    pub settings: Table,
}

impl Figure {
    /// `settings` with the figure's laid over them.
    pub fn apply(&self, settings: &Settings) -> Result<Settings> {
        settings_file::merge(settings, &self.settings, &self.path.display().to_string())
    }
}

/// The step's `figures/` folder, beside its `shaders/`.
pub fn folder(step: &Step) -> Option<PathBuf> {
    Some(step.folder().join("figures"))
}

/// The step's figures in the lab's order; none when it has no `figures/` folder.
pub fn list(step: &Step) -> Result<Vec<Figure>> {
    let Some(folder) = folder(step).filter(|f| f.is_dir()) else {
        return Ok(Vec::new());
    };
    let paths = lab_scene::files::with_extension(&folder, "toml")
        .with_context(|| format!("cannot list the figures in {}", folder.display()))?;
    paths.iter().map(|path| read(path)).collect()
}

/// The figure called `name`; an unknown name is an error that lists the step's figures.
pub fn find(step: &Step, name: &str) -> Result<Figure> {
    let figures = list(step)?;
    if let Some(figure) = figures.iter().find(|f| f.name == name) {
        return Ok(figure.clone());
    }
    if figures.is_empty() {
        bail!("{} has no figures (so no figure `{name}`)", step.name);
    }
    let closest = figures
        .iter()
        .min_by_key(|f| strsim::levenshtein(name, &f.name))
        .filter(|f| strsim::levenshtein(name, &f.name) <= name.len().max(3) / 3 + 1)
        .map(|f| format!("did you mean `{}`? ", f.name))
        .unwrap_or_default();
    let names: Vec<&str> = figures.iter().map(|f| f.name.as_str()).collect();
    bail!(
        "{} has no figure `{name}`: {closest}its figures are {} (--list-figures describes them)",
        step.name,
        names.join(", ")
    )
}

/// One line per figure, for `--list-figures`.
pub fn describe(step: &Step) -> Result<String> {
    let figures = list(step)?;
    if figures.is_empty() {
        return Ok(format!(
            "{} has no figures: its section's picture is the default view\n",
            step.name
        ));
    }
    let width = figures.iter().map(|f| f.name.len()).max().unwrap_or(0);
    let mut text = format!("Figures of {} (--figure NAME):\n", step.title);
    for figure in &figures {
        text += &format!("  {:width$}  {}\n", figure.name, figure.title);
    }
    Ok(text)
}

fn read(path: &Path) -> Result<Figure> {
    let mut settings = settings_file::read(path)?;
    let stem = path.file_stem().unwrap_or_default().to_string_lossy();
    let name = match stem.split_once('-') {
        Some((number, rest)) if number.chars().all(|c| c.is_ascii_digit()) => rest,
        _ => &stem,
    };
    let source = path.display();
    let Some(Value::Table(mut figure)) = settings.remove("figure") else {
        bail!("figure {source}: no [figure] table with its title and caption");
    };
    let mut text = |key: &str| match figure.remove(key) {
        Some(Value::String(value)) => Ok(Some(value)),
        None => Ok(None),
        Some(other) => Err(anyhow!(
            "figure {source}: `{key}` takes a string, not {other}"
        )),
    };
    let title = text("title")?.ok_or_else(|| anyhow!("figure {source}: no `title`"))?;
    let caption = text("caption")?.ok_or_else(|| anyhow!("figure {source}: no `caption`"))?;
    let (beside, like_default) = (text("beside")?, text("like_default")?);
    if let Some(key) = figure.keys().next() {
        bail!("figure {source}: unknown key `figure.{key}` (known: title, caption, beside, like_default)");
    }
    Ok(Figure {
        name: name.to_string(),
        title,
        caption,
        beside,
        like_default,
        path: path.to_path_buf(),
        settings,
    })
}
