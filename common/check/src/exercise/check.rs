//! Rendering a shader on the check views beside the step's own shader and the mistakes;
//! [`super::verdict`] judges the frames.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

use anyhow::{Context as _, Result};

use super::mistakes::{self, Mistake};
use super::views::{self, View};
use lab_render::headless::{render_frame, FrameStats, TargetFormat};
use lab_render::lab::Lab;
use lab_render::model::Model;
use lab_render::shader::vertex_shader_path;
use lab_render::shader::{build_program, read_source, Program};
use lab_render::step::Step;

pub use super::references::{
    Candidate, References, CHECK_SIZE, MAX_CODES, P99_CODES, RENDER_FLOOR, RENDER_MULTIPLE,
};
pub use super::verdict::{Difference, LooksLike, Verdict, ViewResult};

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
            previous_step: true,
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
        previous_step: false,
    }
}

/// The fragment shader of the step before this one, if there is one.
pub fn previous_step_shader(step: &Step) -> Option<PathBuf> {
    Some(step.previous()?.fragment_shader)
}

/// What [`render_all`] gives, each as `[program][view]`.
pub struct Rendered {
    pub frames: Vec<Vec<image::RgbImage>>,
    /// NaN or infinite pixels, when counted (else zeros).
    pub non_finite: Vec<Vec<usize>>,
    /// The float frames, row 0 at the top, when kept ([`render_keeping_linear`]; else
    /// empty).
    pub linear: Vec<Vec<Vec<[f32; 4]>>>,
    /// Seconds each frame took to draw and read back.
    pub seconds: Vec<Vec<f64>>,
}

/// Renders every view with each program (`None`: the lab's own), as `[program][view]`.
/// The lab's settings, model and cube map are put back afterwards.
pub fn render(
    gl: &Arc<glow::Context>,
    lab: &mut Lab,
    views: &[View],
    programs: &mut [Option<Program>],
) -> Result<Vec<Vec<image::RgbImage>>> {
    render_all(gl, lab, views, programs, false).map(|r| r.frames)
}

/// [`render`], with the NaN and infinite pixels counted in a float render of each frame
/// when `count_non_finite` (the 8-bit frames show them as black), and the times.
pub fn render_all(
    gl: &Arc<glow::Context>,
    lab: &mut Lab,
    views: &[View],
    programs: &mut [Option<Program>],
    count_non_finite: bool,
) -> Result<Rendered> {
    let float = if count_non_finite {
        Float::Count
    } else {
        Float::None
    };
    render_frames(gl, lab, views, programs, float)
}

/// [`render_all`] counting NaNs, keeping the float frames too (for the student's linear
/// value at the worst pixel; a batch of many programs would hold them all).
pub fn render_keeping_linear(
    gl: &Arc<glow::Context>,
    lab: &mut Lab,
    views: &[View],
    programs: &mut [Option<Program>],
) -> Result<Rendered> {
    render_frames(gl, lab, views, programs, Float::Keep)
}

/// What a render does with a float frame of each view.
#[derive(Clone, Copy, PartialEq)]
enum Float {
    None,
    /// Renders it to count the NaN and infinite pixels.
    Count,
    /// And keeps it.
    Keep,
}

fn render_frames(
    gl: &Arc<glow::Context>,
    lab: &mut Lab,
    views: &[View],
    programs: &mut [Option<Program>],
    float: Float,
) -> Result<Rendered> {
    let saved = lab.settings.clone();
    let n = programs.len();
    let mut rendered = Rendered {
        frames: vec![Vec::new(); n],
        non_finite: vec![Vec::new(); n],
        linear: vec![Vec::new(); n],
        seconds: vec![Vec::new(); n],
    };
    // A view's own model, loaded once and swapped with the lab's while it draws.
    let mut other: Option<(PathBuf, Model)> = None;
    let mut result = Ok(());
    for view in views {
        if let Some(path) = &view.model {
            if other.as_ref().is_none_or(|(p, _)| p != path) {
                other = None; // the last view's model is deleted first
                match Model::load(gl, path) {
                    Ok(model) => other = Some((path.clone(), model)),
                    Err(e) => {
                        result = Err(e);
                        break;
                    }
                }
            }
        }
        let swap = |lab: &mut Lab, other: &mut Option<(PathBuf, Model)>| {
            if let (Some(_), Some((_, model))) = (&view.model, other.as_mut()) {
                std::mem::swap(&mut lab.model, model);
            }
        };
        swap(lab, &mut other);
        result = render_view(gl, lab, view, &saved, programs, float, &mut rendered);
        swap(lab, &mut other);
        if result.is_err() {
            break;
        }
    }
    drop(other);
    if lab.settings.environment != saved.environment {
        lab.set_environment(gl, &saved.environment)?;
    }
    lab.settings = saved;
    result.map(|()| rendered)
}

fn render_view(
    gl: &Arc<glow::Context>,
    lab: &mut Lab,
    view: &View,
    saved: &lab_scene::settings::Settings,
    programs: &mut [Option<Program>],
    float: Float,
    rendered: &mut Rendered,
) -> Result<()> {
    let mut settings = super::worst_pixel::view_settings(&lab.defaults(), view)?;
    settings.fragment_shader = saved.fragment_shader.clone();
    if settings.environment != lab.settings.environment {
        lab.set_environment(gl, &settings.environment)?;
    }
    lab.settings = settings;
    let [width, height] = CHECK_SIZE;
    for (p, program) in programs.iter_mut().enumerate() {
        if let Some(program) = program {
            std::mem::swap(&mut lab.program, program);
        }
        let started = Instant::now();
        let frame =
            render_frame(gl, lab, width, height, TargetFormat::Srgb8).map(|t| t.read_rgb8(gl));
        let seconds = started.elapsed().as_secs_f64();
        let linear = match (&frame, float) {
            (Ok(_), Float::Count | Float::Keep) => {
                render_frame(gl, lab, width, height, TargetFormat::Float32)
                    .map(|target| target.read_rgba32f(gl))
            }
            _ => Ok(Vec::new()),
        };
        let non_finite = (linear.as_ref()).map_or(0, |l| FrameStats::of(l).non_finite_pixels);
        if let Some(program) = program {
            std::mem::swap(&mut lab.program, program);
        }
        rendered.frames[p].push(frame?);
        let linear = linear?;
        rendered.linear[p].push(if float == Float::Keep {
            linear
        } else {
            Vec::new()
        });
        rendered.non_finite[p].push(non_finite);
        rendered.seconds[p].push(seconds);
    }
    Ok(())
}

/// The 2D maps a step's shader may sample, with how a verdict names their lookup.
const MAPS: [(&str, &str); 2] = [
    (
        "diffuse_texture",
        "the diffuse texture's lookup (`texture(diffuse_texture, …)`: its coordinates, or the channels or alpha taken)",
    ),
    (
        "specular_texture",
        "the specular map's lookup (`texture(specular_texture, …)`: its coordinates, or the channels taken)",
    ),
];

/// `source` with each `texture(SAMPLER, …)` call replaced by white; `None` if it has none.
pub fn lookup_as_white(source: &str, sampler: &str) -> Option<String> {
    let call = format!("texture({sampler},");
    let mut out = String::new();
    let mut rest = source;
    let mut replaced = false;
    while let Some(at) = rest.find(&call) {
        out += &rest[..at];
        let mut depth = 0;
        let end = rest[at..].char_indices().find_map(|(i, c)| {
            depth += (c == '(') as i32 - (c == ')') as i32;
            (c == ')' && depth == 0).then_some(at + i + 1)
        })?;
        out += "vec4(1.0)";
        rest = &rest[end..];
        replaced = true;
    }
    replaced.then(|| out + rest)
}

impl References {
    /// Renders the step's shader and its candidates with `lab` (whose step it is).
    pub fn new(gl: &Arc<glow::Context>, lab: &mut Lab) -> Result<References> {
        let step = lab.step.clone();
        let views = views::list(&step, &lab.defaults())?;
        let vertex = (vertex_shader_path(), read_source(&vertex_shader_path())?);
        let own = read_source(&step.fragment_shader)?;
        let build = |path: &Path, source: &str| {
            build_program(gl, (&vertex.0, &vertex.1), (path, source))
                .with_context(|| format!("cannot build {}", path.display()))
        };
        let candidates = candidates(&step)?;
        let answer = build(&step.fragment_shader, &own)?;
        let reads_light = answer.is_active("viewSpaceLightPosition");
        let mut programs = vec![Some(answer)];
        for candidate in &candidates {
            programs.push(Some(build(&candidate.path, &candidate.source)?));
        }
        // Only the maps the answer samples: a lookup the compiler dropped shows nowhere.
        let mut maps = Vec::new();
        for (sampler, name) in MAPS {
            let answer = programs[0].as_ref();
            let Some(white) = lookup_as_white(&own, sampler) else {
                continue;
            };
            if answer.is_some_and(|a| a.is_active(sampler)) {
                programs.push(Some(build(&step.fragment_shader, &white)?));
                maps.push(name);
            }
        }
        let rendered = render_all(gl, lab, &views, &mut programs, false);
        drop(programs);
        let rendered = rendered?;
        let seconds = rendered.seconds.into_iter().next().unwrap_or_default();
        let mut frames = rendered.frames.into_iter();
        let expected = frames.next().unwrap_or_default();
        let candidates = candidates.into_iter().zip(frames.by_ref()).collect();
        Ok(References {
            step,
            views,
            expected,
            seconds,
            candidates,
            maps: maps.into_iter().zip(frames).collect(),
            reads_light,
        })
    }
}
