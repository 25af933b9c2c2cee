//! llvmpipe's knobs between a shader edit and the frame rate: Mesa compiles every shader
//! with LLVM at -O2 for the CPU's widest vectors, or at -O0 with `GALLIVM_PERF=nopt`, and
//! for 128-bit vectors with `LP_NATIVE_VECTOR_WIDTH=128`. After an edit, the wait is one
//! LLVM compile of the step's fragment shader, so each shows the edit sooner and then
//! draws every frame slower. The driver reads the settings once, when it loads, so each
//! runs in a child process (`bench --compile-level-child`), and they take turns so that
//! the machine's load hits all alike.

use std::path::Path;

use anyhow::{bail, Context, Result};
use lab_render::headless::HeadlessContext;

use super::stats::Summary;

const ROUNDS: usize = 3;
const EDITS: usize = 12;
const FRAMES: usize = 100;

pub struct Side {
    /// Shader edit → new shader drawn, ms: each child's median.
    pub reload: Summary,
    /// Step 9 frame at 960×640, ms: each child's median.
    pub frame: Summary,
}

/// The driver settings compared, each with what it sets: the default (the window's), the quick
/// (`tools::QUICK_SHADER_COMPILES`), and -O0 alone.
pub const SETTINGS: [(&str, &[(&str, &str)]); 3] = [
    (
        "the driver's default compile (-O2, the CPU's widest vectors)",
        &[],
    ),
    (
        "the quick compiles (`GALLIVM_PERF=nopt LP_NATIVE_VECTOR_WIDTH=128`: -O0, 128-bit vectors)",
        &lab_testkit::QUICK_SHADER_COMPILES,
    ),
    (
        "`GALLIVM_PERF=nopt` alone (-O0)",
        &[("GALLIVM_PERF", "nopt")],
    ),
];

/// One [`Side`] per entry of [`SETTINGS`], in its order.
pub struct CompileLevel {
    pub sides: Vec<Side>,
}

/// The child's side: one reload measurement and one step-9 frame measurement, printed as
/// one line of `key=value` numbers for the parent.
pub fn child(folder: &Path) -> Result<()> {
    let context = HeadlessContext::new()?;
    let reload = super::reload::measure(&context, folder, EDITS)?;
    let frame = super::frame::measure_step(&context, 9, FRAMES)?;
    println!(
        "reload_ms={} frame_ms={}",
        reload.latency.median, frame.lab.median
    );
    Ok(())
}

pub fn measure(folder: &Path) -> Result<CompileLevel> {
    let mut samples = vec![(Vec::new(), Vec::new()); SETTINGS.len()];
    for _ in 0..ROUNDS {
        for ((_, variables), (reloads, frames)) in SETTINGS.iter().zip(&mut samples) {
            let mut command = super::child_process()?;
            command.arg("--compile-level-child").arg(folder);
            for (name, _) in lab_testkit::QUICK_SHADER_COMPILES {
                command.env_remove(name);
            }
            command.envs(variables.iter().copied());
            let output = command.output().context("cannot run the bench's child")?;
            let text = String::from_utf8_lossy(&output.stdout);
            if !output.status.success() {
                bail!(
                    "the child failed: {}",
                    String::from_utf8_lossy(&output.stderr)
                );
            }
            let value = |key: &str| -> Result<f64> {
                text.split_whitespace()
                    .find_map(|pair| pair.strip_prefix(key)?.strip_prefix('='))
                    .with_context(|| format!("no {key} in the child's output {text:?}"))?
                    .parse()
                    .map_err(Into::into)
            };
            reloads.push(value("reload_ms")?);
            frames.push(value("frame_ms")?);
        }
    }
    let side = |(reloads, frames): &(Vec<f64>, Vec<f64>)| Side {
        reload: Summary::of(reloads),
        frame: Summary::of(frames),
    };
    Ok(CompileLevel {
        sides: samples.iter().map(side).collect(),
    })
}
