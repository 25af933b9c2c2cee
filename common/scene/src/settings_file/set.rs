//! `--set KEY=VALUE`: one setting from the command line.

use anyhow::{anyhow, bail, Result};
use toml::{Table, Value};

use super::merge_noting;
use crate::settings::Settings;

/// Applies one `--set KEY=VALUE`, e.g. `material.main_sphere.specular_exponent=0`
/// or `light.distance=0`. The key is a TOML key, so a name with a dot is quoted:
/// `materials."Material.001".alpha=0.5`. The value is TOML (`0`, `[1, 0, 0]`, `"Sky"`);
/// a bare word is taken as a string.
pub fn set(settings: &Settings, assignment: &str) -> Result<Settings> {
    set_noting(settings, assignment, &mut Vec::new())
}

/// [`set`], with a warning in `warnings` for a value clamped to its range.
pub fn set_noting(
    settings: &Settings,
    assignment: &str,
    warnings: &mut Vec<String>,
) -> Result<Settings> {
    let source = format!("--set {assignment}");
    // A value is one line of TOML: a line break would start a second key, which the
    // parse below would drop without a word.
    if assignment.chars().any(|c| c.is_control() && c != '\t') {
        bail!(
            "--set {assignment:?}: the value holds a line break (or another control \
             character), and a --set takes one KEY=VALUE on one line: give each setting \
             its own --set, or put several in a --settings file"
        );
    }
    let (path, value) = key_path(assignment).map_err(|e| anyhow!("{source}: {e}"))?;
    let value = parse_value(value.trim());
    let mut path: Vec<&str> = path.iter().map(String::as_str).collect();
    // Singular `material.` reads better on the command line; the file says `materials`.
    if path.first() == Some(&"material") {
        path[0] = "materials";
    }
    match path[..] {
        ["version"] => {
            bail!("{source}: `version` is a settings file's, not a setting: --set cannot change it")
        }
        ["figure", ..] => bail!("{source}: a figure is shown with --figure NAME, not --set"),
        _ => {}
    }
    let mut table = Table::new();
    let mut current = &mut table;
    for (i, part) in path.iter().enumerate() {
        if i + 1 == path.len() {
            current.insert(part.to_string(), value.clone());
        } else {
            current = current
                .entry(part.to_string())
                .or_insert_with(|| Value::Table(Table::new()))
                .as_table_mut()
                .expect("just made a table");
        }
    }
    merge_noting(settings, &table, &source, warnings)
}

/// The parts of `KEY` in `KEY=VALUE`, read as a TOML key (`a.b`, `a."b.c"`, `'a b'`),
/// and the `VALUE`. The `=` is found after the key, so a quoted part may hold one.
fn key_path(assignment: &str) -> Result<(Vec<String>, &str), String> {
    let example = "write KEY=VALUE, e.g. light.distance=0";
    let mut parts = Vec::new();
    let mut rest = assignment.trim_start();
    loop {
        let part;
        (part, rest) = match rest.chars().next() {
            Some(quote @ ('"' | '\'')) => {
                let end = rest[1..]
                    .find(quote)
                    .ok_or_else(|| format!("the key has an unclosed {quote}: {example}"))?;
                let quoted = &rest[..end + 2];
                // TOML reads the quoted part, escapes and all.
                let key: Table = toml::from_str(&format!("{quoted} = 0"))
                    .map_err(|_| format!("`{quoted}` is not a TOML key: {example}"))?;
                let name = key.keys().next().cloned().unwrap_or_default();
                (name, &rest[end + 2..])
            }
            _ => {
                let end = rest.find(['.', '=']).unwrap_or(rest.len());
                (rest[..end].trim().to_string(), &rest[end..])
            }
        };
        if part.is_empty() {
            return Err(format!("empty name in the key: {example}"));
        }
        parts.push(part);
        rest = rest.trim_start();
        match rest.chars().next() {
            Some('.') => rest = rest[1..].trim_start(),
            Some('=') => return Ok((parts, &rest[1..])),
            _ => return Err(example.to_string()),
        }
    }
}

pub(super) fn parse_value(text: &str) -> Value {
    // Parse as the right-hand side of a TOML line; a bare word becomes a string.
    match toml::from_str::<Table>(&format!("value = {text}")) {
        Ok(mut table) => table.remove("value").expect("parsed value"),
        Err(_) => Value::String(text.to_string()),
    }
}
