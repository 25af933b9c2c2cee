//! A step's files as they are on disk now: its fragment shader and its `src/lib.rs`,
//! found from the step's shader path, so an edited file shows in the next handout.

use std::path::{Path, PathBuf};

use anyhow::{anyhow, Context as _, Result};
use common::Step;

/// The texts of one step crate, read at run time.
#[derive(Clone, Debug)]
pub struct StepSource {
    /// 1 to 9, the position in the lab.
    pub number: usize,
    /// The crate name, e.g. `step05_specular`.
    pub name: String,
    /// The lab section, e.g. `5. Specular lighting, part 1`.
    pub title: String,
    /// The rest of the crate's first `//!` line, after the title.
    pub summary: String,
    pub crate_dir: PathBuf,
    pub shader_path: PathBuf,
    pub shader: String,
    pub lib_rs_path: PathBuf,
    pub lib_rs: String,
}

impl StepSource {
    /// Reads the step's files. Its crate folder is the parent of the folder holding
    /// its fragment shader (`<crate>/shaders/fragment.glsl`).
    pub fn read(number: usize, step: &Step) -> Result<StepSource> {
        let shader_path = step.fragment_shader.clone();
        let crate_dir = shader_path
            .parent()
            .and_then(Path::parent)
            .ok_or_else(|| anyhow!("{}: not in <crate>/shaders/", shader_path.display()))?
            .to_path_buf();
        let lib_rs_path = crate_dir.join("src/lib.rs");
        let read = |path: &Path| {
            std::fs::read_to_string(path)
                .with_context(|| format!("cannot read {} of {}", path.display(), step.name))
        };
        let shader = read(&shader_path)?;
        let lib_rs = read(&lib_rs_path)?;
        Ok(StepSource {
            number,
            name: step.name.to_string(),
            title: step.title.to_string(),
            summary: summary(&lib_rs, step.title),
            crate_dir,
            shader_path,
            shader,
            lib_rs_path,
            lib_rs,
        })
    }

    /// A file's name as the handout shows it: relative to the folder of the crates,
    /// e.g. `step05_specular/shaders/fragment.glsl`.
    pub fn display_name(&self, path: &Path) -> String {
        let base = self.crate_dir.parent().unwrap_or(Path::new(""));
        path.strip_prefix(base)
            .unwrap_or(path)
            .display()
            .to_string()
    }

    pub fn shader_name(&self) -> String {
        self.display_name(&self.shader_path)
    }

    pub fn lib_rs_name(&self) -> String {
        self.display_name(&self.lib_rs_path)
    }

    /// `src/lib.rs` without what every step changes anyway: the `//!` doc line, the
    /// crate name, the title and the step it builds on (`.after(…)`). What is left is
    /// the step's own setup code.
    pub fn setup_code(&self) -> String {
        self.lib_rs
            .lines()
            .filter(|line| !line.trim_start().starts_with("//!"))
            .filter(|line| !line.trim_start().starts_with(".after("))
            .map(|line| line.replace(&self.name, "STEP_NAME"))
            .map(|line| line.replace(&self.title, "STEP_TITLE"))
            .collect::<Vec<_>>()
            .join("\n")
    }
}

/// The summary in a doc line such as
/// `//! 5. Specular lighting, part 1: A Blinn-Phong highlight from the half vector.`
fn summary(lib_rs: &str, title: &str) -> String {
    let Some(line) = lib_rs
        .lines()
        .find_map(|line| line.trim_start().strip_prefix("//!"))
    else {
        return String::new();
    };
    let line = line.trim();
    if let Some(rest) = line.strip_prefix(title) {
        return rest.trim_start_matches(':').trim().to_string();
    }
    match line.split_once(": ") {
        Some((_, rest)) => rest.trim().to_string(),
        None => line.to_string(),
    }
}

/// A `uniform` the shader declares: its GLSL type and name.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct UniformDeclaration {
    pub glsl_type: String,
    pub name: String,
}

/// The uniforms a GLSL source declares, in order. Comments are removed first; a
/// declaration may name several uniforms (`uniform vec3 a, b;`).
pub fn declared_uniforms(glsl: &str) -> Vec<UniformDeclaration> {
    let code = strip_comments(glsl);
    let mut uniforms = Vec::new();
    for statement in code.split([';', '{', '}']) {
        let mut words = statement.split_whitespace();
        if words.next() != Some("uniform") {
            continue;
        }
        let Some(glsl_type) = words.next() else {
            continue;
        };
        let names = words.collect::<Vec<_>>().join(" ");
        for name in names.split(',') {
            // `name[4]` or `name = value`: keep the name.
            let name = name.split(['[', '=']).next().unwrap_or("").trim();
            if !name.is_empty() {
                uniforms.push(UniformDeclaration {
                    glsl_type: glsl_type.to_string(),
                    name: name.to_string(),
                });
            }
        }
    }
    uniforms
}

/// The source with `// …` and `/* … */` comments replaced by spaces.
fn strip_comments(glsl: &str) -> String {
    let mut out = String::with_capacity(glsl.len());
    let mut rest = glsl;
    while !rest.is_empty() {
        if let Some(after) = rest.strip_prefix("//") {
            rest = after.find('\n').map_or("", |end| &after[end..]);
            out.push(' ');
        } else if let Some(after) = rest.strip_prefix("/*") {
            rest = after.find("*/").map_or("", |end| &after[end + 2..]);
            out.push(' ');
        } else {
            let c = rest.chars().next().unwrap();
            out.push(c);
            rest = &rest[c.len_utf8()..];
        }
    }
    out
}

#[cfg(test)]
mod unit_tests {
    use super::*;

    #[test]
    fn summary_is_the_doc_line_after_the_title() {
        let lib = "//! 5. Specular lighting, part 1: A highlight.\n\nuse common;";
        assert_eq!(summary(lib, "5. Specular lighting, part 1"), "A highlight.");
        assert_eq!(summary(lib, "another title"), "A highlight.");
        assert_eq!(summary("fn main() {}", "x"), "");
    }

    #[test]
    fn uniforms_are_read_without_comments() {
        let glsl = "uniform vec3 a; // uniform float not_this;\n/* uniform int b; */\n\
                    in Block { vec3 x; };\nuniform float c, d[2];\nvoid main() {}";
        let names: Vec<_> = declared_uniforms(glsl)
            .into_iter()
            .map(|u| format!("{} {}", u.glsl_type, u.name))
            .collect();
        assert_eq!(names, ["vec3 a", "float c", "float d"]);
    }
}
