//! The pixel a failing check points the student at: the one that differs most in the
//! worst view, with the answer's quantities there from the reference, so the student
//! sees which number of the shader to look at (the lab's §2: write a quantity out to
//! debug it).

use std::fmt::Write as _;
use std::io::Read as _;
use std::path::Path;
use std::sync::Arc;

use anyhow::Result;
use reference::pixel::Seen;

use super::references::{References, CHECK_SIZE};
use super::verdict::{Verdict, WorstPixel};
use super::views::View;
use crate::probe::yours::{self, Copies, Yours};
use crate::probe::{probe_lines, PixelProbe, TextureCache};
use lab_render::lab::{step_defaults, Lab};
use lab_render::model::Model;
use lab_render::step::Step;
use lab_scene::files;
use lab_scene::obj::ObjData;
use lab_scene::settings::Settings;
use lab_scene::settings_file;

/// Adds the student's linear value at the worst pixel from their float frames, one per
/// view (row 0 at the top), where they have them.
pub fn add_linear(verdict: &mut Verdict, linear: &[Vec<[f32; 4]>]) {
    if let Some(worst) = verdict.worst_pixel.as_mut() {
        let index = (worst.y * CHECK_SIZE[0] + worst.x) as usize;
        worst.student_linear = linear.get(worst.view).and_then(|f| f.get(index)).copied();
    }
}

/// A view's settings at the check's size, over the defaults of the model it draws.
pub fn view_settings(defaults: &Settings, view: &View) -> Result<Settings> {
    let mut settings = settings_file::merge(defaults, &view.overrides, &view.name)?;
    settings.size = CHECK_SIZE;
    Ok(settings)
}

/// The answer's terms at pixel (`x`, `y`) of `view`: the reference scene of the view's
/// model under the view's settings. `model` is the lab's model, for views without one.
fn answer_at(step: &Step, model: &ObjData, view: &View, [x, y]: [u32; 2]) -> Result<PixelProbe> {
    let other;
    let data = match &view.model {
        Some(path) => {
            other = lab_scene::obj::load_obj(path)?;
            &other
        }
        None => model,
    };
    let settings = view_settings(&step_defaults(step, data), view)?;
    let number = step.number() as usize;
    let cache = &mut TextureCache::default();
    crate::probe::reference_of(data, &settings, number, CHECK_SIZE, [x, y], cache)
}

/// Fills in the answer's terms at the verdict's worst pixel, from the reference; `lab`
/// is the one `references` were rendered with (its model is the views' model).
pub fn explain(verdict: &mut Verdict, references: &References, lab: &Lab) {
    answer_terms(verdict, references, lab);
}

/// [`explain`], and beside the answer's terms the student's own: each local variable of
/// `shader`'s `main` at the worst pixel, written out by a copy of the shader drawn with
/// `lab` on the view's scene. The student's shader has rendered every view in the
/// check's child by now, so one pixel of a copy of it ends in time.
pub fn explain_with_yours(
    verdict: &mut Verdict,
    references: &References,
    gl: &Arc<glow::Context>,
    lab: &mut Lab,
    shader: &Path,
) {
    let probe = answer_terms(verdict, references, lab);
    let Some(worst) = verdict.worst_pixel.as_mut() else {
        return;
    };
    let Some(view) = references.views.get(worst.view) else {
        return;
    };
    let read = (|| -> Result<Yours, String> {
        let source = lab_render::shader::read_source(shader).map_err(|e| format!("{e:#}"))?;
        let mut copies = Copies::build(gl, shader, &source);
        let pixel = [worst.x, worst.y];
        let read = with_view(gl, lab, view, |gl, lab| {
            Ok(copies.read(gl, lab, CHECK_SIZE, pixel))
        });
        read.map_err(|e| format!("{e:#}"))?
    })();
    let terms = match &probe {
        Some(PixelProbe {
            seen: Seen::Surface(s),
            ..
        }) => &s.terms[..],
        _ => &[],
    };
    worst.yours = match read {
        Ok(yours) => yours::lines(&yours::compare(&yours, terms), &yours),
        Err(why) => vec![format!("(cannot read your variables: {why})")],
    };
}

/// Fills in the answer's terms; the probe they come from, where it could be made.
fn answer_terms(verdict: &mut Verdict, references: &References, lab: &Lab) -> Option<PixelProbe> {
    let worst = verdict.worst_pixel.as_mut()?;
    let view = references.views.get(worst.view)?;
    match answer_at(&references.step, &lab.model.data, view, [worst.x, worst.y]) {
        Ok(probe) => {
            worst.terms = probe_lines(&probe).lines().map(str::to_string).collect();
            if matches!(probe.seen, Seen::Nothing) {
                worst
                    .terms
                    .push("(no surface here: the answer shows the background)".into());
            }
            Some(probe)
        }
        Err(error) => {
            worst.terms_error = Some(format!("{error:#}"));
            None
        }
    }
}

/// Runs `f` with `lab` showing `view` (its settings, cube map and model) as the check
/// renders it; everything is put back after.
fn with_view<T>(
    gl: &Arc<glow::Context>,
    lab: &mut Lab,
    view: &View,
    f: impl FnOnce(&Arc<glow::Context>, &mut Lab) -> Result<T>,
) -> Result<T> {
    let saved = lab.settings.clone();
    let mut other = match &view.model {
        Some(path) => Some(Model::load(gl, path)?),
        None => None,
    };
    if let Some(model) = other.as_mut() {
        std::mem::swap(&mut lab.model, model);
    }
    let result = (|| {
        let mut settings = view_settings(&lab.defaults(), view)?;
        settings.fragment_shader = saved.fragment_shader.clone();
        if settings.environment != lab.settings.environment {
            lab.set_environment(gl, &settings.environment)?;
        }
        lab.settings = settings;
        f(gl, lab)
    })();
    if let Some(mut model) = other {
        std::mem::swap(&mut lab.model, &mut model);
    }
    if lab.settings.environment != saved.environment {
        lab.set_environment(gl, &saved.environment)?;
    }
    lab.settings = saved;
    result
}

/// The quantities the panel shows of the worst pixel: the surface, then the step's
/// intensities and its output, as far as the step has them.
pub const KEY_TERMS: [&str; 5] = [
    "material",
    "incomingIntensity",
    "specularIntensity",
    "envSample",
    "outgoingLight",
];

/// `x, y` in `view`: the student's codes and the answer's, a line.
pub fn headline(worst: &WorstPixel, view: &str) -> String {
    let [a, b, c] = worst.student;
    let [d, e, f] = worst.answer;
    format!(
        "worst pixel: {},{} in `{view}`: yours ({a}, {b}, {c}), the answer's ({d}, {e}, {f}) \
         (8-bit codes, {} apart)",
        worst.x,
        worst.y,
        worst.codes()
    )
}

/// The student's linear value, beside which the answer's is its `fragmentColor`.
pub fn linear_line(worst: &WorstPixel) -> Option<String> {
    let [r, g, b, a] = worst.student_linear?;
    Some(format!(
        "yours in linear (a float render): ({r:.4}, {g:.4}, {b:.4}, {a:.4}); the answer's \
         is its fragmentColor"
    ))
}

/// The key lines of the terms (see [`KEY_TERMS`]); step 1's only term where it has none.
/// A clamped term has its raw value beside it: `incomingIntensity = 0.0000 (raw dot =
/// -0.4200)`.
pub fn key_lines(worst: &WorstPixel) -> Vec<String> {
    let name = |line: &str| line.split(" = ").next().unwrap_or_default().to_string();
    let with_raw = |i: usize| {
        let line = &worst.terms[i];
        let raw = format!("{} (raw dot) = ", name(line));
        match worst.terms.get(i + 1).and_then(|l| l.strip_prefix(&raw)) {
            Some(value) => format!("{line} (raw dot = {value})"),
            None => line.clone(),
        }
    };
    let mut lines: Vec<String> = (0..worst.terms.len())
        .filter(|&i| KEY_TERMS.contains(&name(&worst.terms[i]).as_str()))
        .map(with_raw)
        .collect();
    if lines.len() <= 1 {
        lines.extend(
            (worst.terms.iter())
                .filter(|l| l.starts_with("materialDiffuse ="))
                .cloned(),
        );
    }
    lines
}

/// What the panel shows on hovering the worst pixel: the student's linear value, the
/// answer's terms, and the student's own variables beside them.
pub fn hover_text(worst: &WorstPixel) -> String {
    let mut all = linear_line(worst).map_or(String::new(), |l| l + "\n\n");
    if worst.terms.is_empty() {
        all += worst.terms_error.as_deref().unwrap_or_default();
    } else {
        all += &format!("The answer's quantities there:\n{}", worst.terms.join("\n"));
    }
    if !worst.yours.is_empty() {
        all += &format!("\n\n{YOURS}\n{}", worst.yours.join("\n"));
    }
    all
}

/// The heading of the student's own variables.
const YOURS: &str = "Your shader's variables there (the GPU's values, each written out by a copy \
                     of your shader), beside the answer's terms of the same name:";

/// The report's block on the worst pixel: where, both values, and every term there.
pub fn report_block(verdict: &Verdict, references: &References) -> String {
    let Some(worst) = &verdict.worst_pixel else {
        return String::new();
    };
    let view = references.views.get(worst.view).map_or("", |v| &v.name);
    let mut text = format!("\n{}\n", headline(worst, view));
    if let Some(line) = linear_line(worst) {
        let _ = writeln!(text, "{line}");
    }
    if worst.terms.is_empty() && worst.terms_error.is_none() {
        return text;
    }
    let [width, height] = CHECK_SIZE;
    let _ = writeln!(
        text,
        "The answer's quantities there (the reference, as `--probe {},{} --size {width}x{height}` \
         prints them with the view's settings):",
        worst.x, worst.y
    );
    if let Some(error) = &worst.terms_error {
        let _ = writeln!(text, "  (cannot compute them: {error})");
    }
    for line in &worst.terms {
        let _ = writeln!(text, "  {line}");
    }
    if !worst.yours.is_empty() {
        let _ = writeln!(text, "{YOURS}");
        for line in &worst.yours {
            let _ = writeln!(text, "  {line}");
        }
    }
    if let Some(view) = references.views.get(worst.view) {
        let _ = write!(
            text,
            "The view's settings, to see it or probe it yourself: save the lines between the \
             rules as a file and run the step with `--settings FILE --size {width}x{height} \
             --probe {},{}` (or without --probe to look at it).\n----\n{}----\n",
            worst.x,
            worst.y,
            settings_text(view)
        );
    }
    text
}

/// A view's settings as a settings file: its overrides, and its model where it has one.
pub fn settings_text(view: &View) -> String {
    let mut table = view.overrides.clone();
    table.insert("version".into(), settings_file::VERSION.into());
    if let Some(model) = &view.model {
        table.insert("model".into(), model.display().to_string().into());
    }
    toml::to_string(&table).unwrap_or_default()
}

/// A view's float frame: RGBA, 32-bit little-endian floats, row 0 at the top.
pub fn linear_name(index: usize) -> String {
    format!("{index:02}.rgba32f")
}

pub fn write_linear(pixels: &[[f32; 4]], path: &Path) -> Result<()> {
    let bytes: Vec<u8> = (pixels.iter().flatten())
        .flat_map(|v| v.to_le_bytes())
        .collect();
    files::write_atomic(path, &bytes)
}

/// A float frame the child wrote; empty unless it has exactly the check's size (the
/// file is read only up to that size).
pub fn read_linear(path: &Path) -> Vec<[f32; 4]> {
    let expected = (CHECK_SIZE[0] * CHECK_SIZE[1]) as usize * 16;
    let mut bytes = Vec::new();
    let read = std::fs::File::open(path)
        .and_then(|file| file.take(expected as u64 + 1).read_to_end(&mut bytes));
    if read.is_err() || bytes.len() != expected {
        return Vec::new();
    }
    (bytes.chunks_exact(16))
        .map(|p| {
            let value = |i: usize| f32::from_le_bytes([p[i], p[i + 1], p[i + 2], p[i + 3]]);
            [value(0), value(4), value(8), value(12)]
        })
        .collect()
}
