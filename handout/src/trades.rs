//! The teacher's edition's trade table: each trade of the step with more than one
//! variant, each variant's error against the f64 reference and its cost at the default
//! view, from the lab's trade module (`lab_check::trade::table`, the rows of the window's
//! Trade section, `--stats --trade` and `cargo xtask tradeoffs`). One short paragraph,
//! so that the step still fits its sheet.

use lab_check::trade::table::Row;
use lab_scene::trade::Trade;

use crate::highlight::escape;
use crate::layout::{self, Block};
use crate::model::StepPage;
use crate::pieces;

/// Timed frames per variant: the handout shows the order of the costs, not a benchmark.
pub const FRAMES: usize = 5;

/// The paragraph, or nothing where the step has no rows.
pub fn block(page: &StepPage) -> Option<Block> {
    let (rows, [width, height]) = (&page.trades.rows, page.trades.size);
    if rows.is_empty() {
        return None;
    }
    let mut trades: Vec<Trade> = rows.iter().map(|r| r.trade).collect();
    trades.dedup();
    let lead = format!(
        "Trades at {width}×{height}, error against the f64 reference in codes (mean/max) \
         and GPU ms a frame, * the lab's (--trade NAME=VARIANT --stats):"
    );
    let mut text = lead.clone();
    let mut html = escape(&lead);
    for trade in trades {
        let cells: Vec<String> = (rows.iter().filter(|r| r.trade == trade))
            .map(cell)
            .collect();
        let cells = cells.join(" · ");
        text += &format!(" {}: {cells}.", trade.info().name);
        html += &format!(" <b>{}</b>: {}.", trade.info().name, escape(&cells));
    }
    Some(pieces::paragraph(&html, &text, layout::NOTE, "note", WHAT))
}

/// `blocks` with the trade table replaced by a line that says where it is, for a sheet
/// it does not fit; `None` when there is no table.
pub fn shorter(blocks: &[Block]) -> Option<Vec<Block>> {
    let at = blocks.iter().position(|b| b.what == WHAT)?;
    let text = "Trades: no room for the table on this sheet; cargo xtask tradeoffs has it.";
    let mut blocks = blocks.to_vec();
    blocks[at] = pieces::paragraph(&escape(text), text, layout::NOTE, "note", WHAT);
    Some(blocks)
}

const WHAT: &str = "the trade table";

/// `pow 1.52/82 1.10`, the lab's marked with `*`.
fn cell(row: &Row) -> String {
    let lab = if row.is_lab { "*" } else { "" };
    let time = (row.cost.gpu_ms).map_or_else(
        || format!("CPU {:.2}", row.cost.cpu_ms),
        |t| format!("{t:.2}"),
    );
    format!(
        "{}{lab} {:.2}/{:.0} {time}",
        row.variant, row.error.mean, row.error.max
    )
}
