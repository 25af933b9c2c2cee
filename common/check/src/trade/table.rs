//! A step's trade table: every variant of every trade that has more than one, each
//! drawn with the lab's other variants, its error against the f64 reference and its
//! cost, for the lab's view. `cargo xtask tradeoffs` and the handout's teacher edition
//! print it; the numbers are `--stats --trade NAME=VARIANT`'s for the same view.

use std::sync::Arc;

use anyhow::Result;

use super::error::ImageError;
use super::measure::{self, Cost, Reference};
use lab_render::lab::Lab;
use lab_scene::trade::{Selection, Trade, TRADES};

/// One variant, measured.
#[derive(Clone, Debug)]
pub struct Row {
    pub trade: Trade,
    pub variant: &'static str,
    /// The lab's own variant of the trade.
    pub is_lab: bool,
    /// Every pixel against the f64 reference.
    pub error: ImageError,
    pub cost: Cost,
    /// The MSAA samples GL gave (0 for a single-sampled frame): fewer than asked where
    /// the driver has no more.
    pub samples: i32,
}

/// The trades of `step` worth a table: those with more than one variant to draw.
pub fn trades(step: usize) -> impl Iterator<Item = Trade> {
    (TRADES.iter())
        .filter(move |t| t.applies_to(step))
        .filter(|t| t.variants.iter().filter(|v| v.built.is_ok()).count() > 1)
        .map(|t| t.trade)
}

/// Measures the rows of `lab`'s step at its settings' size, `frames` timed frames each;
/// `progress(done, all)` after each. The lab's picks are as they were after.
pub fn rows(
    gl: &Arc<glow::Context>,
    lab: &mut Lab,
    frames: usize,
    mut progress: impl FnMut(usize, usize),
) -> Result<Vec<Row>> {
    let step = lab.step.number() as usize;
    let size = lab.settings.size;
    let reference = Reference::render(&lab.model.data, &lab.settings, step, size)?;
    let mut wanted = Vec::new();
    for trade in trades(step) {
        for variant in trade.info().variants.iter().filter(|v| v.built.is_ok()) {
            wanted.push((trade, variant.name));
        }
    }
    let picks = lab.trade.selection.clone();
    let mut rows = Vec::new();
    for (done, &(trade, variant)) in wanted.iter().enumerate() {
        let mut selection = Selection::default();
        selection.set(trade, variant);
        lab.trade.set(selection);
        let measured = (|| -> Result<Row> {
            let frame = measure::render(gl, lab, size)?;
            Ok(Row {
                trade,
                variant,
                is_lab: variant == trade.info().lab,
                error: ImageError::between(&frame.codes, &reference.codes, None),
                cost: measure::cost(gl, lab, size, frames)?,
                samples: frame.samples,
            })
        })();
        match measured {
            Ok(row) => rows.push(row),
            Err(e) => {
                lab.trade.set(picks);
                return Err(e);
            }
        }
        progress(done + 1, wanted.len());
    }
    lab.trade.set(picks);
    Ok(rows)
}

/// The rows as a Markdown table: trade, variant, error (mean, p99, max codes, PSNR),
/// GPU and CPU time.
pub fn markdown(rows: &[Row]) -> String {
    let mut text = String::from(
        "| trade | variant | mean | p99 | max | PSNR | GPU ms | CPU ms |\n\
         |---|---|---:|---:|---:|---:|---:|---:|\n",
    );
    for row in rows {
        let lab = if row.is_lab { " (the lab's)" } else { "" };
        let given = match row.variant.parse::<i32>() {
            Ok(asked) if row.trade == Trade::Msaa && asked > 1 && row.samples != asked => {
                format!(" ({} given)", row.samples)
            }
            _ => String::new(),
        };
        let gpu = row.cost.gpu_ms.map_or("–".into(), |t| format!("{t:.2}"));
        let psnr = if row.error.psnr.is_finite() {
            format!("{:.1} dB", row.error.psnr)
        } else {
            "∞".into()
        };
        text += &format!(
            "| {} | `{}={}`{lab}{given} | {:.2} | {:.2} | {:.2} | {psnr} | {gpu} | {:.2} |\n",
            row.trade.info().title,
            row.trade.info().name,
            row.variant,
            row.error.mean,
            row.error.p99,
            row.error.max,
            row.cost.cpu_ms,
        );
    }
    text
}
