//! Material libraries: read as a capped regular file, checked line by line, then parsed
//! by tobj. The checks give the MTL format's own meaning to lines tobj would panic on or
//! reject whole (`Kd 0.5` is 0.5 0.5 0.5), and turn a bad number into a warning naming
//! the line, the material's other values kept.

use std::collections::HashMap;
use std::panic::AssertUnwindSafe;
use std::path::Path;

use anyhow::{anyhow, Result};

use crate::files::{self, Kind};

/// What a library gave: its materials by name, and the warnings for its lines.
pub(super) struct Library {
    pub materials: Vec<tobj::Material>,
    pub ids: HashMap<String, usize>,
    pub warnings: Vec<String>,
}

/// Reads and checks one `.mtl` file. An error (missing, unreadable) names the file.
pub(super) fn load(path: &Path) -> Result<Library> {
    let text = files::read_text(path, Kind::Materials)?;
    let (checked, warnings) = check(path, &text);
    let parsed = std::panic::catch_unwind(AssertUnwindSafe(|| {
        tobj::load_mtl_buf(&mut checked.as_bytes())
    }));
    match parsed {
        Ok(Ok((materials, ids))) => Ok(Library {
            materials,
            ids: ids.into_iter().collect(),
            warnings,
        }),
        Ok(Err(e)) => Err(anyhow!("{}: {e}", path.display())),
        Err(_) => Err(anyhow!(
            "{}: the material reader failed on this file",
            path.display()
        )),
    }
}

/// Keys with a colour: `r`, or `r g b`.
const COLOURS: [&str; 6] = ["Ka", "Kd", "Ks", "Ke", "Kt", "Tf"];
/// Keys with one number.
const NUMBERS: [&str; 4] = ["Ns", "Ni", "d", "Tr"];

/// The text with each line tobj could not take rewritten or left out, and a warning
/// for each line changed.
pub(super) fn check(path: &Path, text: &str) -> (String, Vec<String>) {
    let mut out = String::with_capacity(text.len());
    let mut warnings = Vec::new();
    for (index, line) in text.lines().enumerate() {
        let line = line.trim_start(); // tobj finds a map's file name by its offset
        let mut warn = |what: String| {
            warnings.push(format!("warning: {}:{}: {what}", path.display(), index + 1))
        };
        let mut words = line.split_whitespace();
        let key = words.next().unwrap_or("");
        let values: Vec<&str> = words.collect();
        let numbers: Option<Vec<f32>> = values.iter().map(|v| v.parse().ok()).collect();
        if COLOURS.contains(&key) {
            match numbers.as_deref() {
                _ if matches!(values.first(), Some(&"spectral" | &"xyz")) => {
                    warn(format!(
                        "`{}` colours are not supported; the default is used",
                        values[0]
                    ));
                }
                Some([r]) if r.is_finite() => out.push_str(&format!("{key} {r} {r} {r}")),
                Some([r, g]) if r.is_finite() && g.is_finite() => {
                    warn(format!(
                        "`{key}` takes 1 or 3 numbers, not 2; reading it as {r} {g} {g}"
                    ));
                    out.push_str(&format!("{key} {r} {g} {g}"));
                }
                Some([r, g, b, ..]) if [r, g, b].iter().all(|c| c.is_finite()) => {
                    out.push_str(&format!("{key} {r} {g} {b}"))
                }
                _ => warn(format!(
                    "`{line}`: `{key}` takes 1 or 3 finite numbers; the default is used",
                    line = line.trim()
                )),
            }
        } else if NUMBERS.contains(&key) || key == "illum" {
            match numbers.as_deref() {
                Some([n, ..])
                    if n.is_finite() && (key != "illum" || values[0].parse::<u8>().is_ok()) =>
                {
                    out.push_str(line)
                }
                _ => warn(format!(
                    "`{}`: `{key}` takes a finite number; the default is used",
                    line.trim()
                )),
            }
        } else if key.starts_with("map_") || key == "bump" || key == "disp" || key == "decal" {
            if values.is_empty() {
                warn(format!("`{key}` names no file; it is left out"));
            } else {
                out.push_str(line);
            }
        } else if key == "newmtl" && values.is_empty() {
            warn("`newmtl` needs a name; the material is named `unnamed`".to_string());
            out.push_str("newmtl unnamed");
        } else {
            out.push_str(line);
        }
        out.push('\n');
    }
    (out, warnings)
}

/// Material libraries merged as tobj merges them, with the warnings of their lines and
/// of those that could not be read.
#[derive(Default)]
pub(super) struct Materials {
    pub list: Vec<tobj::Material>,
    pub ids: HashMap<String, usize>,
    pub warnings: Vec<String>,
    /// A library could not be read: its warning covers the `usemtl` lines naming it.
    pub failed: bool,
    /// The names each library gave, in the order they were read.
    pub names: Vec<Vec<String>>,
}

impl Materials {
    pub fn merge(&mut self, obj: &Path, loaded: Result<Library>) {
        match loaded {
            Ok(library) => {
                (self.names).push(library.materials.iter().map(|m| m.name.clone()).collect());
                let offset = self.list.len();
                self.list.extend(library.materials);
                (self.ids).extend(
                    library
                        .ids
                        .into_iter()
                        .map(|(name, id)| (name, id + offset)),
                );
                self.warnings.extend(library.warnings);
            }
            Err(e) => {
                self.failed = true;
                self.names.push(Vec::new());
                self.warnings.push(format!(
                    "warning: {e:#} (a material library of {}); using the default material",
                    obj.display()
                ))
            }
        }
    }
}
