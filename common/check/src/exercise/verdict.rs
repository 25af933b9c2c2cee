//! Judging a student's frames against the step's and the known mistakes': pass or fail
//! per view, a mistake's name only when it explains the difference, and otherwise what
//! differs in words.

use std::fmt::Write as _;

use super::references::{Candidate, References, MAX_CODES, P99_CODES};

mod differs;
pub mod unchanged;

/// A candidate is named only when the student's frames are at most this fraction as far
/// from its frames as from the step's (the mean code difference over the views): then it
/// explains most of the difference. docs/exercises.md gives the measurements behind it.
pub const NAME_RATIO: f64 = 0.1;

/// How far one frame is from another, in 8-bit sRGB codes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Difference {
    /// Mean over all channels of all pixels.
    pub mean: f64,
    /// 99 % of the pixels have their largest channel difference at or under this.
    pub p99: u8,
    pub max: u8,
}

impl Difference {
    pub fn of(a: &image::RgbImage, b: &image::RgbImage) -> Difference {
        let (sum, histogram) = kernels::compare::difference_histogram(a.as_raw(), b.as_raw());
        let pixels: usize = histogram.iter().sum();
        let mut below = 0;
        let mut p99 = 0;
        for (codes, count) in histogram.iter().enumerate() {
            below += count;
            if below * 100 >= pixels * 99 {
                p99 = codes as u8;
                break;
            }
        }
        let max = histogram.iter().rposition(|&n| n > 0).unwrap_or(0) as u8;
        Difference {
            mean: sum as f64 / (pixels.max(1) * 3) as f64,
            p99,
            max,
        }
    }

    pub fn passes(&self) -> bool {
        self.max <= MAX_CODES && self.p99 <= P99_CODES
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct ViewResult {
    pub name: String,
    pub difference: Difference,
    /// Pixels whose colour is NaN or infinite (counted in a float render).
    pub non_finite: usize,
}

impl ViewResult {
    /// Within the tolerance, and no NaN or infinite pixel.
    pub fn passes(&self) -> bool {
        self.difference.passes() && self.non_finite == 0
    }
}

/// A known mistake (or the previous step's shader) and how well it explains the frames.
#[derive(Clone, Debug, PartialEq)]
pub struct LooksLike {
    pub candidate: Candidate,
    /// Mean code difference over the views from the candidate's frames, and from the step's.
    pub distance: f64,
    pub distance_to_step: f64,
    /// Views on which the frames match the candidate's within the tolerance.
    pub matching_views: usize,
}

impl LooksLike {
    /// `distance / distance_to_step`: 0 when the candidate explains all of the difference.
    pub fn ratio(&self) -> f64 {
        self.distance / self.distance_to_step.max(f64::MIN_POSITIVE)
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Verdict {
    pub views: Vec<ViewResult>,
    pub pass: bool,
    /// The mistake named: the nearest candidate, when it explains the difference.
    pub looks_like: Option<LooksLike>,
    /// The nearest candidate whether or not it is named (for reports).
    pub nearest: Option<LooksLike>,
    /// When no mistake is named: what differs, a phrase each.
    pub differs: Vec<String>,
    /// The compiler's warnings about the student's shader, when known.
    pub warnings: Vec<String>,
    /// On a failure, the pixel that differs most in the worst view.
    pub worst_pixel: Option<WorstPixel>,
    /// When the picture is the previous step's but the shader is not: where this
    /// section's term, which adds nothing, should show most.
    pub unchanged: Option<String>,
}

/// The pixel of a failing check to look at first: where the student's frame is furthest
/// from the answer's in the worst view, with the answer's terms there.
#[derive(Clone, Debug, PartialEq)]
pub struct WorstPixel {
    /// Index into the views.
    pub view: usize,
    /// In the view's image, origin top-left (as `--probe X,Y` takes it).
    pub x: u32,
    pub y: u32,
    /// The 8-bit sRGB codes of the student's frame and of the answer's there.
    pub student: [u8; 3],
    pub answer: [u8; 3],
    /// The student's linear value there, from the float frame the check counts NaNs in.
    pub student_linear: Option<[f32; 4]>,
    /// The answer's terms there from the reference, one `name = value` a line as
    /// `--probe` prints them; empty until `explain` fills them in.
    pub terms: Vec<String>,
    /// Why the terms could not be computed, if they could not.
    pub terms_error: Option<String>,
    /// The student's own variables there beside the answer's terms, a line each (see
    /// [`crate::probe::yours`]); empty where they were not read.
    pub yours: Vec<String>,
}

impl WorstPixel {
    /// The largest channel difference, in codes.
    pub fn codes(&self) -> u8 {
        (0..3)
            .map(|c| self.student[c].abs_diff(self.answer[c]))
            .max()
            .unwrap_or(0)
    }
}

impl Verdict {
    /// The view that differs most (by max, then mean).
    pub fn worst(&self) -> Option<usize> {
        (0..self.views.len()).max_by(|&a, &b| {
            let (a, b) = (&self.views[a].difference, &self.views[b].difference);
            (a.max, a.mean)
                .partial_cmp(&(b.max, b.mean))
                .unwrap_or(std::cmp::Ordering::Equal)
        })
    }

    pub fn non_finite(&self) -> usize {
        self.views.iter().map(|v| v.non_finite).sum()
    }
}

/// The mean over the views of the mean code difference, and the views within tolerance.
fn distance(frames: &[image::RgbImage], reference: &[image::RgbImage]) -> (f64, usize) {
    let differences: Vec<Difference> = (reference.iter().zip(frames))
        .map(|(r, f)| Difference::of(f, r))
        .collect();
    let sum: f64 = differences.iter().map(|d| d.mean).sum();
    let matching = differences.iter().filter(|d| d.passes()).count();
    (sum / frames.len().max(1) as f64, matching)
}

/// Judges a student's frames, one per view, with their NaN/infinite pixel counts.
pub fn judge(references: &References, frames: &[image::RgbImage], non_finite: &[usize]) -> Verdict {
    let views: Vec<ViewResult> = (references.views.iter().zip(&references.expected))
        .zip(frames)
        .enumerate()
        .map(|(i, ((view, expected), frame))| ViewResult {
            name: view.name.clone(),
            difference: Difference::of(frame, expected),
            non_finite: non_finite.get(i).copied().unwrap_or(0),
        })
        .collect();
    let pass = views.len() == references.views.len() && views.iter().all(ViewResult::passes);
    let own = distance(frames, &references.expected).0;
    // A file that passes is compared with nothing else.
    let nearest = (references.candidates.iter())
        .filter(|_| !pass)
        .map(|(candidate, reference)| {
            let (distance, matching_views) = distance(frames, reference);
            LooksLike {
                candidate: candidate.clone(),
                distance,
                distance_to_step: own,
                matching_views,
            }
        })
        .min_by(|a, b| a.distance.total_cmp(&b.distance));
    let looks_like = nearest.clone().filter(|n| n.distance <= NAME_RATIO * own);
    let mut verdict = Verdict {
        views,
        pass,
        looks_like,
        nearest,
        differs: Vec::new(),
        warnings: Vec::new(),
        worst_pixel: None,
        unchanged: None,
    };
    if !pass {
        verdict.worst_pixel = (verdict.worst()).and_then(|view| {
            let expected = references.expected.get(view)?;
            worst_in(view, frames.get(view)?, expected)
        });
    }
    if !pass && verdict.looks_like.is_none() {
        verdict.differs = differs::what_differs(references, frames, &verdict);
    }
    verdict
}

/// One line or a few: pass, or fail and what it looks like, or what differs.
pub fn summary(verdict: &Verdict) -> String {
    let mut warnings = String::new();
    for warning in &verdict.warnings {
        let _ = writeln!(warnings, "compiler: {warning}");
    }
    if verdict.pass {
        return format!("PASS: every view matches the step's own shader.\n{warnings}");
    }
    let failed = verdict.views.iter().filter(|v| !v.passes()).count();
    let mut text = format!("FAIL: {failed} of {} views differ.\n", verdict.views.len());
    if let Some(looks) = &verdict.looks_like {
        let _ = writeln!(
            text,
            "It looks like {} (mean {:.2} codes from that, {:.2} from the step's): see the lab's section {}.",
            looks.candidate.title, looks.distance, looks.distance_to_step, looks.candidate.section
        );
        if let Some(unchanged) = &verdict.unchanged {
            let _ = writeln!(text, "{unchanged}");
        }
    } else {
        let _ = writeln!(text, "No known mistake matches. What differs:");
        for phrase in &verdict.differs {
            let _ = writeln!(text, "- {phrase}");
        }
    }
    text + &warnings
}

impl References {
    /// Judges a student's frames, one per view (no NaN counts).
    pub fn judge(&self, frames: &[image::RgbImage]) -> Verdict {
        judge(self, frames, &[])
    }

    /// Judges a student's frames with their NaN and infinite pixel counts.
    pub fn judge_counted(&self, frames: &[image::RgbImage], non_finite: &[usize]) -> Verdict {
        judge(self, frames, non_finite)
    }

    /// [`Self::judge_counted`] knowing the student's source: a picture equal to the
    /// previous step's from a shader that is not the previous step's is told so.
    pub fn judge_source(
        &self,
        frames: &[image::RgbImage],
        non_finite: &[usize],
        source: &str,
    ) -> Verdict {
        let mut verdict = judge(self, frames, non_finite);
        unchanged::note(&mut verdict, self, source);
        verdict
    }
}

/// The pixel of `frame` furthest from `expected` (largest channel difference, then the
/// largest sum over the channels, then the first in reading order); none where they match.
pub fn worst_in(
    view: usize,
    frame: &image::RgbImage,
    expected: &image::RgbImage,
) -> Option<WorstPixel> {
    if frame.dimensions() != expected.dimensions() {
        return None;
    }
    let mut best: Option<((u8, u32), u32, u32)> = None;
    for (x, y, p) in frame.enumerate_pixels() {
        let q = expected.get_pixel(x, y);
        let d = [0, 1, 2].map(|c| p[c].abs_diff(q[c]));
        let key = (
            d.into_iter().max().unwrap_or(0),
            d.iter().map(|&v| v as u32).sum(),
        );
        if key.0 > 0 && best.is_none_or(|(b, ..)| key > b) {
            best = Some((key, x, y));
        }
    }
    let (_, x, y) = best?;
    Some(WorstPixel {
        view,
        x,
        y,
        student: frame.get_pixel(x, y).0,
        answer: expected.get_pixel(x, y).0,
        student_linear: None,
        terms: Vec::new(),
        terms_error: None,
        yours: Vec::new(),
    })
}
