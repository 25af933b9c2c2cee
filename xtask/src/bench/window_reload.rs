//! Shader reload as a student sees it: the real release step 9 binary in a window, on a
//! copy of its fragment shader, edited and saved again and again. Each edit is timed
//! from just before the file is written to the window's `reloaded frame done` line
//! (printed with `SHADING_LAB_MARK_FIRST_FRAME`, after the buffer swap of the first
//! frame drawn with the new shader). The window runs as a student runs it (the driver's
//! default compiles, the file watching, the panel); and, in turns with that, with
//! llvmpipe's quick compiles (`tools::QUICK_SHADER_COMPILES`).

use std::fs;
use std::path::Path;
use std::process::{Command, Stdio};
use std::sync::mpsc::Receiver;
use std::time::{Duration, Instant};

use anyhow::{anyhow, Context, Result};

use super::reload::{edited, first_step, PAUSE};
use super::stats::Summary;
use xtask::display::{lines_of, wait_for_line, Display};

pub struct WindowReload {
    /// What was edited: the shader ball or a scene.
    pub label: String,
    /// Save → new shader on screen, ms: the window as shipped (the driver's default
    /// compiles), and with the quick compiles.
    pub default: Summary,
    pub quick: Summary,
}

/// `edits` edits of each kind on the view `args` gives (a model, a cube map).
pub fn measure(
    binary: &Path,
    display: &Display,
    folder: &Path,
    (label, args): (&str, &[String]),
    edits: usize,
) -> Result<WindowReload> {
    let (mut default, mut quick) = (Vec::new(), Vec::new());
    let quick_env = common::tools::QUICK_SHADER_COMPILES;
    // Two windows of each, in turns, `edits` in all for each; every edit is new code.
    let per_window = edits.div_ceil(2);
    let mut next = first_step();
    for _ in 0..2 {
        let one = |first, env: &[(&str, &str)]| {
            measure_one(binary, display, folder, args, (first, per_window), env)
        };
        default.extend(one(next, &[])?);
        quick.extend(one(next + per_window, &quick_env)?);
        next += 2 * per_window;
    }
    Ok(WindowReload {
        label: label.to_string(),
        default: Summary::of(&default),
        quick: Summary::of(&quick),
    })
}

/// One window, `edits` edits from edit number `first`: each save → swap, ms.
fn measure_one(
    binary: &Path,
    display: &Display,
    folder: &Path,
    args: &[String],
    (first, edits): (usize, usize),
    env: &[(&str, &str)],
) -> Result<Vec<f64>> {
    let original = fs::read_to_string(&all_steps::step(9).fragment_shader)?;
    let dir = folder.join("window-reload");
    fs::create_dir_all(&dir)?;
    let shader = dir.join("fragment.glsl");
    fs::write(&shader, &original)?;
    let mut command = Command::new(binary);
    // The driver's defaults, unless `env` sets these.
    for (name, _) in common::tools::QUICK_SHADER_COMPILES {
        command.env_remove(name);
    }
    let mut child = command
        .arg("--fragment-shader")
        .arg(&shader)
        .args(args)
        .env("DISPLAY", &display.name)
        .env("SHADING_LAB_MARK_FIRST_FRAME", "1")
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
) -> Result<Vec<f64>> {
    wait_for(lines, "first frame done", Duration::from_secs(30))?;
    let mut latency = Vec::new();
    for edit in 0..edits {
        let (text, _) = edited(original, first + edit);
        std::thread::sleep(PAUSE);
        let start = Instant::now();
        fs::write(shader, text)?;
        wait_for(lines, "reloaded frame done", Duration::from_secs(10))
            .with_context(|| format!("edit {edit}"))?;
        latency.push(start.elapsed().as_secs_f64() * 1000.0);
    }
    Ok(latency)
}

/// Waits for the line `want`; the other lines seen say what went wrong.
fn wait_for(lines: &Receiver<String>, want: &str, limit: Duration) -> Result<()> {
    wait_for_line(lines, limit, |line| line == want)
        .map(drop)
        .map_err(|other| anyhow!("no `{want}` from the window within {limit:?}: {other:?}"))
}
