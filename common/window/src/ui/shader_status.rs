//! Under the Fragment Shader combo: when the shader was last built, or its error. An
//! error shows its first line (with file:line) and a "did you mean" for a misspelt name;
//! the rest of the driver's log (overload candidates, follow-on errors) is folded.

use std::path::Path;

use egui::{Color32, RichText, Ui};

use lab_scene::clock::LocalTime;

/// The last build of the shader in the window, as the panel shows it.
#[derive(Default)]
pub struct ShaderStatus {
    /// When the shader was last built well.
    pub reloaded: Option<LocalTime>,
    /// When a save last failed to build.
    pub failed: Option<LocalTime>,
    /// The error the hint below was made for, and the hint.
    hint: Option<(String, Option<String>)>,
}

impl ShaderStatus {
    pub fn loaded(&mut self) {
        self.reloaded = Some(LocalTime::now());
        self.failed = None;
    }

    pub fn failed(&mut self) {
        self.failed = Some(LocalTime::now());
    }

    /// The status line, and `error` (the reloader's) folded, for the shader `file`.
    pub fn show(&mut self, ui: &mut Ui, error: Option<&str>, file: &Path) {
        let Some(error) = error else {
            if let Some(at) = &self.reloaded {
                ui.small(format!("reloaded {}", at.time_of_day()))
                    .on_hover_text("the last save built; the window draws it");
            }
            return;
        };
        if self
            .hint
            .as_ref()
            .is_none_or(|(for_error, _)| for_error != error)
        {
            let hint = did_you_mean(error, file);
            self.hint = Some((error.to_string(), hint));
        }
        let when =
            (self.failed.as_ref()).map_or(String::new(), |t| format!(" at {}", t.time_of_day()));
        ui.label(
            RichText::new(format!(
                "Shader error{when} (the last good shader is drawing):"
            ))
            .color(Color32::RED),
        );
        let mut lines = error.lines();
        let first = lines.next().unwrap_or_default();
        ui.label(monospace(first));
        if let Some((_, Some(hint))) = &self.hint {
            ui.label(RichText::new(hint).color(Color32::YELLOW));
        }
        let rest: Vec<&str> = lines.collect();
        if !rest.is_empty() {
            egui::CollapsingHeader::new(format!("{} more lines of the log", rest.len()))
                .id_salt("shader log")
                .default_open(false)
                .show(ui, |ui| {
                    egui::ScrollArea::vertical()
                        .max_height(160.0)
                        .show(ui, |ui| ui.label(monospace(&rest.join("\n"))));
                });
        }
    }
}

fn monospace(text: &str) -> RichText {
    RichText::new(text)
        .monospace()
        .small()
        .color(Color32::LIGHT_RED)
}

/// For a log that says a name is undeclared (Mesa: "`halfVectr' undeclared", NVIDIA:
/// "undefined variable "halfVectr""), the nearest name the shader file uses elsewhere.
pub fn did_you_mean(log: &str, file: &Path) -> Option<String> {
    let name = undeclared_name(log)?;
    let source = std::fs::read_to_string(file).ok()?;
    let nearest = identifiers(&source)
        .filter(|word| *word != name)
        .map(|word| (strsim::levenshtein(name, word), word))
        .min()?;
    let (distance, word) = nearest;
    (distance <= name.len().max(4) / 3)
        .then(|| format!("`{name}` is not declared: did you mean `{word}`?"))
}

fn undeclared_name(log: &str) -> Option<&str> {
    for line in log.lines() {
        let name = if let Some(at) = line.find("' undeclared") {
            line[..at].rsplit('`').next()
        } else if let Some(at) = line.find("undefined variable \"") {
            line[at + "undefined variable \"".len()..].split('"').next()
        } else {
            None
        };
        if let Some(name) = name.filter(|n| !n.is_empty()) {
            return Some(name);
        }
    }
    None
}

/// The words of a GLSL source that may be names: letters, digits and `_`, not first a digit.
fn identifiers(source: &str) -> impl Iterator<Item = &str> {
    source
        .split(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
        .filter(|w| {
            w.chars()
                .next()
                .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_misspelt_local_is_told_the_declared_name() {
        let dir = std::env::temp_dir().join(format!("shader_status_{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let file = dir.join("fragment.glsl");
        let source = "void main() {\n  vec3 halfVector = normalize(a + b);\n  float s = dot(n, halfVectr);\n}\n";
        std::fs::write(&file, source).unwrap();
        let mesa = "fragment.glsl:3:20: error: `halfVectr' undeclared\n\
                    fragment.glsl:3:12: error: no matching function for call to `dot(vec3, error)'; candidates are:\n\
                    fragment.glsl:3:12: error:    float dot(float, float)";
        assert_eq!(
            did_you_mean(mesa, &file).as_deref(),
            Some("`halfVectr` is not declared: did you mean `halfVector`?")
        );
        let nvidia = "fragment.glsl:3: error C1008: undefined variable \"halfVectr\"";
        assert!(did_you_mean(nvidia, &file)
            .unwrap()
            .contains("`halfVector`"));
        assert_eq!(
            did_you_mean("fragment.glsl:3: error: syntax error", &file),
            None
        );
        let far = "fragment.glsl:3:20: error: `zebra' undeclared";
        assert_eq!(did_you_mean(far, &file), None, "nothing near: no guess");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
