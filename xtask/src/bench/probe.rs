//! The pinned pixel's values as a student waits for them: step 9 in a window (the
//! release build, and the debug build `cargo run` makes), a pixel pinned by a click on
//! the model, then the camera moved a wheel notch nearer and back again and again. Each
//! change is timed from just before the wheel's click to the window's `pixel values
//! shown` line (printed with `SHADING_LAB_MARK_PROBE`, after the swap of the first frame
//! whose panel shows that change's reference and GPU values); the line also says how
//! long the reference took on its thread. A step binary does not print it, so the
//! window is the bench's `bench_step` (`super::watched_binary`) running step 9.

use std::path::Path;
use std::process::{Command, Stdio};
use std::sync::mpsc::Receiver;
use std::time::{Duration, Instant};

use anyhow::{anyhow, bail, Context, Result};

use super::inputs::Inputs;
use super::stats::Summary;
use xtask::display::{lines_of, wait_for_line, xdotool, Display};

/// The window's size in logical pixels (the default, as a student opens it), and the
/// panel's share of it.
const WINDOW: [i32; 2] = [960, 640];

pub struct ProbeRow {
    /// The build and the model.
    pub label: String,
    /// What the pinned pixel shows (a material, or `none`).
    pub material: String,
    /// Change → the first frame drawn after it (the view updated), ms.
    pub frame: Summary,
    /// Change → the panel showing its values, ms.
    pub latency: Summary,
    /// Of it, the reference's time on its thread, and the GPU's pixel after the frame, ms.
    pub reference: Summary,
    pub gpu: Summary,
    /// The frame interval while the light turns (a change every frame), ms: with the
    /// pixel pinned, and after it is unpinned.
    pub turning: [Summary; 2],
}

/// The ball and the heavy house, in the release and the debug build, `4 × runs`
/// changes each.
pub fn measure_all(display: &Display, inputs: &Inputs, runs: usize) -> Result<Vec<ProbeRow>> {
    let release = super::watched_binary(true)?;
    let debug = super::watched_binary(false)?;
    let large = super::scene::prepare(&inputs.folder)?.large;
    let heavy = ["--model".into(), large.display().to_string()]
        .into_iter()
        .chain(["--envmap".into(), inputs.cube_map.display().to_string()])
        .collect::<Vec<String>>();
    let mut windows = Vec::new();
    for (build, binary) in [("release", &release), ("debug", &debug)] {
        windows.push((
            format!("{build}, shader ball"),
            binary.as_path(),
            Vec::new(),
        ));
        windows.push((
            format!("{build}, heavy house"),
            binary.as_path(),
            heavy.clone(),
        ));
    }
    measure(display, &windows, 4 * runs)
}

/// `changes` changes in each of the windows `(label, binary, args)`.
pub fn measure(
    display: &Display,
    windows: &[(String, &Path, Vec<String>)],
    changes: usize,
) -> Result<Vec<ProbeRow>> {
    let mut rows = Vec::new();
    for (label, binary, args) in windows {
        eprintln!("pixel values: {label} …");
        rows.push(measure_one(display, label, binary, args, changes)?);
    }
    Ok(rows)
}

fn measure_one(
    display: &Display,
    label: &str,
    binary: &Path,
    args: &[String],
    changes: usize,
) -> Result<ProbeRow> {
    let times = in_window(display, binary, args, |errors, output| {
        pin_and_time(display, errors, output, changes)
    });
    let ((material, [frame, latency, reference, gpu]), turning) = times
        .and_then(|times| {
            // The light turning from the start: a change every frame.
            let args = [args, &["--set".into(), "light.yaw_speed=30".into()]].concat();
            let turning = in_window(display, binary, &args, |errors, _| turning(display, errors));
            Ok((times, turning?))
        })
        .with_context(|| label.to_string())?;
    Ok(ProbeRow {
        label: label.to_string(),
        material,
        frame: Summary::of(&frame),
        latency: Summary::of(&latency),
        reference: Summary::of(&reference),
        gpu: Summary::of(&gpu),
        turning,
    })
}

/// `measure` on the window `binary args`, its stderr and stdout line by line, after its
/// first frame.
fn in_window<T>(
    display: &Display,
    binary: &Path,
    args: &[String],
    measure: impl FnOnce(&Receiver<String>, &Receiver<String>) -> Result<T>,
) -> Result<T> {
    let mut child = Command::new(binary)
        .args(args)
        .args(["--size", &format!("{}x{}", WINDOW[0], WINDOW[1])])
        .env("DISPLAY", &display.name)
        .env("SHADING_LAB_MARK_FIRST_FRAME", "1")
        .env("SHADING_LAB_MARK_FRAMES", "1")
        .env("SHADING_LAB_MARK_PROBE", "1")
        .env(super::WATCHED_STEP.0, super::WATCHED_STEP.1)
        .env_remove("WINIT_X11_SCALE_FACTOR")
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .with_context(|| format!("cannot start {}", binary.display()))?;
    let errors = lines_of(child.stderr.take().expect("piped stderr"));
    let output = lines_of(child.stdout.take().expect("piped stdout"));
    let first = wait_for_line(&errors, Duration::from_secs(120), |l| {
        l == "first frame done"
    });
    let result = match first {
        Ok(_) => measure(&errors, &output),
        Err(other) => Err(anyhow!("no first frame: {other:?}")),
    };
    let _ = child.kill();
    let _ = child.wait();
    result
}

/// The material pinned; per change, ms: the first frame, the values shown, and of
/// that the reference's and the GPU's parts.
type Times = (String, [Vec<f64>; 4]);

fn pin_and_time(
    display: &Display,
    errors: &Receiver<String>,
    output: &Receiver<String>,
    changes: usize,
) -> Result<Times> {
    // The 3D view's middle, right of the 400 px panel (scale factor 1).
    let panel = lab_window::ui::PANEL_WIDTH as i32;
    let (x, y) = (panel + (WINDOW[0] - panel) / 2, WINDOW[1] / 2);
    let at = [x.to_string(), y.to_string()];
    xdotool(&display.name, &["mousemove", "--sync", &at[0], &at[1]]);
    xdotool(&display.name, &["click", "1"]);
    shown(errors, Instant::now(), Duration::from_secs(120))?;
    let material = std::iter::from_fn(|| output.recv_timeout(Duration::from_secs(10)).ok())
        .find_map(|l| l.strip_prefix("material = ").map(str::to_string))
        .context("the pin printed no material")?;
    let mut times: [Vec<f64>; 4] = Default::default();
    for change in 0..changes {
        std::thread::sleep(Duration::from_millis(300));
        let _ = errors.try_iter().count(); // frames before the change
        let button = if change % 2 == 0 { "4" } else { "5" };
        let start = Instant::now();
        xdotool(&display.name, &["click", button]);
        let limit = Duration::from_secs(60);
        let took = shown(errors, start, limit).with_context(|| format!("change {change}"))?;
        for (list, ms) in times.iter_mut().zip(took) {
            list.push(ms);
        }
    }
    Ok((material, times))
}

/// The frame interval with the light turning: pinned and unpinned in turns, by clicks
/// on the view's middle (the marker, once pinned), three times each.
fn turning(display: &Display, errors: &Receiver<String>) -> Result<[Summary; 2]> {
    let panel = lab_window::ui::PANEL_WIDTH as i32;
    let (x, y) = (panel + (WINDOW[0] - panel) / 2, WINDOW[1] / 2);
    let at = [x.to_string(), y.to_string()];
    xdotool(&display.name, &["mousemove", "--sync", &at[0], &at[1]]);
    let (mut pinned, mut unpinned) = (Vec::new(), Vec::new());
    for _ in 0..3 {
        unpinned.extend(intervals(errors, 30)?);
        xdotool(&display.name, &["click", "1"]);
        pinned.extend(intervals(errors, 30)?);
        xdotool(&display.name, &["click", "1"]);
    }
    Ok([Summary::of(&pinned), Summary::of(&unpinned)])
}

/// The intervals of `frames` frames, ms, after 5 of warm-up.
fn intervals(errors: &Receiver<String>, frames: usize) -> Result<Vec<f64>> {
    let mut at = Vec::new();
    while at.len() < frames + 6 {
        let line = (errors.recv_timeout(Duration::from_secs(30)))
            .context("the window stopped drawing while the light turns")?;
        if line == "frame done" {
            at.push(Instant::now());
        }
    }
    Ok((at[5..].windows(2))
        .map(|w| (w[1] - w[0]).as_secs_f64() * 1000.0)
        .collect())
}

/// Waits for `pixel values shown; reference R ms; gpu G ms`; ms from `start` to the
/// first `frame done` and to that line, then R and G.
fn shown(errors: &Receiver<String>, start: Instant, limit: Duration) -> Result<[f64; 4]> {
    let end = Instant::now() + limit;
    let (mut other, mut frame) = (Vec::new(), None);
    let since = |start: Instant| start.elapsed().as_secs_f64() * 1000.0;
    while let Ok(line) = errors.recv_timeout(end.saturating_duration_since(Instant::now())) {
        if let Some(rest) = line.strip_prefix("pixel values shown; reference ") {
            let shown = since(start);
            let (reference, gpu) = (rest.split_once(" ms; gpu ")).context("the GPU's time")?;
            let gpu = gpu.trim_end_matches(" ms").parse()?;
            return Ok([frame.unwrap_or(shown), shown, reference.parse()?, gpu]);
        }
        if line == "frame done" {
            frame.get_or_insert_with(|| since(start));
        } else {
            other.push(line);
        }
    }
    bail!("no `pixel values shown` from the window within {limit:?}: {other:?}")
}

/// The rows of the results table.
pub fn rows(rows: &[ProbeRow], w: &mut String) {
    use std::fmt::Write as _;
    for r in rows {
        let _ = writeln!(
            w,
            "| change → the Pixel section's values updated, in the window (step 9, {}, pinned on {}: a wheel notch) | median {:.0} ms, p95 {:.0} ms (n={}), the view itself updated at median {:.0} ms; of it the reference on its thread: median {:.1} ms, p95 {:.1} ms; the GPU's pixel after the frame: median {:.1} ms. Frame interval with the light turning: {:.1} ms pinned, {:.1} ms unpinned | | | |",
            r.label,
            r.material,
            r.latency.median,
            r.latency.p95,
            r.latency.count,
            r.frame.median,
            r.reference.median,
            r.reference.p95,
            r.gpu.median,
            r.turning[0].median,
            r.turning[1].median,
        );
    }
}
