//! Rendering a shader on the check views beside the step's own shader and the mistakes,
//! and judging it: pass or fail per view, and which mistake it looks like.

use std::path::{Path, PathBuf};

use anyhow::{Context as _, Result};

use super::mistakes::{self, Mistake};
use super::views::{self, View};
use crate::headless::{render_frame, TargetFormat};
use crate::lab::{vertex_shader_path, Lab};
use crate::settings_file;
use crate::shader::{build_program, read_source, Program};
use crate::step::Step;

/// The size the views are rendered at: big enough that a highlight covers many pixels.
pub const CHECK_SIZE: [u32; 2] = [384, 256];

/// A view passes when no pixel's channel differs by more than `MAX_CODES` codes of 255
/// from the step's own shader, and at most 1 % differ by more than `P99_CODES`: loose
/// enough for rounding when a formula is computed in another order (docs/exercises.md
/// has the measured numbers), tight enough for every mistake the lab names.
pub const MAX_CODES: u8 = 3;
pub const P99_CODES: u8 = 1;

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
        let mut histogram = [0usize; 256];
        let mut sum = 0u64;
        for (p, q) in a.pixels().zip(b.pixels()) {
            let d = [0, 1, 2].map(|c| p[c].abs_diff(q[c]));
            sum += d.iter().map(|&v| v as u64).sum::<u64>();
            histogram[*d.iter().max().unwrap_or(&0) as usize] += 1;
        }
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
}

/// The candidates for a step: every mistake made in its shader, then the previous step.
pub fn candidates(step: &Step) -> Result<Vec<Candidate>> {
    let own = read_source(&step.fragment_shader)?;
    let mut list = Vec::new();
    for mistake in mistakes::up_to(step)? {
        if let Some(source) = mistake.apply(&own) {
            list.push(candidate_of(&mistake, source));
        }
    }
    if let Some(previous) = previous_step_shader(step) {
        let source = read_source(&previous)?;
        let name = previous
            .parent()
            .and_then(Path::parent)
            .and_then(Path::file_name);
        list.push(Candidate {
            title: format!(
                "the previous step's shader ({}): this section's change is missing",
                name.unwrap_or_default().to_string_lossy()
            ),
            section: step.title.to_string(),
            path: previous,
            source,
        });
    }
    Ok(list)
}

fn candidate_of(mistake: &Mistake, source: String) -> Candidate {
    Candidate {
        title: mistake.title.clone(),
        section: mistake.section.clone(),
        path: mistake.path.clone(),
        source,
    }
}

/// The fragment shader of the step before this one, if there is one.
pub fn previous_step_shader(step: &Step) -> Option<PathBuf> {
    let folders = mistakes::step_folders(mistakes::workspace_of(step)?);
    let index = folders.iter().position(|f| f.ends_with(step.name))?;
    let previous = folders.get(index.checked_sub(1)?)?;
    Some(previous.join("shaders/fragment.glsl"))
}

/// Renders every view with each program (`None`: the lab's own), as `[program][view]`.
/// The lab's settings and cube map are put back afterwards.
pub fn render(
    gl: &glow::Context,
    lab: &mut Lab,
    views: &[View],
    programs: &mut [Option<Program>],
) -> Result<Vec<Vec<image::RgbImage>>> {
    let saved = lab.settings.clone();
    let base = lab.defaults();
    let mut frames = vec![Vec::new(); programs.len()];
    let result = (|| {
        for view in views {
            let mut settings = settings_file::merge(&base, &view.overrides, &view.name)?;
            settings.size = CHECK_SIZE;
            settings.fragment_shader = saved.fragment_shader.clone();
            if settings.environment != lab.settings.environment {
                lab.set_environment(gl, &settings.environment)?;
            }
            lab.settings = settings;
            for (p, program) in programs.iter_mut().enumerate() {
                if let Some(program) = program {
                    std::mem::swap(&mut lab.program, program);
                }
                let target =
                    render_frame(gl, lab, CHECK_SIZE[0], CHECK_SIZE[1], TargetFormat::Srgb8);
                if let Some(program) = program {
                    std::mem::swap(&mut lab.program, program);
                }
                let target = target?;
                frames[p].push(target.read_rgb8(gl));
                target.delete(gl);
            }
        }
        Ok(())
    })();
    if lab.settings.environment != saved.environment {
        lab.set_environment(gl, &saved.environment)?;
    }
    lab.settings = saved;
    result.map(|()| frames)
}

/// What a student's frames are compared with, rendered once per step.
pub struct References {
    pub step: Step,
    pub views: Vec<View>,
    /// The step's own shader's frames, one per view.
    pub expected: Vec<image::RgbImage>,
    /// Each candidate with its frames.
    pub candidates: Vec<(Candidate, Vec<image::RgbImage>)>,
}

impl References {
    /// Renders the step's shader and its candidates with `lab` (whose step it is).
    pub fn new(gl: &glow::Context, lab: &mut Lab) -> Result<References> {
        let step = lab.step.clone();
        let views = views::list(&step, &lab.defaults())?;
        let vertex = (vertex_shader_path(), read_source(&vertex_shader_path())?);
        let own = read_source(&step.fragment_shader)?;
        let build = |path: &Path, source: &str| {
            build_program(gl, (&vertex.0, &vertex.1), (path, source))
                .with_context(|| format!("cannot build {}", path.display()))
        };
        let candidates = candidates(&step)?;
        let mut programs = vec![Some(build(&step.fragment_shader, &own)?)];
        for candidate in &candidates {
            programs.push(Some(build(&candidate.path, &candidate.source)?));
        }
        let frames = render(gl, lab, &views, &mut programs);
        for program in programs.iter().flatten() {
            program.delete(gl);
        }
        let mut frames = frames?.into_iter();
        let expected = frames.next().unwrap_or_default();
        Ok(References {
            step,
            views,
            expected,
            candidates: candidates.into_iter().zip(frames).collect(),
        })
    }

    /// Judges a student's frames, one per view.
    pub fn judge(&self, frames: &[image::RgbImage]) -> Verdict {
        let views: Vec<ViewResult> = (self.views.iter().zip(&self.expected).zip(frames))
            .map(|((view, expected), frame)| ViewResult {
                name: view.name.clone(),
                difference: Difference::of(frame, expected),
            })
            .collect();
        let pass = views.len() == self.views.len() && views.iter().all(|v| v.difference.passes());
        let distance = |reference: &[image::RgbImage]| {
            let sum: f64 = (reference.iter().zip(frames))
                .map(|(r, f)| Difference::of(f, r).mean)
                .sum();
            sum / frames.len().max(1) as f64
        };
        let own = distance(&self.expected);
        let looks_like = (!pass)
            .then(|| {
                self.candidates
                    .iter()
                    .map(|(candidate, reference)| (candidate, distance(reference)))
                    .filter(|(_, d)| *d < own)
                    .min_by(|a, b| a.1.total_cmp(&b.1))
                    .map(|(candidate, d)| LooksLike {
                        candidate: candidate.clone(),
                        distance: d,
                        distance_to_step: own,
                    })
            })
            .flatten();
        Verdict {
            views,
            pass,
            looks_like,
        }
    }

    /// The heat map of a student's frame against the step's, for view `index`.
    pub fn heat_map(&self, index: usize, frame: &image::RgbImage) -> image::RgbImage {
        super::heatmap::heat_map(frame, &self.expected[index])
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct ViewResult {
    pub name: String,
    pub difference: Difference,
}

/// A named mistake the frames are closer to than to the step's own shader's.
#[derive(Clone, Debug, PartialEq)]
pub struct LooksLike {
    pub candidate: Candidate,
    /// Mean code difference over the views from the candidate's frames, and from the step's.
    pub distance: f64,
    pub distance_to_step: f64,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Verdict {
    pub views: Vec<ViewResult>,
    pub pass: bool,
    pub looks_like: Option<LooksLike>,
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
}
