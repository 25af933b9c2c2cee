//! Exercise mode: a student writes each step's fragment shader, and the lab checks it
//! against the step's own on a fixed set of views and names the mistake it looks like.
//!
//! - `--exercise` starts (or reopens) `exercises/STEP.glsl`, a copy of the previous
//!   step's shader, and the window checks it after each good save.
//! - `--check FILE` renders FILE (in a child process, see [`child`]) and the step's
//!   shader on the views (`views.rs`), prints a table and writes heat maps beside a report.
//! - [`check::References`] and [`child::render`] are what `handout grade` calls.

pub mod check;
pub mod child;
pub mod heatmap;
pub mod live;
pub mod mistakes;
pub mod references;
pub mod verdict;
pub mod views;
mod worst_pixel;

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::Arc;
use std::time::Duration;

use anyhow::{Context as _, Result};

use check::{References, Verdict, CHECK_SIZE, MAX_CODES, P99_CODES};
use lab_render::headless::HeadlessContext;
use lab_render::lab::Lab;
use lab_render::step::Step;
use lab_scene::cli::Options;
use lab_scene::files;
pub use verdict::summary;
pub use worst_pixel::{explain, explain_with_yours};

/// The environment variable that moves the exercises folder (`--exercise` files).
pub const EXERCISES_VARIABLE: &str = "SHADING_LAB_EXERCISES";

/// Where a step's exercise file is: `STEP.glsl` in the folder `SHADING_LAB_EXERCISES`
/// names, else in the workspace's `exercises/` (git-ignored).
pub fn exercise_path(step: &Step) -> PathBuf {
    let folder = match std::env::var_os(EXERCISES_VARIABLE).filter(|v| !v.is_empty()) {
        Some(folder) => PathBuf::from(folder),
        None => (step.folder().parent())
            .unwrap_or(Path::new("."))
            .join("exercises"),
    };
    folder.join(format!("{}.glsl", step.name))
}

/// The lab's template shader, where step 1's exercise starts.
pub fn template_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("shaders/template.glsl")
}

/// `--exercise`: makes the step's exercise file from the previous step's shader (step 1:
/// the template) unless it exists, which is never overwritten. Returns its path.
pub fn start(step: &Step) -> Result<PathBuf> {
    let path = exercise_path(step);
    start_at(step, &path)?;
    Ok(path)
}

/// `start` with the exercise file at `path`.
pub fn start_at(step: &Step, path: &Path) -> Result<()> {
    let path = path.to_path_buf();
    if path.exists() {
        return files::print(format_args!(
            "exercise: {} exists; opening it (it is never overwritten)\n",
            path.display()
        ));
    }
    let from = check::previous_step_shader(step).unwrap_or_else(template_path);
    let text = files::read_text(&from, files::Kind::Shader)
        .with_context(|| format!("cannot start the exercise from {}", from.display()))?;
    let folder = path.parent().unwrap_or(Path::new("."));
    // Whole or not at all, and never over a file made meanwhile.
    (files::make_folder(folder, "the exercise file"))
        .and_then(|()| files::write_new(&path, text.as_bytes()))
        .map_err(|e| files::from_variable(e, EXERCISES_VARIABLE, "the exercises folder"))?;
    files::print(format_args!(
        "exercise: wrote {} (a copy of {}); edit it for {} and save: the panel checks each save\n",
        path.display(),
        from.display(),
        step.title
    ))
}

/// The window's lab in exercise mode. An exercise file that does not compile still
/// opens: the shader it was made from draws, the error shows in the panel, and the
/// first good save replaces it, as with any reload.
pub fn open_lab(gl: &Arc<glow::Context>, step: Step, options: &Options) -> Result<Lab> {
    let error = match Lab::new(gl, step.clone(), options) {
        Ok(lab) => return Ok(lab),
        Err(error) => error,
    };
    let Some(exercise) = options.fragment_shader.clone().filter(|p| p.is_file()) else {
        return Err(error);
    };
    let from = check::previous_step_shader(&step).unwrap_or_else(template_path);
    let start = Options {
        fragment_shader: Some(from),
        ..options.clone()
    };
    let mut lab = Lab::new(gl, step, &start).map_err(|_| error)?;
    lab.set_fragment_shader(gl, &exercise);
    Ok(lab)
}

/// Starts this step binary again as a render child (`--check-render FILE DIR`).
pub fn step_child(shader: &Path, dir: &Path) -> Command {
    let exe = std::env::current_exe()
        .unwrap_or_else(|_| PathBuf::from(std::env::args().next().unwrap_or_default()));
    let mut command = Command::new(exe);
    command.arg("--check-render").arg(shader).arg(dir);
    command
}

/// The outcome of checking one file.
pub enum Outcome {
    Checked(Box<Verdict>, Vec<image::RgbImage>),
    Failed(child::Failure),
}

/// Checks `shader` against `references`, its frames rendered by a child from `start`;
/// the child may take up to `cap` to start, and each view up to its cap
/// ([`References::caps`], at most `cap`).
pub fn check_file(
    references: &References,
    start: child::Starter,
    shader: &Path,
    cap: Duration,
) -> Outcome {
    let waits: Vec<child::Wait> = (references.views.iter().zip(references.caps(cap)))
        .zip(&references.seconds)
        .map(|((view, cap), &seconds)| child::Wait {
            name: view.name.clone(),
            cap,
            answer: Duration::from_secs_f64(seconds),
        })
        .collect();
    match child::render(start, shader, &waits, cap) {
        Ok(rendered) => {
            // The text the child built, to tell a section's code that adds nothing
            // from a section not written.
            let source = files::read_text_lossy(shader, files::Kind::Shader).map(|(t, _)| t);
            let mut verdict = match source {
                Ok(source) => {
                    references.judge_source(&rendered.frames, &rendered.non_finite, &source)
                }
                Err(_) => references.judge_counted(&rendered.frames, &rendered.non_finite),
            };
            worst_pixel::add_linear(&mut verdict, &rendered.linear);
            verdict.warnings = rendered.warnings;
            Outcome::Checked(Box::new(verdict), rendered.frames)
        }
        Err(failure) => Outcome::Failed(failure),
    }
}

/// The rule in words, for reports.
pub fn tolerance() -> String {
    format!(
        "a view passes when no channel differs by more than {MAX_CODES} codes of 255, 99 % \
         of the pixels by at most {P99_CODES}, and no pixel is NaN or infinite (rendered at {}x{})",
        CHECK_SIZE[0], CHECK_SIZE[1]
    )
}

/// The table `--check` prints: a row per view, then the verdict.
pub fn table(references: &References, shader: &Path, verdict: &Verdict) -> String {
    let width = references
        .views
        .iter()
        .map(|v| v.name.len())
        .max()
        .unwrap_or(4)
        .max(4);
    let mut text = format!(
        "Check of {} for {}\n",
        shader.display(),
        references.step.title
    );
    let _ = writeln!(
        text,
        "  {:width$}  result  mean    p99  max  NaN/inf",
        "view"
    );
    for view in &verdict.views {
        let d = &view.difference;
        let result = if view.passes() { "pass" } else { "FAIL" };
        let _ = writeln!(
            text,
            "  {:width$}  {result}    {:6.3}  {:3}  {:3}  {}",
            view.name, d.mean, d.p99, d.max, view.non_finite
        );
    }
    let _ = writeln!(text, "({})", tolerance());
    text += &summary(verdict);
    if let (None, Some(nearest)) = (&verdict.looks_like, &verdict.nearest) {
        if !verdict.pass {
            let _ = writeln!(
                text,
                "(The nearest known mistake, {}, is {:.2} codes away against {:.2} from the step's: \
                 a name is given at {:.0} % or less.)",
                nearest.candidate.title,
                nearest.distance,
                nearest.distance_to_step,
                verdict::NAME_RATIO * 100.0
            );
        }
    }
    text + &worst_pixel::report_block(verdict, references)
}

/// A file name for a view: `figure half-vector` → `figure-half-vector`.
pub fn slug(name: &str) -> String {
    let mut slug = String::new();
    for c in name.chars() {
        if c.is_ascii_alphanumeric() {
            slug.push(c.to_ascii_lowercase());
        } else if !slug.ends_with('-') {
            slug.push('-');
        }
    }
    slug.trim_matches('-').to_string()
}

/// The default report folder for a checked file, `NAME-check/`, never in the source
/// tree: beside the file when it is in an `exercises/` folder, else in the working
/// directory when that is outside the workspace (the folder that holds `step`'s), else
/// in the system's temporary folder.
pub fn default_report_dir(step: &Step, shader: &Path) -> PathBuf {
    let stem = shader.file_stem().unwrap_or_default().to_string_lossy();
    let name = format!("{stem}-check");
    let folder = shader.parent().unwrap_or(Path::new("."));
    if folder.file_name().is_some_and(|n| n == "exercises") {
        return folder.join(name);
    }
    let workspace = step.folder().parent().unwrap_or(Path::new("/"));
    let inside = |dir: &Path| match (dir.canonicalize(), workspace.canonicalize()) {
        (Ok(dir), Ok(workspace)) => dir.starts_with(workspace),
        _ => true,
    };
    match std::env::current_dir() {
        Ok(cwd) if !inside(&cwd) => cwd.join(name),
        _ => std::env::temp_dir().join("shading-lab-checks").join(name),
    }
}

/// The file name of view `index`'s heat map in a report.
pub fn heat_map_name(index: usize, view: &str) -> String {
    format!("{index:02}-{}-heat.png", slug(view))
}

/// Writes the heat maps (`NN-view-heat.png`, replacing any from an earlier run) and then
/// `report.txt` into `dir`.
pub fn write_report(
    dir: &Path,
    references: &References,
    frames: &[image::RgbImage],
    text: &str,
) -> Result<()> {
    files::make_folder(dir, "the report (--report)")?;
    // A folder used again: the last run's heat maps go, if the folder is a report's.
    let heat_map = |name: &str| {
        name.ends_with("-heat.png") && name.as_bytes()[..2].iter().all(u8::is_ascii_digit)
    };
    files::clear_own_files(dir, "report.txt", heat_map)?;
    let mut listing = String::new();
    for (i, (view, frame)) in references.views.iter().zip(frames).enumerate() {
        let name = heat_map_name(i, &view.name);
        files::save_image(&references.heat_map(i, frame), &dir.join(&name))?;
        let _ = writeln!(listing, "  {name}: {}", view.name);
    }
    let report = format!("{text}\nHeat maps ({}):\n{listing}", heatmap::scale());
    files::write_atomic(&dir.join("report.txt"), report.as_bytes())
}

/// The check's scene, as `--check` and the window's check build it: a headless lab of
/// the step's own shader (so it loads what the answer reads), and the references
/// rendered with it. Nothing of a window's state (its model, figure, cube map, shader or
/// loaded textures) enters it.
pub struct Scene {
    pub references: References,
    pub lab: Lab,
    /// Last: the lab's GL objects belong to it.
    pub _context: HeadlessContext,
}

impl Scene {
    pub fn new(step: Step) -> Result<Scene> {
        let context = HeadlessContext::new()?;
        let gl = &context.gl;
        let mut lab = Lab::new(gl, step, &Options::with_size(CHECK_SIZE[0], CHECK_SIZE[1]))?;
        let references = References::new(gl, &mut lab)?;
        Ok(Scene {
            references,
            lab,
            _context: context,
        })
    }

    /// Checks `shader` (rendered by a child, as `--check` does) and explains the verdict
    /// at its worst pixel, the student's own variables beside the answer's terms;
    /// `text` is the table `--check` prints.
    pub fn judge(&mut self, shader: &Path) -> Judged {
        match check_file(&self.references, &step_child, shader, child::RENDER_CAP) {
            Outcome::Failed(failure) => Judged {
                text: format!("Check of {}: FAIL: {failure}\n", shader.display()),
                outcome: Outcome::Failed(failure),
            },
            Outcome::Checked(mut verdict, frames) => {
                let gl = &self._context.gl;
                explain_with_yours(&mut verdict, &self.references, gl, &mut self.lab, shader);
                Judged {
                    text: table(&self.references, shader, &verdict),
                    outcome: Outcome::Checked(verdict, frames),
                }
            }
        }
    }
}

/// One file judged: the outcome, and the table `--check` prints of it.
pub struct Judged {
    pub outcome: Outcome,
    pub text: String,
}

/// `--check FILE`: prints the table, writes the report; true when every view passes.
pub fn run_check(step: Step, shader: &Path, report_dir: Option<&Path>) -> Result<bool> {
    let mut scene = Scene::new(step.clone())?;
    let judged = scene.judge(shader);
    let dir = report_dir.map_or_else(|| default_report_dir(&step, shader), Path::to_path_buf);
    let (frames, pass): (&[image::RgbImage], bool) = match &judged.outcome {
        // The check's own failure, not the shader's: an error, with no verdict.
        Outcome::Failed(failure @ child::Failure::Unwritable(_)) => {
            anyhow::bail!("{failure}; no report was written")
        }
        Outcome::Failed(_) => (&[], false),
        Outcome::Checked(verdict, frames) => (frames, verdict.pass),
    };
    // The verdict stands where its report cannot be written, but the run is an error.
    let written = write_report(&dir, &scene.references, frames, &judged.text);
    files::print(&judged.text)?;
    written.with_context(|| format!("the check of {} has no report", shader.display()))?;
    if frames.is_empty() {
        files::print(format_args!("wrote {}\n", dir.join("report.txt").display()))?;
    } else {
        files::print(format_args!(
            "wrote {} and the heat maps beside it\n",
            dir.join("report.txt").display()
        ))?;
    }
    Ok(pass)
}
