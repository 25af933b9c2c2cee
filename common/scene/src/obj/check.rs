//! What tobj does not say: the line of an error, numbers that are not finite, a
//! `usemtl` naming no material, corners that mix normals and none. Only files the fast
//! reader hands to tobj are scanned, so the common files pay nothing.

use std::borrow::Cow;
use std::collections::HashSet;
use std::path::Path;

/// The first line tobj could have failed on, as `file:line: what (the line)`, or the
/// file and tobj's own words when no line is to blame.
pub(super) fn locate_error(path: &Path, text: &str, error: &tobj::LoadError) -> String {
    let mut counts = [0usize; 3]; // v, vt, vn so far
    let totals = count_data(text);
    for (index, line) in text.lines().enumerate() {
        let mut words = line.split_whitespace();
        let key = words.next();
        let values: Vec<&str> = words.collect();
        let problem = match key {
            Some("v") | Some("vn") => {
                let k = if key == Some("v") { 0 } else { 2 };
                counts[k] += 1;
                (values.len() < 3 || values.iter().any(|v| v.parse::<f32>().is_err()))
                    .then(|| format!("`{}` takes 3 numbers", key.unwrap()))
            }
            Some("vt") => {
                counts[1] += 1;
                (values.is_empty() || values.iter().any(|v| v.parse::<f32>().is_err()))
                    .then(|| "`vt` takes 2 numbers".to_string())
            }
            Some("f") if values.is_empty() => Some("a face needs 3 or more corners".to_string()),
            Some("f") => values
                .iter()
                .find_map(|corner| corner_problem(corner, &counts, &totals)),
            Some("usemtl") if line.trim() == "usemtl" => {
                Some("`usemtl` needs a material name".to_string())
            }
            _ => None,
        };
        if let Some(problem) = problem {
            return format!(
                "{}:{}: {problem} (`{}`)",
                path.display(),
                index + 1,
                line.trim()
            );
        }
    }
    format!("{}: {error}", path.display())
}

fn count_data(text: &str) -> [usize; 3] {
    let mut totals = [0; 3];
    for line in text.lines() {
        match line.split_whitespace().next() {
            Some("v") => totals[0] += 1,
            Some("vt") => totals[1] += 1,
            Some("vn") => totals[2] += 1,
            _ => {}
        }
    }
    totals
}

/// What is wrong with one corner `v/vt/vn`, with the data read so far (for negative
/// indices) and in the whole file (for positive ones).
fn corner_problem(corner: &str, so_far: &[usize; 3], totals: &[usize; 3]) -> Option<String> {
    const NAMES: [&str; 3] = ["v", "vt", "vn"];
    let parts: Vec<&str> = corner.split('/').collect();
    if parts.len() > 3 || parts[0].is_empty() {
        return Some(format!(
            "corner `{corner}` is not v, v/vt, v//vn or v/vt/vn"
        ));
    }
    for (k, part) in parts.iter().enumerate() {
        if part.is_empty() {
            continue;
        }
        let Ok(number) = part.parse::<i64>() else {
            return Some(format!("corner `{corner}`: `{part}` is not a whole number"));
        };
        let in_range = match number {
            0 => false,
            n if n > 0 => n as usize <= totals[k],
            n => n.unsigned_abs() as usize <= so_far[k],
        };
        if !in_range {
            let name = NAMES[k];
            return Some(format!(
                "corner `{corner}` refers to `{name}` number {number}, but the file has {} `{name}` line{} (indices count from 1, or back from -1)",
                totals[k],
                if totals[k] == 1 { "" } else { "s" }
            ));
        }
    }
    None
}

/// Warnings for what tobj took silently: data lines with numbers that are not finite,
/// `usemtl` lines naming no loaded material, and meshes whose corners mix normals and
/// none (tobj gives those corners another corner's normal). `libraries` holds the
/// names each `mtllib` line gave, in order; `None` when one could not be read (its own
/// warning covers the `usemtl` lines).
pub(super) fn warnings(
    path: &Path,
    text: &str,
    libraries: Option<&Vec<Vec<String>>>,
) -> Vec<String> {
    let mut warnings = Vec::new();
    let mut libraries = libraries.map(|l| l.iter());
    let mut known: HashSet<&str> = HashSet::new();
    let mut warned: HashSet<&str> = HashSet::new();
    let mut non_finite = Vec::new();
    let mut mixed_reported = false;
    let mut shape: Option<bool> = None;
    for (index, line) in text.lines().enumerate() {
        let number = index + 1;
        let mut words = line.split_whitespace();
        match words.next() {
            Some(key @ ("v" | "vt" | "vn")) => {
                let bad = words.any(|w| w.parse::<f32>().is_ok_and(|v| !v.is_finite()));
                if bad {
                    non_finite.push((number, key));
                }
            }
            Some("mtllib") => {
                if let Some(names) = libraries.as_mut().and_then(Iterator::next) {
                    known.extend(names.iter().map(String::as_str));
                }
            }
            Some("usemtl") => {
                let name = line.trim_start()["usemtl".len()..].trim();
                let unknown = !name.is_empty() && !known.contains(name);
                // Once per name: a file may switch to it thousands of times.
                if libraries.is_some() && unknown && warned.insert(name) {
                    warnings.push(unknown_material(path, number, name, &known));
                }
                shape = None;
            }
            Some("o" | "g") => shape = None,
            Some("f") => {
                for corner in words {
                    let has_normal = corner.split('/').nth(2).is_some_and(|n| !n.is_empty());
                    if *shape.get_or_insert(has_normal) != has_normal && !mixed_reported {
                        warnings.push(format!(
                            "warning: {}:{number}: some corners of this mesh have normals and some not; \
                             give every corner of a mesh a normal (v//vn), or none",
                            path.display()
                        ));
                        mixed_reported = true;
                    }
                }
            }
            _ => {}
        }
    }
    if let Some(&(first, key)) = non_finite.first() {
        let more = match non_finite.len() {
            1 => String::new(),
            n => format!(" (and {} more lines)", n - 1),
        };
        let what = match key {
            "v" => "faces using these positions are left out",
            "vn" => "smooth normals are used instead",
            _ => "0 is used instead",
        };
        warnings.push(format!(
            "warning: {}:{first}: `{key}` has a number that is not finite{more}; {what}",
            path.display()
        ));
    }
    warnings
}

/// `usemtl` naming a material no library has, with the closest name there is.
pub(super) fn unknown_material(
    path: &Path,
    line: usize,
    name: &str,
    known: &HashSet<&str>,
) -> String {
    let nearest = known
        .iter()
        .map(|k| (strsim::damerau_levenshtein(name, k), *k))
        .min();
    let hint = match nearest {
        Some((distance, k)) if distance <= (name.len() / 3).max(1) => {
            format!(" (did you mean `{k}`?)")
        }
        _ if known.is_empty() => " (no material library was loaded)".to_string(),
        _ => String::new(),
    };
    format!(
        "warning: {}:{line}: `usemtl {name}`: no material of that name{hint}; using the default material",
        path.display()
    )
}

/// The text with its logical lines on lines of their own, for the line-based readers:
/// old Mac files' CR-only line ends become "\n", and a line ending in a backslash (the
/// OBJ and MTL formats' continuation) is joined to the next, with an empty line after
/// it so that the lines after keep their numbers. A comment's backslash is its own.
pub fn logical_lines(text: &str) -> Cow<'_, str> {
    let bytes = text.as_bytes();
    let lone_cr = (0..bytes.len()).any(|i| bytes[i] == b'\r' && bytes.get(i + 1) != Some(&b'\n'));
    let continued = text
        .lines()
        .any(|l| l.trim_end().ends_with('\\') && !l.trim_start().starts_with('#'));
    if !lone_cr && !continued {
        return Cow::Borrowed(text);
    }
    let text = text.replace("\r\n", "\n").replace('\r', "\n");
    let mut out = String::with_capacity(text.len() + 1);
    let mut joined = 0;
    for line in text.lines() {
        match line.trim_end().strip_suffix('\\') {
            Some(head) if !line.trim_start().starts_with('#') => {
                out.push_str(head);
                out.push(' ');
                joined += 1;
            }
            _ => {
                out.push_str(line);
                out.push('\n');
                out.extend(std::iter::repeat_n('\n', joined));
                joined = 0;
            }
        }
    }
    Cow::Owned(out)
}
