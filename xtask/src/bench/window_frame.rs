//! The frame interval in the real window, against the same view headless and against a
//! bare GL loop in the same kind of window. Each runs in its own process with the same
//! driver settings, and prints `frame done` after each frame (the step binary does so with
//! `SHADING_LAB_MARK_FRAMES`); the interval is timed here, between those lines, so all
//! three are timed alike. They take turns, run by run.
//!
//! - window: the release step binary, `--frames N`, its 3D view 960×640 beside the
//!   panel; the panel still, or with the light turning (a value in it changes each frame);
//! - bare window: a window made with the window's own GL setup (`tools::create_window`),
//!   the same size, drawing `bare::BareFrame` (the lab's draw calls and nothing else) into
//!   the same viewport, then the same buffer swap; no panel, no UI;
//! - headless: `Lab::render` into a 960×640 sRGB framebuffer object, then `glFinish`.
//!
//! The last two are this program's own children (`window_frame_child.rs`).

use std::io::{BufRead, BufReader};
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::Instant;

use anyhow::{bail, Context, Result};
use lab_window::ui::PANEL_WIDTH;

use super::frame::{HEIGHT, WIDTH};
use super::inputs::Inputs;
use super::stats::Summary;
use super::{debug_binary, release_binary, scene};
use xtask::display::Display;

const WARM_UP: usize = 20;

/// One way of drawing frames, and the arguments of the step binary or of the child.
#[derive(Clone, Copy, PartialEq)]
pub enum Kind {
    Window,
    /// The window with the light turning, so that the panel changes every frame.
    WindowPanelChanging,
    Bare,
    /// The bare loop in a window made through EGL (on X11 the window takes GLX).
    BareEgl,
    Headless,
    /// The window 10 px wider than its panel: the panel's cost alone, nearly.
    PanelAlone,
    /// The window in the debug build, as `cargo run` gives it.
    WindowDebug,
    /// The window with llvmpipe's quick compiles (`tools::QUICK_SHADER_COMPILES`); every
    /// other kind runs with the driver's defaults, as the window does.
    WindowOtherCompiles,
}

impl Kind {
    pub fn label(self) -> &'static str {
        match self {
            Kind::Window => "window, panel still",
            Kind::WindowPanelChanging => "window, panel changing",
            Kind::Bare => "bare window loop",
            Kind::BareEgl => "bare window loop, EGL",
            Kind::Headless => "headless",
            Kind::WindowOtherCompiles => "window, quick compiles",
            Kind::PanelAlone => "window 10 px wider than the panel",
            Kind::WindowDebug => "window, debug build (`cargo run`)",
        }
    }

    fn child_name(self) -> &'static str {
        match self {
            Kind::Bare => "bare",
            Kind::BareEgl => "bare-egl",
            _ => "headless",
        }
    }
}

/// Frame intervals of one view, ms, for each kind measured.
pub struct WindowFrames {
    pub label: String,
    pub kinds: Vec<(Kind, Summary)>,
}

impl WindowFrames {
    pub fn median(&self, kind: Kind) -> Option<f64> {
        let found = self.kinds.iter().find(|(k, _)| *k == kind);
        found.map(|(_, summary)| summary.median)
    }

    /// One line: each kind's median, and the window's ratios to headless and to the bare loop.
    pub fn describe(&self) -> String {
        let mut parts: Vec<String> = (self.kinds.iter())
            .map(|(kind, s)| format!("{} {:.1} ms", kind.label(), s.median))
            .collect();
        if let (Some(w), Some(h), Some(b)) = (
            self.median(Kind::Window),
            self.median(Kind::Headless),
            self.median(Kind::Bare),
        ) {
            parts.push(format!(
                "window/headless {:.2}×, window/bare {:.2}×",
                w / h,
                w / b
            ));
        }
        parts.join("; ")
    }
}

/// Step `step`'s view with `args` (a model, a cube map), each of `kinds` in turns (the
/// windows from the release binary, or the debug one for `WindowDebug`),
/// `runs` rounds of `frames` frames; `env` is every process's driver settings.
pub fn measure(
    [binary, debug_binary]: [&Path; 2],
    display: &Display,
    label: &str,
    step: usize,
    args: &[String],
    kinds: &[Kind],
    (runs, frames): (usize, usize),
) -> Result<WindowFrames> {
    let mut samples = vec![Vec::new(); kinds.len()];
    for _ in 0..runs {
        for (kind, samples) in kinds.iter().zip(&mut samples) {
            let mut command = match kind {
                Kind::Window
                | Kind::WindowPanelChanging
                | Kind::WindowOtherCompiles
                | Kind::PanelAlone
                | Kind::WindowDebug => {
                    let binary = if *kind == Kind::WindowDebug {
                        debug_binary
                    } else {
                        binary
                    };
                    let mut command = Command::new(binary);
                    let view = if *kind == Kind::PanelAlone { 10 } else { WIDTH };
                    let width = PANEL_WIDTH as u32 + view;
                    command.args(["--size", &format!("{width}x{HEIGHT}")]);
                    command.args(["--frames", &(WARM_UP + frames).to_string()]);
                    if *kind == Kind::WindowPanelChanging {
                        command.args(["--set", "light.yaw_speed=40"]);
                    }
                    command.env("SHADING_LAB_MARK_FRAMES", "1");
                    command
                }
                _ => {
                    let mut command = super::child_process()?;
                    command.arg("--window-frame-child").arg(kind.child_name());
                    command.args([step.to_string(), (WARM_UP + frames).to_string()]);
                    command
                }
            };
            for (name, _) in lab_testkit::QUICK_SHADER_COMPILES {
                command.env_remove(name);
            }
            let env: &[_] = match kind {
                Kind::WindowOtherCompiles => &lab_testkit::QUICK_SHADER_COMPILES,
                _ => &[],
            };
            command
                .args(args)
                .env("DISPLAY", &display.name)
                .envs(env.iter().copied());
            samples.extend(intervals(command)?);
        }
    }
    Ok(WindowFrames {
        label: label.to_string(),
        kinds: kinds
            .iter()
            .zip(&samples)
            .map(|(k, s)| (*k, Summary::of(s)))
            .collect(),
    })
}

/// The intervals between a process's `frame done` lines after the warm-up, ms.
fn intervals(mut command: Command) -> Result<Vec<f64>> {
    command.stdout(Stdio::null()).stderr(Stdio::piped());
    let mut child = command
        .spawn()
        .context("cannot start a frame-interval run")?;
    let stderr = child.stderr.take().expect("piped stderr");
    let (mut done, mut other) = (Vec::new(), Vec::new());
    for line in BufReader::new(stderr).lines() {
        let line = line?;
        match line.as_str() {
            "frame done" => done.push(Instant::now()),
            _ => other.push(line),
        }
    }
    let status = child.wait()?;
    if !status.success() || done.len() <= WARM_UP + 1 {
        bail!("{command:?} failed ({status}): {}", other.join("\n"));
    }
    let times = &done[WARM_UP..];
    Ok(times
        .windows(2)
        .map(|w| (w[1] - w[0]).as_secs_f64() * 1000.0)
        .collect())
}

/// The table: one row per view, the window's ratios to headless and to the bare loop with
/// their goals, and the extra kinds measured on step 9.
pub fn markdown(results: &[WindowFrames]) -> String {
    let mut out = String::from(
        "\nFrame interval in the window at 960×640 (its 3D view; the window is the panel wider), \
         against the same view headless (`glFinish` each frame) and a bare GL loop in the same \
         kind of window (same GL setup, size and swap; no panel), in turns, medians:\n\n\
         | view | window | bare window | headless | window / headless (goal ≤ 1.1) | \
         window / bare (goal ≤ 1.05) | also measured |\n|---|---|---|---|---|---|---|\n",
    );
    let verdict = |ratio: f64, goal: f64| match ratio <= goal {
        true => format!("{ratio:.2}×, met"),
        false => format!("{ratio:.2}×, **missed**"),
    };
    for r in results {
        let (Some(window), Some(bare), Some(headless)) = (
            r.median(Kind::Window),
            r.median(Kind::Bare),
            r.median(Kind::Headless),
        ) else {
            continue;
        };
        let extra: Vec<String> = (r.kinds.iter())
            .filter(|(k, _)| ![Kind::Window, Kind::Bare, Kind::Headless].contains(k))
            .map(|(k, s)| format!("{} {:.1} ms", k.label(), s.median))
            .collect();
        out += &format!(
            "| {} | {window:.1} ms | {bare:.1} ms | {headless:.1} ms | {} | {} | {} |\n",
            r.label,
            verdict(window / headless, 1.1),
            verdict(window / bare, 1.05),
            extra.join("; ")
        );
    }
    out
}

/// The window's frame interval for each step on the shader ball and for step 9 on the
/// houses, next to the bare window loop and headless; on step 9, also with the panel
/// changing, the bare loop through EGL, and the window with the other compile setting.
pub fn measure_all(
    display: &Display,
    inputs: &Inputs,
    (rounds, frames): (usize, usize),
) -> Result<Vec<WindowFrames>> {
    let mut results = Vec::new();
    let scenes = scene::prepare(&inputs.folder)?;
    let envmap = [
        "--envmap".to_string(),
        inputs.cube_map.display().to_string(),
    ];
    let model = |obj: &Path| ["--model".to_string(), obj.display().to_string()];
    let mut cases: Vec<(String, usize, Vec<String>)> = (1..=9)
        .map(|n| {
            (
                format!("{}, shader ball", all_steps::step(n).name),
                n,
                vec![],
            )
        })
        .collect();
    cases.push((
        "step 9, house".into(),
        9,
        [model(&scenes.small), envmap.clone()].concat(),
    ));
    cases.push((
        "step 9, heavy house".into(),
        9,
        [model(&scenes.large), envmap].concat(),
    ));
    for (label, step, args) in cases {
        let name = all_steps::step(step).name;
        let binaries = [release_binary(name)?, debug_binary(name)?];
        let mut kinds = vec![Kind::Window, Kind::Bare, Kind::Headless];
        if step == 9 {
            kinds.extend([
                Kind::WindowPanelChanging,
                Kind::BareEgl,
                Kind::WindowOtherCompiles,
                Kind::WindowDebug,
            ]);
            if args.is_empty() {
                kinds.push(Kind::PanelAlone); // on the shader ball
            }
        }
        eprintln!("window frame interval: {label} …");
        let result = measure(
            [&binaries[0], &binaries[1]],
            display,
            &label,
            step,
            &args,
            &kinds,
            (rounds, frames),
        )?;
        eprintln!("  {}", result.describe());
        results.push(result);
    }
    Ok(results)
}
