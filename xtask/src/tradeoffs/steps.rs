//! The last section: each step's trade table as the lab's trade module measures it
//! (`lab_check::trade::table`), the rows the window's Trade section, `--stats --trade`
//! and the handout's teacher edition give for the same view.

use std::sync::Arc;

use anyhow::Result;
use common::glow;

use super::frames;
use super::report::Section;

pub fn measure(gl: &Arc<glow::Context>, frames_to_time: usize) -> Result<Section> {
    let mut section = Section::new(
        "8. Each step's trades, from the lab's trade module",
        &format!(
            "Every variant the lab itself draws (`--trade NAME=VARIANT`, the window's Trade \
             section), one trade at a time with the lab's other variants, at the lab's \
             default view of each step, {}×{}. The error is every pixel against the f64 \
             reference, in codes, as `--stats --trade` prints it; the times are medians of \
             {frames_to_time} frames, each waited for.",
            frames::WIDTH,
            frames::HEIGHT
        ),
    );
    for number in 1..=9 {
        let mut lab = frames::lab(gl, all_steps::step(number), None)?;
        let rows = lab_check::trade::table::rows(gl, &mut lab, frames_to_time, |_, _| {});
        section.body.push(format!(
            "**Step {number}**\n\n{}",
            lab_check::trade::table::markdown(&rows?)
        ));
    }
    section.takeaway = "the same numbers as the window's Trade section and `--stats --trade` for \
        the same view; the sections above measure the choices in more detail."
        .into();
    Ok(section)
}
