//! Material libraries: read as a capped regular file, checked line by line, then parsed
//! by tobj (the one MTL reader; the lab's checks are on top of it, not beside it). The
//! checks give the MTL format's own meaning to lines tobj would panic on or reject whole
//! (`Kd 0.5` is 0.5 0.5 0.5), and turn a bad number into a warning naming the line, the
//! material's other values kept.

use std::collections::HashMap;
use std::path::Path;

use anyhow::{anyhow, Result};

use crate::files::{self, Kind};
use crate::limits;

/// What a library gave: its materials by name, and the warnings for its lines.
pub(super) struct Library {
    pub materials: Vec<tobj::Material>,
    pub ids: HashMap<String, usize>,
    pub warnings: Vec<String>,
}

/// Reads and checks one `.mtl` file. An error (missing, unreadable) names the file.
pub(super) fn load(path: &Path) -> Result<Library> {
    let (text, not_utf8) = files::read_text_lossy(path, Kind::Materials)?;
    let text = super::logical_lines(&text);
    let (checked, mut warnings) = sanitise(path, &text);
    warnings.splice(0..0, not_utf8);
    // tobj panics on `Ka`, `Kd`, `Ks` or `Ke` with fewer than 3 numbers (its
    // `parse_float3` unwraps a 3-element conversion); `check` rewrites every such line
    // as 3 numbers or leaves it out, so no text it gives tobj can do that.
    match tobj::load_mtl_buf(&mut checked.as_bytes()) {
        Ok((materials, ids)) => Ok(Library {
            materials,
            ids: ids.into_iter().collect(),
            warnings,
        }),
        Err(e) => Err(anyhow!("{}: {e}", path.display())),
    }
}

/// Keys with a colour: `r`, or `r g b`.
const COLOURS: [&str; 6] = ["Ka", "Kd", "Ks", "Ke", "Kt", "Tf"];
/// Keys with one number.
const NUMBERS: [&str; 4] = ["Ns", "Ni", "d", "Tr"];

/// The setting an MTL key's value becomes, for its range (`limits::range_of`).
fn setting_of(key: &str) -> Option<&'static str> {
    Some(match key {
        "Kd" => "diffuse",
        "Ks" => "specular",
        "Ke" => "emissive",
        "Ka" => "ambient",
        "Ns" => "specular_exponent",
        "d" | "Tr" => "alpha",
        _ => return None,
    })
}

/// The name of the unknown key a texture transform is handed to `convert_material`
/// under (tobj keeps keys it does not know in `unknown_param`).
pub(super) const TRANSFORM_KEY: &str = "shading_lab_tex_coord_transform";

/// The text with each line tobj could not take rewritten or left out, and a warning
/// for each line changed.
pub(super) fn sanitise(path: &Path, text: &str) -> (String, Vec<String>) {
    let mut out = String::with_capacity(text.len());
    let mut warnings = Vec::new();
    let mut state = State::default();
    for (index, line) in text.lines().enumerate() {
        let mut warn = |what: String| {
            warnings.push(format!("warning: {}:{}: {what}", path.display(), index + 1))
        };
        check_line(&Line::new(line, index + 1), &mut state, &mut out, &mut warn);
        out.push('\n');
    }
    (out, warnings)
}

/// What the check carries from line to line.
#[derive(Default)]
struct State {
    /// Material names with the line that defined them.
    defined: HashMap<String, usize>,
    /// Whether the material being read has `d`.
    has_d: bool,
    /// The material being read, quoted as a settings key.
    material: String,
}

/// One line of a library, split into its key and values.
struct Line<'a> {
    /// The line without its leading blanks (tobj finds a map's file name by its offset).
    text: &'a str,
    number: usize,
    key: &'a str,
    values: Vec<&'a str>,
    /// The values as numbers, when they all are.
    numbers: Option<Vec<f32>>,
}

impl<'a> Line<'a> {
    fn new(line: &'a str, number: usize) -> Self {
        let text = line.trim_start();
        let mut words = text.split_whitespace();
        let key = words.next().unwrap_or("");
        let values: Vec<&str> = words.collect();
        let numbers = values.iter().map(|v| v.parse().ok()).collect();
        Line {
            text,
            number,
            key,
            values,
            numbers,
        }
    }
}

/// Adds to `out` what tobj is given for one line.
fn check_line(line: &Line, state: &mut State, out: &mut String, warn: &mut dyn FnMut(String)) {
    let key = line.key;
    if COLOURS.contains(&key) {
        colour(line, &state.material, out, warn);
    } else if NUMBERS.contains(&key) || key == "illum" {
        number(line, state, out, warn);
    } else if key.starts_with("map_") || key == "bump" || key == "disp" || key == "decal" {
        map(line, out, warn);
    } else if key == "newmtl" {
        new_material(line, state, out, warn);
    } else if key == TRANSFORM_KEY {
        // Ours only: never taken from a file.
    } else {
        out.push_str(line.text);
    }
}

/// A value outside its setting's range, clamped as a value from anywhere else.
fn clamp(line: &Line, material: &str, value: f32, warn: &mut dyn FnMut(String)) -> f32 {
    let Some(setting) = setting_of(line.key) else {
        return value;
    };
    let range = limits::range_of(&format!("materials.{material}.{setting}"));
    let clamped = limits::clamp_to(setting, value, range.clone());
    if clamped.warning.is_some() {
        warn(format!(
            "`{}`: the {} must be {} to {}; clamped to {}",
            line.text.trim(),
            setting.replace('_', " "),
            range.start(),
            range.end(),
            clamped.value
        ));
    }
    clamped.value
}

/// `Kd r g b` and the other colours: 1 number is grey, 2 are read as the format's
/// reader would, spectral and xyz colours are left out.
fn colour(line: &Line, material: &str, out: &mut String, warn: &mut dyn FnMut(String)) {
    let (key, values) = (line.key, &line.values);
    let rgb = match line.numbers.as_deref() {
        _ if matches!(values.first(), Some(&"spectral" | &"xyz")) => {
            warn(format!(
                "`{}` colours are not supported; the default is used",
                values[0]
            ));
            None
        }
        Some([r]) if r.is_finite() => Some([*r; 3]),
        Some([r, g]) if r.is_finite() && g.is_finite() => {
            warn(format!(
                "`{key}` takes 1 or 3 numbers, not 2; reading it as {r} {g} {g}"
            ));
            Some([*r, *g, *g])
        }
        Some([r, g, b, ..]) if [r, g, b].iter().all(|c| c.is_finite()) => Some([*r, *g, *b]),
        _ => {
            warn(format!(
                "`{}`: `{key}` takes 1 or 3 finite numbers; the default is used",
                line.text.trim()
            ));
            None
        }
    };
    if let Some(rgb) = rgb {
        // One warning for the line, however many of its numbers are out of range.
        let mut first = None;
        let rgb = rgb.map(|c| {
            clamp(line, material, c, &mut |w| {
                first.get_or_insert(w);
            })
        });
        warn_all(warn, first);
        out.push_str(&format!("{key} {} {} {}", rgb[0], rgb[1], rgb[2]));
    }
}

/// `Ns`, `Ni`, `d`, `Tr` and `illum`: one finite number (`illum` a whole one).
fn number(line: &Line, state: &mut State, out: &mut String, warn: &mut dyn FnMut(String)) {
    let key = line.key;
    match line.numbers.as_deref() {
        Some([n, ..])
            if n.is_finite() && (key != "illum" || line.values[0].parse::<u8>().is_ok()) =>
        {
            match key {
                // `Tr` is the other spelling of `d`, as 1 − d; `d` wins if both.
                "Tr" if state.has_d => warn(format!(
                    "`{}`: the material has `d` already, which is used",
                    line.text.trim()
                )),
                "Tr" => {
                    let alpha = clamp(line, &state.material, 1.0 - n, warn);
                    out.push_str(&format!("d {alpha}"));
                }
                "d" | "Ns" => {
                    state.has_d |= key == "d";
                    let value = clamp(line, &state.material, *n, warn);
                    out.push_str(&format!("{key} {value}"));
                }
                _ => out.push_str(line.text),
            }
        }
        _ => warn(format!(
            "`{}`: `{key}` takes a finite number; the default is used",
            line.text.trim()
        )),
    }
}

/// A texture map: its options checked, `-s` and `-o` of `map_Kd` handed on.
fn map(line: &Line, out: &mut String, warn: &mut dyn FnMut(String)) {
    let key = line.key;
    match super::map_options::parse(line.text) {
        Ok(map) => {
            warn_all(warn, map.warning.clone());
            if map.transform.is_some() && key != "map_Kd" {
                warn(format!(
                    "`{key}`: -s and -o are applied from `map_Kd` alone (one set of \
                     texture coordinates for all the maps); these are ignored"
                ));
            }
            out.push_str(&format!("{key} {}", map.file));
            if let Some(transform) = map.transform.filter(|_| key == "map_Kd") {
                out.push_str(&format!("\n{TRANSFORM_KEY} {transform}"));
            }
        }
        Err(e) => warn(format!("`{}`: {e}; it is left out", line.text.trim())),
    }
}

/// `newmtl NAME`: a material with no name is `unnamed`; one defined again is noted.
fn new_material(line: &Line, state: &mut State, out: &mut String, warn: &mut dyn FnMut(String)) {
    let name = line.text["newmtl".len()..].trim();
    let name = if name.is_empty() {
        warn("`newmtl` needs a name; the material is named `unnamed`".to_string());
        "unnamed"
    } else {
        name
    };
    if let Some(first) = state.defined.insert(name.to_string(), line.number) {
        warn(format!(
            "material `{name}` is defined again (first at line {first}); \
             this later one is used"
        ));
    }
    state.material = crate::limits::quoted_key(name);
    state.has_d = false;
    out.push_str(&format!("newmtl {name}"));
}

fn warn_all(warn: &mut dyn FnMut(String), warning: Option<String>) {
    if let Some(warning) = warning {
        warn(warning);
    }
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

/// The libraries an `mtllib` line names, from the OBJ file's folder: the rest of the
/// line when a file of that name exists (a name may hold spaces), else each word (the
/// format allows several files on one line).
pub(super) fn library_paths(obj: &Path, rest: &str) -> Vec<std::path::PathBuf> {
    let folder = obj.parent().unwrap_or(Path::new(""));
    let whole = folder.join(rest);
    if whole.is_file() || !rest.contains(char::is_whitespace) {
        return vec![whole];
    }
    rest.split_whitespace()
        .map(|name| folder.join(name))
        .collect()
}

impl Materials {
    /// Loads the libraries of one `mtllib` line. Returns their materials with their ids
    /// among them (as tobj's loader takes them); `None` when none could be read.
    pub fn load_line(
        &mut self,
        obj: &Path,
        rest: &str,
    ) -> Option<(Vec<tobj::Material>, HashMap<String, usize>)> {
        let (mut list, mut ids, mut names) = (Vec::new(), HashMap::new(), Vec::new());
        let mut any = false;
        for path in library_paths(obj, rest) {
            match load(&path) {
                Ok(library) => {
                    any = true;
                    names.extend(library.materials.iter().map(|m| m.name.clone()));
                    let offset = list.len();
                    ids.extend(library.ids.iter().map(|(n, id)| (n.clone(), id + offset)));
                    list.extend(library.materials.iter().cloned());
                    self.merge_library(library);
                }
                Err(e) => {
                    self.failed = true;
                    self.warnings.push(format!(
                        "warning: {e:#} (a material library of {}); using the default material",
                        obj.display()
                    ))
                }
            }
        }
        self.names.push(names);
        any.then_some((list, ids))
    }

    fn merge_library(&mut self, library: Library) {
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
}
