//! The student's own terms at a pixel: the GPU's value of each local variable of their
//! shader's `main` there, each written out by a copy of the shader
//! ([`lab_render::shader::locals`]) and read from one pixel of a float target, beside the
//! answer's term of the same name, so that the first line that goes wrong shows.

use std::fmt::Write as _;
use std::path::Path;
use std::sync::Arc;

use anyhow::Result;
use glam::DVec3;
use reference::shading::Value;

use lab_render::headless::{read_rgba32f, RenderTarget, TargetFormat};
use lab_render::lab::Lab;
use lab_render::shader::locals::{self, Local, NOT_CAPTURED};
use lab_render::shader::vertex_shader_path;
use lab_render::shader::{build_program, read_source, Program};

/// A term agrees with the answer's within this, absolute or relative to its size: far
/// above f32 against f64 arithmetic, far below a wrong formula.
pub const TOLERANCE: f64 = 0.005;
/// The same for a colour, which may come from a texture: the GPU may filter a texel
/// from other mip levels than the reference's exact level of detail.
pub const COLOUR_TOLERANCE: f64 = 0.02;

/// One of the student's variables at the pixel.
#[derive(Clone, Debug, PartialEq)]
pub struct Term {
    pub name: String,
    pub ty: String,
    /// Its declaration's line in the student's file.
    pub line: u32,
    pub read: Read,
}

/// What the copy that writes a variable out gave.
#[derive(Clone, Debug, PartialEq)]
pub enum Read {
    /// Its value, one number per component.
    Value(Vec<f64>),
    /// Its block did not finish at this pixel (a branch not taken), so it has no value.
    NotCaptured,
    /// It cannot be written out (a matrix, a struct), or its copy did not build: why.
    Cannot(String),
}

/// The student's variables at one pixel, or why there are none.
#[derive(Clone, Debug, PartialEq)]
pub struct Yours {
    pub terms: Vec<Term>,
    /// Why no variable has a value at this pixel (the shader discarded it), if none has.
    pub none_here: Option<String>,
}

/// The copies of one shader, built once and read at any pixel.
pub struct Copies {
    /// Each local with its copies' programs (a vec4 has two), or why it has none.
    locals: Vec<(Local, Result<Vec<Program>, String>)>,
    /// The copy that captures nothing: it says whether the shader ran at the pixel.
    reached: Option<Program>,
    /// Why there are no copies at all (no `main`, no output, no build).
    error: Option<String>,
    target: Option<RenderTarget>,
}

impl Copies {
    /// Builds the copies of the fragment shader `source` (read from `path`, for messages).
    pub fn build(gl: &Arc<glow::Context>, path: &Path, source: &str) -> Copies {
        let mut copies = Copies {
            locals: Vec::new(),
            reached: None,
            error: None,
            target: None,
        };
        let parsed = match locals::parse(source) {
            Ok(parsed) => parsed,
            Err(why) => {
                copies.error = Some(format!("cannot read its variables: {why}"));
                return copies;
            }
        };
        let vertex_path = vertex_shader_path();
        let vertex = match read_source(&vertex_path) {
            Ok(vertex) => vertex,
            Err(e) => {
                copies.error = Some(format!("{e:#}"));
                return copies;
            }
        };
        let build = |capture| {
            let text = parsed.variant(source, capture);
            build_program(gl, (&vertex_path, &vertex), (path, &text)).map_err(|e| {
                let first = format!("{e:#}");
                let first = first
                    .lines()
                    .find(|l| l.contains("error"))
                    .unwrap_or(&first);
                format!("its copy does not build: {}", first.trim())
            })
        };
        match build(None) {
            Ok(program) => copies.reached = Some(program),
            Err(why) => {
                copies.error = Some(why);
                return copies;
            }
        }
        for (index, local) in parsed.locals.iter().enumerate() {
            let programs = match &local.unwritable {
                Some(why) => Err(format!("cannot be written out: {why}")),
                None => (0..local.parts())
                    .map(|part| build(Some((index, part))))
                    .collect::<Result<Vec<_>, _>>(),
            };
            copies.locals.push((local.clone(), programs));
        }
        copies
    }

    /// The variables at `pixel` (origin top-left) of a frame of `size` drawn by `lab`
    /// with its settings; the default framebuffer is bound after.
    pub fn read(
        &mut self,
        gl: &Arc<glow::Context>,
        lab: &mut Lab,
        size: [u32; 2],
        pixel: [u32; 2],
    ) -> Result<Yours, String> {
        if let Some(error) = &self.error {
            return Err(error.clone());
        }
        let [width, height] = size;
        // A target of another size is deleted as it drops here.
        drop(self.target.take_if(|t| [t.width, t.height] != size));
        let target = match self.target.take() {
            Some(target) => target,
            None => RenderTarget::new(gl, width, height, TargetFormat::Float32)
                .map_err(|e| format!("{e:#}"))?,
        };
        let target = &*self.target.insert(target);
        let at = [pixel[0], height.saturating_sub(1 + pixel[1])];
        // A copy may sample what the running shader does not (a variable it computes
        // but never uses): load that first, as the lab loads what a shader reads.
        let built = self.locals.iter().filter_map(|(_, p)| p.as_ref().ok());
        for program in built.flatten() {
            let (_, warnings) = lab.model.load_maps(gl, |s| program.is_active(s));
            lab.messages.extend(warnings);
            lab.environment
                .load_for(gl, program)
                .map_err(|e| format!("{e:#}"))?;
        }
        let messages = lab.messages.len();
        let mut draw = |program: &mut Program| {
            std::mem::swap(&mut lab.program, program);
            target.bind(gl);
            lab.render_pixel(gl, target.viewport(), [at[0] as i32, at[1] as i32]);
            std::mem::swap(&mut lab.program, program);
            read_rgba32f(gl, [at[0], at[1], 1, 1])[0]
        };
        let ran = self
            .reached
            .as_mut()
            .map(&mut draw)
            .is_some_and(not_captured);
        let mut terms = Vec::new();
        for (local, programs) in &mut self.locals {
            let read = match programs {
                Err(why) => Read::Cannot(why.clone()),
                Ok(_) if !ran => Read::NotCaptured,
                Ok(programs) => {
                    let parts: Vec<[f32; 4]> = programs.iter_mut().map(&mut draw).collect();
                    match parts.iter().any(|p| not_captured(*p)) {
                        true => Read::NotCaptured,
                        false => {
                            let values = parts.iter().flat_map(|p| [p[0], p[1], p[2]]);
                            let n = local.components.unwrap_or(0);
                            Read::Value(values.take(n).map(f64::from).collect())
                        }
                    }
                }
            };
            terms.push(Term {
                name: local.name.clone(),
                ty: local.ty.clone(),
                line: local.line,
                read,
            });
        }
        lab.messages.truncate(messages);
        // SAFETY: binds the default framebuffer again, which always exists.
        unsafe { glow::HasContext::bind_framebuffer(&**gl, glow::FRAMEBUFFER, None) };
        let none_here = (!ran).then(|| {
            "your shader wrote no colour at this pixel (it discarded it, or another \
             surface is in front)"
                .to_string()
        });
        Ok(Yours { terms, none_here })
    }
}

/// Whether the copy left its "not captured" value at the pixel.
fn not_captured(p: [f32; 4]) -> bool {
    p[..3].iter().all(|&v| v == NOT_CAPTURED)
}

/// How one of the student's variables stands against the answer's of its name.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Agreement {
    /// Within [`TOLERANCE`].
    Same,
    Differs,
    /// It differs, and is the answer's value before `max(0.0, …)`: the clamp is missing.
    Unclamped,
    /// No value to compare (not written out, not captured), or the answer has no term
    /// of its name.
    Unknown,
}

/// A student's term beside the answer's.
#[derive(Clone, Debug, PartialEq)]
pub struct Compared {
    pub term: Term,
    pub answer: Option<Value>,
    pub agreement: Agreement,
    /// The first in the shader's order that differs from the answer's.
    pub first: bool,
}

fn close(a: f64, b: f64, tolerance: f64) -> bool {
    (a - b).abs() <= tolerance * b.abs().max(1.0) || (a.is_nan() && b.is_nan())
}

/// The student's terms beside the answer's `terms` (by GLSL name), the first that
/// differs marked.
pub fn compare(yours: &Yours, terms: &[(&'static str, Value)]) -> Vec<Compared> {
    let mut first = false;
    (yours.terms.iter())
        .map(|term| {
            let answer = terms.iter().find(|(n, _)| *n == term.name).map(|t| t.1);
            let agreement = match (&term.read, &answer) {
                (Read::Value(v), Some(a)) => {
                    let theirs = a.components();
                    let tolerance = match a {
                        Value::Colour(_) => COLOUR_TOLERANCE,
                        _ => TOLERANCE,
                    };
                    let same = |w: &[f64]| {
                        v.len() == w.len() && v.iter().zip(w).all(|(a, b)| close(*a, *b, tolerance))
                    };
                    match (same(&theirs), a) {
                        (true, _) => Agreement::Same,
                        (false, Value::Clamped { raw, .. }) if same(&[*raw]) => {
                            Agreement::Unclamped
                        }
                        _ => Agreement::Differs,
                    }
                }
                _ => Agreement::Unknown,
            };
            let differs = matches!(agreement, Agreement::Differs | Agreement::Unclamped);
            let is_first = differs && !first;
            first |= differs;
            Compared {
                term: term.clone(),
                answer,
                agreement,
                first: is_first,
            }
        })
        .collect()
}

/// A value read from the GPU as the probe prints one.
pub fn format_read(read: &Read) -> String {
    match read {
        Read::Value(v) if v.len() == 1 => format!("{:.4}", v[0]),
        Read::Value(v) => {
            let parts: Vec<String> = v.iter().map(|c| format!("{c:.4}")).collect();
            format!("({})", parts.join(", "))
        }
        Read::NotCaptured => "no value here (its block did not finish at this pixel)".into(),
        Read::Cannot(why) => why.clone(),
    }
}

/// The colour of a value read, for a swatch: three components, else none.
pub fn colour_of(read: &Read) -> Option<DVec3> {
    match read {
        Read::Value(v) if v.len() >= 3 => Some(DVec3::new(v[0], v[1], v[2])),
        _ => None,
    }
}

/// What a comparison says, in a few words.
pub fn agreement_words(c: &Compared) -> &'static str {
    match (c.agreement, c.first) {
        (Agreement::Same, _) => "same",
        (Agreement::Differs, true) => "differs: the first that does",
        (Agreement::Differs, false) => "differs",
        (Agreement::Unclamped, true) => {
            "differs: the first that does; it is the answer's before max(0.0, …)"
        }
        (Agreement::Unclamped, false) => "differs: the answer's before max(0.0, …)",
        (Agreement::Unknown, _) => "",
    }
}

/// The comparison as text, a line per variable, and a last line naming the first that
/// differs: what `--check`'s report and the panel's hover show.
pub fn lines(compared: &[Compared], yours: &Yours) -> Vec<String> {
    let mut out = Vec::new();
    if let Some(why) = &yours.none_here {
        out.push(why.clone());
    }
    for c in compared {
        let t = &c.term;
        let mut line = format!(
            "line {}: {} {} = {}",
            t.line,
            t.ty,
            t.name,
            format_read(&t.read)
        );
        match &c.answer {
            Some(answer) => {
                let _ = write!(
                    line,
                    "; the answer's {}",
                    crate::probe::format_with_raw(answer)
                );
                let words = agreement_words(c);
                if !words.is_empty() {
                    let _ = write!(line, ": {words}");
                }
            }
            None if matches!(t.read, Read::Value(_)) => {
                line += " (the answer has no term of this name)"
            }
            None => {}
        }
        out.push(line);
    }
    out.push(first_line(compared));
    out
}

/// Which of the student's variables first differs from the answer's, in a sentence.
pub fn first_line(compared: &[Compared]) -> String {
    let matched = (compared.iter())
        .filter(|c| c.agreement != Agreement::Unknown)
        .count();
    match compared.iter().find(|c| c.first) {
        Some(c) => format!(
            "first differing: {} (line {}): the lines before it agree with the answer; look \
             at this one first",
            c.term.name, c.term.line
        ),
        None if matched == 0 => "none of your variables has a name the answer's terms have, \
                                 so none is compared: compare the values yourself"
            .into(),
        None => format!(
            "first differing: none: your {matched} variables named as the answer's terms \
             agree with them"
        ),
    }
}
