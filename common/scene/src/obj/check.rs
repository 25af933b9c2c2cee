//! What the reader says of a file: what is wrong with a line it cannot read, a
//! `usemtl` naming no material, and the logical lines of a file with odd line ends.

use std::borrow::Cow;
use std::collections::HashSet;
use std::path::Path;

/// What is wrong with line `number` (from 1), which the reader could not read, as
/// `file:line: what (the line)`.
pub(super) fn describe(path: &Path, text: &str, number: usize) -> String {
    let mut counts = [0usize; 3]; // v, vt, vn above the line
    let totals = count_data(text);
    let line = text.lines().nth(number - 1).unwrap_or("");
    for line in text.lines().take(number - 1) {
        match line.split_whitespace().next() {
            Some("v") => counts[0] += 1,
            Some("vt") => counts[1] += 1,
            Some("vn") => counts[2] += 1,
            _ => {}
        }
    }
    let mut words = line.split_whitespace();
    let key = words.next();
    let values: Vec<&str> = words.collect();
    let not_numbers = |values: &[&str]| values.iter().any(|v| v.parse::<f32>().is_err());
    let problem = match key {
        Some("v") if values.len() < 3 || not_numbers(&values[..3]) => {
            "`v` takes 3 numbers".to_string()
        }
        Some("v") if values.len() == 4 => format!(
            "`v`'s 4th number (w) divides the position, so it must be a number other than \
             0, not `{}`; give 1, or only x y z",
            values[3]
        ),
        Some("v") => format!(
            "`v` takes 3 numbers (x y z), 4 (and w) or 6 (and a colour), not {}",
            values.len()
        ),
        Some("vn") => "`vn` takes 3 numbers".to_string(),
        Some("vt") => "`vt` takes 2 numbers".to_string(),
        Some("f") if values.is_empty() => "a face needs 3 or more corners".to_string(),
        Some("f") => values
            .iter()
            .find_map(|corner| corner_problem(corner, &counts, &totals))
            .unwrap_or_else(|| "this face cannot be read".to_string()),
        Some("usemtl") => "`usemtl` needs a material name".to_string(),
        _ => "this line cannot be read".to_string(),
    };
    format!("{}:{number}: {problem} (`{}`)", path.display(), line.trim())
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
        let name = NAMES[k];
        if number > 0 && number as usize <= totals[k] && number as usize > so_far[k] {
            return Some(format!(
                "corner `{corner}` refers to `{name}` number {number}, which comes further \
                 down; a face can use only the `{name}` lines above it ({} here)",
                so_far[k]
            ));
        }
        let in_range = match number {
            0 => false,
            n if n > 0 => n as usize <= totals[k],
            n => n.unsigned_abs() as usize <= so_far[k],
        };
        if !in_range {
            return Some(format!(
                "corner `{corner}` refers to `{name}` number {number}, but the file has {} `{name}` line{} (indices count from 1, or back from -1)",
                totals[k],
                if totals[k] == 1 { "" } else { "s" }
            ));
        }
    }
    None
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
