//! The pinned pixel's values as a student waits for them: the step 9 binary in a window
//! (the release build, and the debug build `cargo run` makes), a pixel pinned by a
//! click on the model, then the camera moved a wheel notch nearer and back again and
//! again. Each change is timed from just before the wheel's click to the window's
//! `pixel values shown` line (printed with `SHADING_LAB_MARK_PROBE`, after the swap of
//! the first frame whose panel shows that change's reference and GPU values); the line
//! also says how long the reference took on its thread.

use std::path::Path;
use std::process::{Command, Stdio};
use std::sync::mpsc::Receiver;
use std::time::{Duration, Instant};

use anyhow::{anyhow, bail, Context, Result};

use super::inputs::Inputs;
use super::stats::Summary;
use tests::display::{lines_of, wait_for_line, xdotool, Display};

/// The window's size in logical pixels (the default, as a student opens it), and the
/// panel's share of it.
const WINDOW: [i32; 2] = [960, 640];

pub struct ProbeRow {
    /// The build and the model.
    pub label: String,
    /// What the pinned pixel shows (a material, or `none`).
    pub material: String,
    /// Change → the panel showing its values, ms.
    pub latency: Summary,
    /// Of it, the reference's time on its thread, and the GPU's pixel after the frame, ms.
    pub reference: Summary,
    pub gpu: Summary,
}

/// The ball and the heavy house, in the release and the debug build, `4 × runs`
/// changes each.
pub fn measure_all(display: &Display, inputs: &Inputs, runs: usize) -> Result<Vec<ProbeRow>> {
    let release = super::release_binary("step09_emissive")?;
    let debug = super::debug_binary("step09_emissive")?;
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
    let mut child = Command::new(binary)
        .args(args)
        .args(["--size", &format!("{}x{}", WINDOW[0], WINDOW[1])])
        .env("DISPLAY", &display.name)
        .env("SHADING_LAB_MARK_FIRST_FRAME", "1")
        .env("SHADING_LAB_MARK_PROBE", "1")
        .env_remove("WINIT_X11_SCALE_FACTOR")
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .with_context(|| format!("cannot start {}", binary.display()))?;
    let errors = lines_of(child.stderr.take().expect("piped stderr"));
    let output = lines_of(child.stdout.take().expect("piped stdout"));
    let result = pin_and_time(display, &errors, &output, changes);
    let _ = child.kill();
    let _ = child.wait();
    let (material, latency, [reference, gpu]) = result.with_context(|| label.to_string())?;
    Ok(ProbeRow {
        label: label.to_string(),
        material,
        latency: Summary::of(&latency),
        reference: Summary::of(&reference),
        gpu: Summary::of(&gpu),
    })
}

/// The material pinned; the latencies, and the reference's and the GPU's parts, ms.
type Times = (String, Vec<f64>, [Vec<f64>; 2]);

fn pin_and_time(
    display: &Display,
    errors: &Receiver<String>,
    output: &Receiver<String>,
    changes: usize,
) -> Result<Times> {
    wait_for_line(errors, Duration::from_secs(120), |l| {
        l == "first frame done"
    })
    .map_err(|other| anyhow!("no first frame: {other:?}"))?;
    // The 3D view's middle, right of the 400 px panel (scale factor 1).
    let panel = common::tools::PANEL_WIDTH as i32;
    let (x, y) = (panel + (WINDOW[0] - panel) / 2, WINDOW[1] / 2);
    let at = [x.to_string(), y.to_string()];
    xdotool(&display.name, &["mousemove", "--sync", &at[0], &at[1]]);
    xdotool(&display.name, &["click", "1"]);
    shown(errors, Duration::from_secs(120))?;
    let material = std::iter::from_fn(|| output.recv_timeout(Duration::from_secs(10)).ok())
        .find_map(|l| l.strip_prefix("material = ").map(str::to_string))
        .context("the pin printed no material")?;
    let (mut latency, mut reference, mut gpu) = (Vec::new(), Vec::new(), Vec::new());
    for change in 0..changes {
        std::thread::sleep(Duration::from_millis(150));
        let button = if change % 2 == 0 { "4" } else { "5" };
        let start = Instant::now();
        xdotool(&display.name, &["click", button]);
        let limit = Duration::from_secs(60);
        let took = shown(errors, limit).with_context(|| format!("change {change}"))?;
        latency.push(start.elapsed().as_secs_f64() * 1000.0);
        reference.push(took[0]);
        gpu.push(took[1]);
    }
    Ok((material, latency, [reference, gpu]))
}

/// Waits for `pixel values shown; reference R ms; gpu G ms`; R and G.
fn shown(errors: &Receiver<String>, limit: Duration) -> Result<[f64; 2]> {
    let end = Instant::now() + limit;
    let mut other = Vec::new();
    while let Ok(line) = errors.recv_timeout(end.saturating_duration_since(Instant::now())) {
        if let Some(rest) = line.strip_prefix("pixel values shown; reference ") {
            let (reference, gpu) = (rest.split_once(" ms; gpu ")).context("the GPU's time")?;
            return Ok([reference.parse()?, gpu.trim_end_matches(" ms").parse()?]);
        }
        other.push(line);
    }
    bail!("no `pixel values shown` from the window within {limit:?}: {other:?}")
}

/// The rows of the results table.
pub fn rows(rows: &[ProbeRow], w: &mut String) {
    use std::fmt::Write as _;
    for r in rows {
        let _ = writeln!(
            w,
            "| change → the Pixel section's values updated, in the window (step 9, {}, pinned on {}: a wheel notch) | median {:.0} ms, p95 {:.0} ms (n={}); of it the reference on its thread: median {:.1} ms, p95 {:.1} ms; the GPU's pixel after the frame: median {:.1} ms | | | |",
            r.label,
            r.material,
            r.latency.median,
            r.latency.p95,
            r.latency.count,
            r.reference.median,
            r.reference.p95,
            r.gpu.median,
        );
    }
}
