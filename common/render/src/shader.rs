//! Shader programs: compile and link GLSL files, with errors that name the file and line,
//! and typed uniforms that notice when a uniform the shader reads is never set.

use std::collections::{BTreeSet, HashMap};
use std::path::{Path, PathBuf};
use std::sync::Arc;

use anyhow::{anyhow, Result};
use glam::{Mat3, Mat4, Vec2, Vec3, Vec4};
use glow::HasContext;

use crate::gl_name::GlName;
use crate::reload::phases;
use lab_scene::files;

pub mod locals;
mod macros;

/// Where the lab's vertex attributes live; the lab's ObjModel binds these names.
pub const ATTRIBUTES: [(u32, &str); 3] = [
    (0, "positionAttribute"),
    (1, "normalAttribute"),
    (2, "texCoordAttribute"),
];

/// A linked program, its active uniforms, and what was set since the frame began.
pub struct Program {
    /// The GL program, deleted with this.
    pub program: GlName<glow::Program>,
    /// The files it was built from, for messages.
    pub sources: Vec<PathBuf>,
    /// Every uniform the linker kept (the shader reads it), with its location.
    active: HashMap<String, glow::UniformLocation>,
    /// Whether an active uniform is a cube-map sampler: the program samples the
    /// environment, which is loaded only then.
    samples_cube_map: bool,
    /// Names set since `begin_frame`, active or not: the names the program knows.
    set_this_frame: BTreeSet<String>,
    /// Active uniforms already reported as never set, so each is reported once.
    reported: BTreeSet<String>,
}

/// Reads a shader file (a regular text file of at most 1 MiB); the error names the path.
/// Bytes that are not UTF-8 (a comment saved in Latin-1) are read as Latin-1, with a
/// warning on stderr; a file whose macros would expand past what a compiler can hold
/// is refused here, before the driver runs out of memory on it.
pub fn read_source(path: &Path) -> Result<String> {
    let (text, not_utf8) = files::read_text_lossy(path, files::Kind::Shader)?;
    phases::mark("read");
    if let Some(warning) = not_utf8 {
        eprintln!("{warning}");
    }
    macros::refuse_over_expanded(path, &text)?;
    phases::mark("preprocessed");
    Ok(text)
}

/// Builds a program from sources; the paths are used in messages only.
pub fn build_program(
    gl: &Arc<glow::Context>,
    vertex: (&Path, &str),
    fragment: (&Path, &str),
) -> Result<Program> {
    let vertex_shader = compile(gl, glow::VERTEX_SHADER, vertex.0, vertex.1)?;
    let fragment_shader = compile(gl, glow::FRAGMENT_SHADER, fragment.0, fragment.1)?;
    phases::mark("compiled");
    let program = GlName::<glow::Program>::create(gl)?;
    for shader in [&vertex_shader, &fragment_shader] {
        // SAFETY: the program and shader are this context's, which is current here.
        unsafe { gl.attach_shader(*program, **shader) };
    }
    for (location, name) in ATTRIBUTES {
        // SAFETY: as above.
        unsafe { gl.bind_attrib_location(*program, location, name) };
    }
    // SAFETY: as above.
    unsafe { gl.bind_frag_data_location(*program, 0, "fragmentColor") };
    // SAFETY: as above.
    unsafe { gl.link_program(*program) };
    // The linked program keeps what it needs: the shaders go now.
    drop((vertex_shader, fragment_shader));
    // SAFETY: as above.
    if !unsafe { gl.get_program_link_status(*program) } {
        // SAFETY: as above.
        let log = unsafe { gl.get_program_info_log(*program) };
        return Err(anyhow!(
            "cannot link {} with {}:\n{}",
            vertex.0.display(),
            fragment.0.display(),
            log.trim_end()
        ));
    }
    let program = Program::new(gl, program, vec![vertex.0.into(), fragment.0.into()]);
    phases::mark("linked");
    Ok(program)
}

fn compile(
    gl: &Arc<glow::Context>,
    kind: u32,
    path: &Path,
    source: &str,
) -> Result<GlName<glow::Shader>> {
    // SAFETY: the context is current on this thread (the caller's, as every GL call).
    let shader = unsafe { gl.create_shader(kind) }.map_err(|e| anyhow!(e))?;
    let shader = GlName::new(gl, shader);
    // SAFETY: the shader is this context's, which is current here.
    unsafe { gl.shader_source(*shader, source) };
    // SAFETY: as above.
    unsafe { gl.compile_shader(*shader) };
    // SAFETY: as above.
    if unsafe { gl.get_shader_compile_status(*shader) } {
        return Ok(shader);
    }
    // SAFETY: as above.
    let log = unsafe { gl.get_shader_info_log(*shader) };
    Err(anyhow!("{}", with_file_lines(path, &log, source)))
}

/// [`with_file_names`], with each line number that a `#line` directive in `source`
/// moved mapped back to the file's own line, so that `file:line` is a line of the file.
pub fn with_file_lines(path: &Path, log: &str, source: &str) -> String {
    let directives = macros::line_directives(source);
    let total = source.lines().count() as u32;
    let named = with_file_names(path, log);
    if directives.is_empty() {
        return named;
    }
    let prefix = format!("{}:", path.display());
    let mut lines = Vec::new();
    for line in named.lines() {
        let mapped = line.strip_prefix(&prefix).and_then(|rest| {
            let digits = rest.chars().take_while(char::is_ascii_digit).count();
            let reported: u32 = rest[..digits].parse().ok()?;
            let physical = macros::physical_line(&directives, reported, total)?;
            Some(format!(
                "{prefix}{physical}{} (reported as line {reported}, after `#line`)",
                &rest[digits..]
            ))
        });
        lines.push(mapped.unwrap_or_else(|| line.to_string()));
    }
    lines.join("\n")
}

/// Rewrites a driver's compile log so each message starts with `file:line:`.
/// Mesa writes `0:12(5): error: …`, NVIDIA `0(12) : error C0000: …`.
pub fn with_file_names(path: &Path, log: &str) -> String {
    let mut lines = Vec::new();
    for line in log.lines().filter(|l| !l.trim().is_empty()) {
        lines.push(match parse_log_line(line) {
            Some((number, column, message)) => match column {
                Some(column) => format!("{}:{number}:{column}: {message}", path.display()),
                None => format!("{}:{number}: {message}", path.display()),
            },
            None => format!("{}: {line}", path.display()),
        });
    }
    if lines.is_empty() {
        lines.push(format!(
            "{}: compile failed with an empty log",
            path.display()
        ));
    }
    lines.join("\n")
}

/// The first line number a log line names: `(line, column, message)`.
pub fn parse_log_line(line: &str) -> Option<(u32, Option<u32>, &str)> {
    let digits = |s: &str| s.chars().take_while(|c| c.is_ascii_digit()).count();
    let first = digits(line);
    let rest = &line[first..];
    // Mesa: "0:12(5): message"
    if let Some(after) = rest.strip_prefix(':') {
        let n = digits(after);
        let number: u32 = after[..n].parse().ok()?;
        let after = &after[n..];
        let (column, after) = match after.strip_prefix('(') {
            Some(inner) => {
                let c = digits(inner);
                (inner[..c].parse().ok(), inner[c..].strip_prefix(')')?)
            }
            None => (None, after),
        };
        let message = after.trim_start_matches([':', ' ']);
        return Some((number, column, message));
    }
    // NVIDIA: "0(12) : message"
    let inner = rest.strip_prefix('(')?;
    let n = digits(inner);
    let number: u32 = inner[..n].parse().ok()?;
    let message = inner[n..].strip_prefix(')')?.trim_start_matches([':', ' ']);
    Some((number, None, message))
}

/// A value a uniform can take; one `set_uniform` for all of them.
pub trait UniformValue {
    /// # Safety
    /// A current GL context with the program in use.
    unsafe fn apply(&self, gl: &glow::Context, location: &glow::UniformLocation);
}

macro_rules! uniform_value {
    ($type:ty, |$gl:ident, $loc:ident, $v:ident| $body:expr) => {
        impl UniformValue for $type {
            unsafe fn apply(&self, $gl: &glow::Context, $loc: &glow::UniformLocation) {
                let $v = self;
                $body
            }
        }
    };
}

uniform_value!(f32, |gl, loc, v| gl.uniform_1_f32(Some(loc), *v));
uniform_value!(i32, |gl, loc, v| gl.uniform_1_i32(Some(loc), *v));
uniform_value!(bool, |gl, loc, v| gl.uniform_1_i32(Some(loc), *v as i32));
uniform_value!(Vec2, |gl, loc, v| gl.uniform_2_f32(Some(loc), v.x, v.y));
uniform_value!(Vec3, |gl, loc, v| gl.uniform_3_f32(
    Some(loc),
    v.x,
    v.y,
    v.z
));
uniform_value!(Vec4, |gl, loc, v| gl.uniform_4_f32(
    Some(loc),
    v.x,
    v.y,
    v.z,
    v.w
));
uniform_value!(Mat3, |gl, loc, v| gl.uniform_matrix_3_f32_slice(
    Some(loc),
    false,
    &v.to_cols_array()
));
uniform_value!(Mat4, |gl, loc, v| gl.uniform_matrix_4_f32_slice(
    Some(loc),
    false,
    &v.to_cols_array()
));

impl Program {
    fn new(gl: &glow::Context, program: GlName<glow::Program>, sources: Vec<PathBuf>) -> Program {
        let mut active = HashMap::new();
        let mut samples_cube_map = false;
        // SAFETY: the program is this context's, which is current on this thread.
        for index in 0..unsafe { gl.get_active_uniforms(*program) } {
            // SAFETY: as above, and `index` is below the count it gave.
            let Some(uniform) = (unsafe { gl.get_active_uniform(*program, index) }) else {
                continue;
            };
            // Arrays are reported as "name[0]"; the lab uses none, keep the base name.
            let name = uniform.name.trim_end_matches("[0]").to_string();
            samples_cube_map |= uniform.utype == glow::SAMPLER_CUBE;
            // SAFETY: as above.
            if let Some(location) = unsafe { gl.get_uniform_location(*program, &name) } {
                active.insert(name, location);
            }
        }
        Program {
            program,
            sources,
            active,
            samples_cube_map,
            set_this_frame: BTreeSet::new(),
            reported: BTreeSet::new(),
        }
    }

    /// Names of the uniforms the shaders read.
    pub fn active_uniforms(&self) -> impl Iterator<Item = &str> {
        self.active.keys().map(String::as_str)
    }

    pub fn is_active(&self, name: &str) -> bool {
        self.active.contains_key(name)
    }

    /// Whether the shaders read a cube map (a `samplerCube` the linker kept).
    pub fn samples_cube_map(&self) -> bool {
        self.samples_cube_map
    }

    /// Sets a uniform on the program in use. A name the shader does not read is fine
    /// (the basic step reads no light), but it is remembered as a name the program knows.
    pub fn set_uniform(&mut self, gl: &glow::Context, name: &str, value: impl UniformValue) {
        if let Some(location) = self.active.get(name) {
            // SAFETY: the caller has this program in use on the current context, whose
            // linker gave `location`.
            unsafe { value.apply(gl, location) };
        }
        if !self.set_this_frame.contains(name) {
            self.set_this_frame.insert(name.to_string());
        }
    }

    pub fn begin_frame(&mut self) {
        self.set_this_frame.clear();
    }

    /// Active uniforms nobody set this frame, each returned once per program, with a
    /// hint naming the closest name the program did set: a typo such as
    /// `lightColorAndIntensity` would otherwise be a silent black screen.
    pub fn end_frame(&mut self) -> Vec<String> {
        let mut messages = Vec::new();
        let mut missing: Vec<&String> = self
            .active
            .keys()
            .filter(|name| !self.set_this_frame.contains(*name) && !self.reported.contains(*name))
            .collect();
        missing.sort();
        for name in missing {
            let nearest = self
                .set_this_frame
                .iter()
                .map(|known| (strsim::levenshtein(name, known), known))
                .min();
            let hint = match nearest {
                Some((distance, known)) if distance <= name.len().max(4) / 3 => {
                    format!("; did you mean `{known}`?")
                }
                _ => String::new(),
            };
            let file = self
                .sources
                .last()
                .map(|p| p.display().to_string())
                .unwrap_or_default();
            messages.push(format!(
                "warning: {file}: uniform `{name}` is read by the shader but never set, so it is 0{hint}"
            ));
            self.reported.insert(name.clone());
        }
        messages
    }
}

/// The lab's vertex shader, shared by every step.
pub fn vertex_shader_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("shaders/vertex.glsl")
}
