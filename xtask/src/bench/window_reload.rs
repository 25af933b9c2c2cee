//! Shader reload as a student sees it: step 9 (release, or the debug build that `cargo
//! run` makes) in a window, on a copy of its fragment shader in a folder outside the
//! workspace, saved in place (open, truncate, write, close) again and again, new code
//! each time. Each edit is timed from just before the file is written to the window's
//! `reloaded frame done` line (printed with `SHADING_LAB_MARK_FIRST_FRAME`, after the
//! buffer swap of the first frame drawn with the new shader), and in phases from the
//! window's `reload phase NAME MICROS` lines (`SHADING_LAB_MARK_RELOAD`). A step binary
//! does not print those, so the window is the bench's `bench_step` running step 9
//! (`super::watched_binary`). The window runs as a student runs it (the driver's
//! default compiles, the file watching, the panel); and, in turns with that, with
//! llvmpipe's quick compiles (`tools::QUICK_SHADER_COMPILES`).

use std::cell::Cell;
use std::fs;
use std::path::Path;
use std::process::{Command, Stdio};
use std::sync::mpsc::Receiver;
use std::time::{Duration, Instant, SystemTime, UNIX_EPOCH};

use anyhow::{anyhow, Context, Result};

use super::reload::{edited, first_step, PAUSE};
use super::stats::Summary;
use xtask::display::{lines_of, wait_for_line, Display};

/// The phases a reload is timed in, as the window names them, and as the table does.
pub const PHASES: [(&str, &str); 5] = [
    ("seen", "change seen"),
    ("read", "read"),
    ("preprocessed", "preprocessed"),
    ("compiled", "compiled"),
    ("linked", "linked"),
];

pub struct WindowReload {
    /// What was edited: the shader ball or a scene, and which build.
    pub label: String,
    pub build: &'static str,
    /// Of the default compiles' edits: each phase's end, ms after the write (medians).
    pub phases: Vec<f64>,
    /// Save → new shader on screen, ms: the window as shipped (the driver's default
    /// compiles), and with the quick compiles.
    pub default: Summary,
    pub quick: Summary,
}

/// `edits` edits of each kind on the view `args` gives (a model, a cube map).
pub fn measure(
    (binary, build): (&Path, &'static str),
    display: &Display,
    (label, args): (&str, &[String]),
    edits: usize,
) -> Result<WindowReload> {
    // Outside the workspace, as a student's file is.
    let folder = std::env::temp_dir().join(format!("shading-lab-bench-{}", std::process::id()));
    let result = measure_in(binary, display, &folder, args, edits);
    let _ = fs::remove_dir_all(&folder);
    let (default, quick, phases) = result?;
    Ok(WindowReload {
        label: label.to_string(),
        build,
        phases,
        default: Summary::of(&default),
        quick: Summary::of(&quick),
    })
}

/// Save → swap, ms, with the default and the quick compiles; the default's phases.
fn measure_in(
    binary: &Path,
    display: &Display,
    folder: &Path,
    args: &[String],
    edits: usize,
) -> Result<(Vec<f64>, Vec<f64>, Vec<f64>)> {
    let (mut default, mut quick, mut phases) = (Vec::new(), Vec::new(), Vec::new());
    let quick_env = lab_testkit::QUICK_SHADER_COMPILES;
    // Two windows of each, in turns, `edits` in all for each; every edit is new code.
    let per_window = edits.div_ceil(2);
    let mut next = first_step();
    for _ in 0..2 {
        let one = |first, env: &[(&str, &str)]| {
            measure_one(binary, display, folder, args, (first, per_window), env)
        };
        for (total, ends) in one(next, &[])? {
            default.push(total);
            phases.push(ends);
        }
        quick.extend(
            one(next + per_window, &quick_env)?
                .into_iter()
                .map(|(t, _)| t),
        );
        next += 2 * per_window;
    }
    let medians = (0..PHASES.len())
        .map(|i| Summary::of(&phases.iter().map(|p| p[i]).collect::<Vec<_>>()).median)
        .collect();
    Ok((default, quick, medians))
}

/// Per edit: save → swap, ms, and each phase's end, ms after the write.
type Edit = (f64, [f64; PHASES.len()]);

/// One window, `edits` edits from edit number `first`.
fn measure_one(
    binary: &Path,
    display: &Display,
    folder: &Path,
    args: &[String],
    (first, edits): (usize, usize),
    env: &[(&str, &str)],
) -> Result<Vec<Edit>> {
    let original = fs::read_to_string(&all_steps::step(9).fragment_shader)?;
    let dir = folder.join("window-reload");
    fs::create_dir_all(&dir)?;
    let shader = dir.join("fragment.glsl");
    fs::write(&shader, &original)?;
    let mut command = Command::new(binary);
    // The driver's defaults, unless `env` sets these.
    for (name, _) in lab_testkit::QUICK_SHADER_COMPILES {
        command.env_remove(name);
    }
    let mut child = command
        .arg("--fragment-shader")
        .arg(&shader)
        .args(args)
        .env("DISPLAY", &display.name)
        .env("SHADING_LAB_MARK_FIRST_FRAME", "1")
        .env("SHADING_LAB_MARK_RELOAD", "1")
        .env(super::WATCHED_STEP.0, super::WATCHED_STEP.1)
        .envs(env.iter().copied())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .with_context(|| format!("cannot start {}", binary.display()))?;
    let lines = lines_of(child.stderr.take().expect("piped stderr"));
    let result = edit_and_time(&lines, &original, &shader, first, edits);
    let _ = child.kill();
    let _ = child.wait();
    result
}

fn edit_and_time(
    lines: &Receiver<String>,
    original: &str,
    shader: &Path,
    first: usize,
    edits: usize,
) -> Result<Vec<Edit>> {
    wait_for(lines, "first frame done", Duration::from_secs(30))?;
    let mut timed = Vec::new();
    for edit in 0..edits {
        let (text, _) = edited(original, first + edit);
        std::thread::sleep(PAUSE);
        while lines.try_recv().is_ok() {} // what the last edit's frames said
        let (start, wall) = (Instant::now(), micros_now());
        // In place, as many editors save: open for writing, truncate, write, close.
        fs::write(shader, text)?;
        // `wait_for_line` takes an `Fn`.
        let ends: [Cell<f64>; PHASES.len()] = std::array::from_fn(|_| Cell::new(f64::NAN));
        let limit = Duration::from_secs(10);
        let seen = wait_for_line(lines, limit, |line| {
            if let Some((name, at)) = phase(line) {
                if let Some(i) = PHASES.iter().position(|(n, _)| *n == name) {
                    // Both files are read and checked: the fragment shader's is the last.
                    if ends[i].get().is_nan() || name == "read" || name == "preprocessed" {
                        ends[i].set(at.saturating_sub(wall) as f64 / 1000.0);
                    }
                }
            }
            line == "reloaded frame done"
        });
        seen.map_err(|other| {
            anyhow!("edit {edit}: no new shader on screen in {limit:?}: {other:?}")
        })?;
        timed.push((
            start.elapsed().as_secs_f64() * 1000.0,
            ends.map(|end| end.get()),
        ));
    }
    Ok(timed)
}

/// `reload phase NAME MICROS`: the phase and its time since the epoch, µs.
fn phase(line: &str) -> Option<(&str, u128)> {
    let mut words = line.strip_prefix("reload phase ")?.split(' ');
    Some((words.next()?, words.next()?.parse().ok()?))
}

fn micros_now() -> u128 {
    SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map_or(0, |d| d.as_micros())
}

/// Waits for the line `want`; the other lines seen say what went wrong.
fn wait_for(lines: &Receiver<String>, want: &str, limit: Duration) -> Result<()> {
    wait_for_line(lines, limit, |line| line == want)
        .map(drop)
        .map_err(|other| anyhow!("no `{want}` from the window within {limit:?}: {other:?}"))
}
