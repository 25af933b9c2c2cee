//! What a student's frames are compared with: the check's size and thresholds, the
//! candidates (mistakes, the previous step), and the step's own frames.

use std::path::PathBuf;
use std::time::Duration;

use super::views::View;
use lab_render::step::Step;

/// The size the views are rendered at: big enough that a highlight covers many pixels.
pub const CHECK_SIZE: [u32; 2] = [384, 256];

/// A student's render may take this many times the step's own shader's time on a view
/// before it is stopped as a runaway, and never less than `RENDER_FLOOR`: far above the
/// spread of timings on a loaded machine (two cores shared with the window or a build),
/// far below an endless loop.
pub const RENDER_MULTIPLE: u32 = 25;
pub const RENDER_FLOOR: Duration = Duration::from_secs(5);

/// A frame the student's may look like instead of the step's: a mistake, or the
/// previous step's shader (the section's change not made).
#[derive(Clone, Debug, PartialEq)]
pub struct Candidate {
    /// What it looks like, e.g. `the half vector is not normalized`.
    pub title: String,
    /// The lab section that explains it.
    pub section: String,
    /// The file it comes from (a mistake file, or the previous step's shader).
    pub path: PathBuf,
    pub source: String,
    /// The previous step's shader rather than a mistake.
    pub previous_step: bool,
}

/// A view passes when no pixel's channel differs by more than `MAX_CODES` codes of 255
/// from the step's own shader, and at most 1 % differ by more than `P99_CODES`: loose
/// enough for rounding when a formula is computed in another order (docs/exercises.md
/// has the measured numbers), tight enough for every mistake the lab names.
pub const MAX_CODES: u8 = 3;
pub const P99_CODES: u8 = 1;

/// What a student's frames are compared with, rendered once per step.
pub struct References {
    pub step: Step,
    pub views: Vec<View>,
    /// The step's own shader's frames, one per view.
    pub expected: Vec<image::RgbImage>,
    /// Seconds the step's own shader took on each view.
    pub seconds: Vec<f64>,
    /// Each candidate with its frames.
    pub candidates: Vec<(Candidate, Vec<image::RgbImage>)>,
    /// Per 2D map the step's shader samples, what it is called and the frames of the
    /// step's shader with that lookup white (a material without the map): where they
    /// differ from `expected`, the map shows.
    pub maps: Vec<(&'static str, Vec<image::RgbImage>)>,
    /// Whether the step's shader reads the light (step 1's does not).
    pub reads_light: bool,
}

impl References {
    /// How long a student's render of each view may take: `RENDER_MULTIPLE` times the
    /// step's own, at least `RENDER_FLOOR` (twice that for the first view, whose draw
    /// also compiles the shader for the driver), at most `ceiling`.
    pub fn caps(&self, ceiling: Duration) -> Vec<Duration> {
        (self.seconds.iter().enumerate())
            .map(|(i, &s)| {
                let floor = if i == 0 {
                    RENDER_FLOOR * 2
                } else {
                    RENDER_FLOOR
                };
                Duration::from_secs_f64(s * RENDER_MULTIPLE as f64)
                    .max(floor)
                    .min(ceiling.max(Duration::from_millis(1)))
            })
            .collect()
    }

    /// The heat map of a student's frame against the step's, for view `index`.
    pub fn heat_map(&self, index: usize, frame: &image::RgbImage) -> image::RgbImage {
        super::heatmap::heat_map(frame, &self.expected[index])
    }
}
