//! The mistakes the lab text warns about, each a shader beside the step where it can
//! first be made and seen: `stepNN_*/mistakes/NAME.glsl`. Its `//!` header names the
//! mistake and the lab section that explains it, and gives the one textual replacement
//! that turns the step's shader into it. The same replacement applies to every later
//! step's shader (the lab builds each shader from the previous one), so the check of a
//! later step can still recognise the mistake.
//!
//! ```glsl
//! #version 330
//! //! mistake: the half vector is not normalized
//! //! section: 5. Specular lighting, part 1
//! //! replace: vec3 halfVector = safeNormalize(viewSpaceDirToEye + viewSpaceDirToLight);
//! //! with: vec3 halfVector = viewSpaceDirToEye + viewSpaceDirToLight;
//! ```

use std::path::{Path, PathBuf};

use anyhow::{bail, Context as _, Result};

use lab_render::step::Step;

/// One mistake, read from its file.
#[derive(Clone, Debug, PartialEq)]
pub struct Mistake {
    /// The file name without `.glsl`, e.g. `half-vector-not-normalized`.
    pub name: String,
    /// What is wrong, e.g. `the half vector is not normalized`.
    pub title: String,
    /// The lab section that explains it, e.g. `5. Specular lighting, part 1`.
    pub section: String,
    /// The text in the step's shader, and what the mistake has instead.
    pub replace: String,
    pub with: String,
    /// The step folder it lives in, e.g. `step05_specular`.
    pub step: String,
    pub path: PathBuf,
}

impl Mistake {
    /// The mistake made in `shader` (a step's source), if its text is there once.
    pub fn apply(&self, shader: &str) -> Option<String> {
        (shader.matches(&self.replace).count() == 1)
            .then(|| shader.replace(&self.replace, &self.with))
    }
}

/// The step's own mistakes (its `mistakes/` folder), sorted by name.
pub fn own(step_folder: &Path) -> Result<Vec<Mistake>> {
    let folder = step_folder.join("mistakes");
    if !folder.is_dir() {
        return Ok(Vec::new());
    }
    let paths = lab_scene::files::with_extension(&folder, "glsl")
        .with_context(|| format!("cannot list the mistakes in {}", folder.display()))?;
    paths.iter().map(|p| read(p)).collect()
}

/// Every mistake that can be made by the time of `step`: its own and the earlier
/// steps', in lab order.
pub fn up_to(step: &Step) -> Result<Vec<Mistake>> {
    let mut mistakes = Vec::new();
    for step in step.lineage() {
        mistakes.extend(own(step.folder())?);
    }
    Ok(mistakes)
}

/// Reads a mistake file's header.
pub fn read(path: &Path) -> Result<Mistake> {
    let text = lab_scene::files::read_text(path, lab_scene::files::Kind::Shader)?;
    let field = |key: &str| {
        let prefix = format!("//! {key}: ");
        text.lines()
            .find_map(|line| line.strip_prefix(&prefix))
            .map(str::to_string)
            .with_context(|| format!("{}: no `{prefix}` line in its header", path.display()))
    };
    let step = path
        .parent()
        .and_then(Path::parent)
        .and_then(Path::file_name)
        .unwrap_or_default()
        .to_string_lossy()
        .into_owned();
    let mistake = Mistake {
        name: path
            .file_stem()
            .unwrap_or_default()
            .to_string_lossy()
            .into_owned(),
        title: field("mistake")?,
        section: field("section")?,
        replace: field("replace")?,
        with: field("with")?,
        step,
        path: path.to_path_buf(),
    };
    if mistake.replace == mistake.with {
        bail!("{}: `replace` and `with` are the same text", path.display());
    }
    Ok(mistake)
}

/// The file without its `//!` header: what the step's shader with the replacement
/// must be.
pub fn without_header(text: &str) -> String {
    let lines: Vec<&str> = text
        .split('\n')
        .filter(|l| !l.starts_with("//! "))
        .collect();
    lines.join("\n")
}
