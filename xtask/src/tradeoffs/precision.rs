//! Row 4, precision: the GPU's f32 shading against the f64 reference, step by step, on
//! the interior pixels (the reference comparison's mask), and what each costs.

use std::sync::Arc;

use anyhow::Result;
use common::glow;

use super::frames;
use super::images::ImageError;
use super::references::{References, TIMED_RUNS};
use super::report::{self, Section, SummaryRow, Table, ERROR_COLUMNS};
use super::targets::ColourFormat;
use super::timing::{self, Contender, Timing};

/// What was measured: each step's f32 frame against the f64 one, and its time.
pub struct Precision {
    errors: Vec<ImageError>,
    timings: Vec<Timing>,
    /// The f64 reference's time per step, from the references.
    cpu_times: Vec<Timing>,
}

pub fn measure(
    gl: &Arc<glow::Context>,
    references: &References,
    frames_to_time: usize,
) -> Result<Precision> {
    let mut labs = Vec::new();
    let mut errors = Vec::new();
    for n in 1..=9 {
        let mut lab = frames::lab(gl, all_steps::step(n), None)?;
        let image = frames::render_exact(gl, &mut lab)?;
        errors.push(ImageError::between(
            &image,
            references.step(n),
            Some(&references.interior),
        ));
        labs.push(lab);
    }
    let mut targets = Vec::new();
    let mut contenders: Vec<Contender> = Vec::new();
    for lab in &mut labs {
        let (contender, target) = frames::contender(gl, lab, ColourFormat::Srgb8)?;
        contenders.push(contender);
        targets.push(target);
    }
    let timings = timing::time_in_turn(gl, &mut contenders, frames_to_time);
    drop(contenders);
    Ok(Precision {
        errors,
        timings,
        cpu_times: references.cpu_time.to_vec(),
    })
}

impl Precision {
    /// The section, and the summary's rows.
    pub fn report(&self, summary: &mut Vec<SummaryRow>) -> Section {
        let Precision {
            errors,
            timings,
            cpu_times,
        } = self;
        let mut section = Section::new(
            "4. Precision: GPU f32 against the f64 reference",
            "The GPU shades in 32-bit floats; the reference renders the same scene on the CPU \
             in f64 with its own rasterizer and texture filtering (`reference/`), with \
             the lab's formulas. Each step's exact (RGBA32F) frame is compared on the interior \
             pixels, where the value does not depend on how an edge is resolved (the reference \
             comparison's interior mask, background included); *px > 1 code* counts pixels that would show a \
             different 8-bit code by more than one. The f64 cost is one CPU thread, not an \
             optimized renderer: it says what exactness costs here, not what it must cost.",
        );
        let mut table = Table::new(
            &[
                &["step"][..],
                &ERROR_COLUMNS[..],
                &[
                    "GPU f32 ms / frame",
                    &format!("f64 reference ms / frame ({TIMED_RUNS} runs)"),
                ],
            ]
            .concat(),
        );
        for (i, error) in errors.iter().enumerate() {
            let n = i + 1;
            let mut cells = vec![all_steps::step(n).name.to_string()];
            cells.extend(report::error_cells(error));
            cells.push(timings[i].text());
            cells.push(timings_text(&cpu_times[i]));
            table.row(cells);
            summary.push(SummaryRow {
                trade: "4. precision".into(),
                variant: format!("step {n}: f32 GPU vs f64"),
                error: Some(*error),
                quantity: String::new(),
                cost: Some(timings[i]),
            });
        }
        section.paragraph(format!(
            "{} interior pixels per step.",
            errors.first().map_or(0, |e| e.pixels)
        ));
        section.table(&table);
        let worst = errors
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.max.total_cmp(&b.1.max))
            .map(|(i, e)| (i + 1, *e))
            .unwrap_or_default();
        let worst_mean = errors.iter().map(|e| e.mean).fold(0.0, f64::max);
        let speedup: Vec<f64> = (0..9)
            .map(|i| cpu_times[i].median / timings[i].median)
            .collect();
        let visible = errors.iter().map(|e| e.over_one_code).fold(0.0, f64::max);
        let verdict = if worst.1.max <= 1.0 {
            "no interior pixel of any step is more than one code off, so f64 buys nothing a \
         student can see"
                .to_string()
        } else {
            format!(
                "at most {} of a step's interior pixels are more than one code off",
                report::percent(visible)
            )
        };
        section.takeaway = format!(
            "The f32 frames are within {} codes of the f64 ones on average (the worst step's \
         mean); the largest single error is {} codes, in step {}, and {verdict}. The GPU \
         frame is {:.0}× to {:.0}× faster than the f64 one on the CPU.",
            report::codes(worst_mean),
            report::codes(worst.1.max),
            worst.0,
            speedup.iter().copied().fold(f64::INFINITY, f64::min),
            speedup.iter().copied().fold(0.0, f64::max),
        );
        section
    }
}

fn timings_text(t: &timing::Timing) -> String {
    format!(
        "{} (min {}, max {})",
        timing::ms(t.median),
        timing::ms(t.min),
        timing::ms(t.max)
    )
}
