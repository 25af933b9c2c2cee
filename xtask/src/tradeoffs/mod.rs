//! The speed–accuracy trade-offs the lab makes, measured on this machine:
//! `cargo xtask tradeoffs`.
//!
//! For each choice (output encoding, Fresnel, Blinn-Phong normalization, f32
//! precision, shading rate, anti-aliasing, mesh density) it renders the lab headless at
//! 960×640 with the choice and its alternatives, measures the error against a
//! reference and the frame time, prints a report and writes it to `docs/tradeoffs.md`.
//! Every number comes from the run. The variants live here only: shaders in
//! `xtask/shaders/tradeoffs/`, each a copy of a step's shader with one change.
//!
//! Options (`cargo xtask tradeoffs --help`): `--frames N` timed frames per contender
//! (default 60, at least 30), `--output PATH` (default `docs/tradeoffs.md`),
//! `--no-write` to only print.

mod antialiasing;
mod encoding;
mod frames;
mod fresnel;
mod images;
mod machine;
mod mesh_density;
mod normalization;
mod precision;
mod references;
mod report;
mod shading_rate;
mod steps;
use lab_check::trade::target as targets;
mod timing;

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{bail, Context as _, Result};
use lab_render::headless::HeadlessContext;

use self::machine::Machine;
use self::report::{Section, SummaryRow};

const MINIMUM_FRAMES: usize = 30;
const DEFAULT_FRAMES: usize = 60;

#[derive(clap::Args)]
pub struct Arguments {
    /// Timed frames per contender, at least 30
    #[arg(long, value_name = "N", default_value_t = DEFAULT_FRAMES)]
    frames: usize,
    /// Where to write the report [default: docs/tradeoffs.md]
    #[arg(long, value_name = "PATH")]
    output: Option<PathBuf>,
    /// Only print the report
    #[arg(long, conflicts_with = "output")]
    no_write: bool,
}

impl Arguments {
    fn output(&self) -> Option<PathBuf> {
        if self.no_write {
            return None;
        }
        // The xtask crate sits in the workspace root, beside docs/.
        let default = || {
            Path::new(env!("CARGO_MANIFEST_DIR"))
                .parent()
                .map(|root| root.join("docs/tradeoffs.md"))
        };
        self.output.clone().or_else(default)
    }
}

/// `cargo xtask tradeoffs [OPTIONS]`.
pub fn main(arguments: Arguments) -> Result<()> {
    if arguments.frames < MINIMUM_FRAMES {
        bail!("--frames must be at least {MINIMUM_FRAMES}");
    }
    let started = Instant::now();
    let load_before = machine::load_average();
    let idle_before = machine::load_one_minute();
    let context = HeadlessContext::new()?;
    let gl = &context.gl;
    let machine = Machine::describe(gl);
    eprintln!(
        "{} on {}; load {load_before}",
        machine.renderer, machine.cpu
    );

    let progress = |name: &str| eprintln!("[{:5.1} s] {name}", started.elapsed().as_secs_f64());
    progress("f64 reference frames");
    let references = references::References::render(gl)?;
    let mut summary: Vec<SummaryRow> = Vec::new();
    let mut sections: Vec<Section> = Vec::new();
    let frames = arguments.frames;

    progress("1. output encoding");
    sections.push(encoding::measure(gl, &references, frames)?.report(&mut summary));
    progress("2. Fresnel");
    sections.push(fresnel::measure(gl, &references, frames)?.report(&mut summary));
    progress("3. Blinn-Phong normalization");
    sections.push(normalization::measure(gl, frames)?.report(&mut summary));
    progress("4. precision");
    sections.push(precision::measure(gl, &references, frames)?.report(&mut summary));
    progress("5. shading rate");
    sections.push(shading_rate::measure(gl, &references, frames)?.report(&mut summary));
    progress("6. anti-aliasing");
    sections.push(antialiasing::measure(gl, &references, frames)?.report(&mut summary));
    progress("7. mesh density");
    sections.push(mesh_density::measure(gl, frames)?.report(&mut summary));
    progress("8. each step's trades, from the trade module");
    sections.push(steps::measure(gl, frames)?);
    progress("done");

    let load_after = machine::load_average();
    let text = document(
        &machine,
        &load_before,
        &load_after,
        frames,
        started.elapsed().as_secs_f64(),
        &summary,
        &sections,
    );
    println!("{text}");
    if let Some(path) = &arguments.output() {
        std::fs::write(path, &text).with_context(|| format!("writing {}", path.display()))?;
        eprintln!("wrote {}", path.display());
    }
    if idle_before.is_nan() || idle_before >= 0.5 {
        eprintln!(
            "note: the 1-minute load average was {idle_before} when the run started; for \
             final numbers rerun when the machine is idle (below 0.5)"
        );
    }
    Ok(())
}

fn document(
    machine: &Machine,
    load_before: &str,
    load_after: &str,
    frames: usize,
    seconds: f64,
    summary: &[SummaryRow],
    sections: &[Section],
) -> String {
    let mut text = String::from(
        "# The speed–accuracy trade-offs of the lab, measured\n\n\
         Generated by `cargo xtask tradeoffs` (do not edit: rerun it). \
         Every number below comes from that run.\n\n",
    );
    text += &format!(
        "- Machine: {} ({} cores), `{}`\n- Renderer: {}, OpenGL {}\n- Date: {}; load \
         average (1, 5, 15 min) {} before and {} after the run (which itself keeps both \
         llvmpipe threads busy), which took {:.0} s\n- \
         Frames: 960×640 headless; each time is the median of {} frames after {} warm-up \
         frames, from the first GL call to the return of `glFinish`, with the p10–p90 \
         spread; the contenders of a comparison take turns frame by frame, so times compare \
         best within a table (other processes' load moves whole rows). The costs are this \
         renderer's: a software rasterizer pays for pixels, samples and triangles on the CPU \
         cores, so on a GPU the ratios differ\n\n",
        machine.cpu,
        machine.cores,
        machine.uname,
        machine.renderer,
        machine.gl_version,
        machine.date,
        load_before,
        load_after,
        seconds,
        frames,
        timing::WARM_UP_FRAMES,
    );
    text += "Errors are in 8-bit sRGB codes (0–255), the unit seen on screen: a linear float \
        frame is encoded with the exact sRGB curve (clamped to [0, 1]) and not rounded, so \
        sub-code errors show; frames read from 8-bit targets are their integer codes. \
        *mean* is over all channels of the compared pixels (each section says which), *p99* \
        is the per-pixel largest channel error that 99% of those pixels stay within, *PSNR* \
        is 10·log10(255²/MSE) over them. \
        The f64 reference is the independent CPU renderer in `reference/`.\n\n";
    text += "## Summary\n\n";
    text += &report::summary_table(summary).markdown();
    text += "\n";
    for section in sections {
        text += &section.markdown();
        text += "\n";
    }
    text
}
