//! Settings as a TOML file (`--settings`, the UI's Save and Screenshot buttons) and as
//! `--set KEY=VALUE` overrides. A file or override only needs the keys it changes: it
//! is laid over the defaults, and an unknown key is an error that names it.

use std::path::{Path, PathBuf};

use anyhow::{anyhow, bail, Context as _, Result};
use toml::{Table, Value};

use crate::files;
use crate::settings::{check_size, orbit_offset, Settings};

/// The settings files' version. Version 1 (files with no `version`) was written before
/// the camera and light followed the lab's rotation conventions: its yaws show the
/// lab's view mirrored, and its camera orbited the model's centre, not the origin.
pub const VERSION: i64 = 2;

/// The keys every file that *Save settings* or *Screenshot* wrote has.
const SAVED_KEYS: [&str; 6] = [
    "size",
    "camera",
    "light",
    "ambient_colour_and_intensity",
    "environment",
    "materials",
];

/// Reads a settings file; relative paths in it are taken from the file's folder.
pub fn read(path: &Path) -> Result<Table> {
    let text = files::read_text(path, files::Kind::Settings)?;
    let mut table: Table =
        toml::from_str(&text).map_err(|e| anyhow!("settings {}: {e}", path.display()))?;
    match table.get("version") {
        None | Some(Value::Integer(1 | VERSION)) => {}
        Some(other) => bail!(
            "settings {}: `version = {other}` is not one this program reads (1 or {VERSION}); \
             leave `version` out for a file written by hand",
            path.display()
        ),
    }
    let folder = path.parent().unwrap_or(Path::new("."));
    for key in ["model", "fragment_shader"] {
        if let Some(Value::String(file)) = table.get_mut(key) {
            *file = folder.join(&*file).display().to_string();
        }
    }
    // A cube map is a path from the file's folder too, unless it names a bundled one.
    if let Some(Value::String(environment)) = table.get_mut("environment") {
        let bundled = crate::assets::names_bundled_environment(environment, folder);
        if !environment.is_empty() && !bundled {
            *environment = folder.join(&*environment).display().to_string();
        }
    }
    Ok(table)
}

/// Converts a version 1 file (`version = 1`, or a complete saved file with no
/// `version`: only *Save settings* wrote those) to the current conventions, so that it
/// shows the view it showed when it was saved. A file written by hand with no `version`
/// is taken as it stands: the lab's numbers mean what the lab says. `centre` is the
/// model's centre. Returns a note for the user when it converted something.
pub fn upgrade(table: &mut Table, centre: glam::Vec3, source: &str) -> Option<String> {
    let old = match table.remove("version") {
        Some(Value::Integer(1)) => true,
        Some(_) => false,
        None => SAVED_KEYS.iter().all(|key| table.contains_key(*key)),
    };
    if !old {
        return None;
    }
    let mut changes = Vec::new();
    let number = |t: &Table, key: &str| {
        t.get(key)
            .and_then(|v| v.as_float().or(v.as_integer().map(|i| i as f64)))
    };
    if let Some(Value::Table(light)) = table.get_mut("light") {
        // The old Y rotation was the lab's about −yaw; the light kept its centre.
        for key in ["yaw_deg", "yaw_speed"] {
            if let Some(value) = number(light, key) {
                light.insert(key.into(), Value::Float(-value));
                changes.push(format!("light {key} {value} → {}", -value));
            }
        }
    }
    if let Some(Value::Table(camera)) = table.get_mut("camera") {
        if let (Some(yaw), Some(pitch), Some(distance)) = (
            number(camera, "yaw_deg"),
            number(camera, "pitch_deg"),
            number(camera, "distance"),
        ) {
            // The same camera position, now measured from the origin.
            let eye = centre + orbit_offset(-yaw as f32, pitch as f32, distance as f32);
            let new_distance = eye.length().max(1e-6);
            let new_pitch = (-eye.y / new_distance).clamp(-1.0, 1.0).asin().to_degrees();
            let new_yaw = (-eye.x).atan2(eye.z).to_degrees();
            camera.insert("yaw_deg".into(), Value::Float(new_yaw as f64));
            camera.insert("pitch_deg".into(), Value::Float(new_pitch as f64));
            camera.insert("distance".into(), Value::Float(new_distance as f64));
            changes.push(format!(
                "camera yaw {yaw:.1}° pitch {pitch:.1}° distance {distance:.3} → \
                 yaw {new_yaw:.1}° pitch {new_pitch:.1}° distance {new_distance:.3}"
            ));
        }
    }
    Some(format!(
        "note: {source} was saved before Shading Lab followed the lab's camera and light \
         conventions; converted so that it shows the same view ({}). Save it again to \
         update the file, or add `version = {VERSION}` to read its numbers as they stand.",
        changes.join("; ")
    ))
}

/// The `model` a settings table names, if any (needed before the defaults can be made).
pub fn model_of(table: &Table) -> Option<PathBuf> {
    table
        .get("model")
        .and_then(Value::as_str)
        .map(PathBuf::from)
}

/// The model the last `--set model=PATH` names, if any (needed, like [`model_of`],
/// before the defaults can be made).
pub fn model_of_sets(assignments: &[String]) -> Option<PathBuf> {
    assignments.iter().rev().find_map(|assignment| {
        let (key, value) = assignment.split_once('=')?;
        (key.trim() == "model").then(|| match parse_value(value.trim()) {
            Value::String(path) => PathBuf::from(path),
            other => PathBuf::from(other.to_string()),
        })
    })
}

/// Lays `overrides` over `settings`. `source` names where they came from, for errors.
/// A value outside its range is clamped to it ([`Settings::clamp_all`]) silently: for
/// the lab's own files; [`merge_noting`] says so.
pub fn merge(settings: &Settings, overrides: &Table, source: &str) -> Result<Settings> {
    merge_noting(settings, overrides, source, &mut Vec::new())
}

/// [`merge`], with a warning in `warnings` for each value clamped to its range, naming
/// the key and `source`.
pub fn merge_noting(
    settings: &Settings,
    overrides: &Table,
    source: &str,
    warnings: &mut Vec<String>,
) -> Result<Settings> {
    let mut merged = Table::try_from(settings).context("settings to TOML")?;
    check_keys(&merged, overrides, "", source)?;
    let about_the_file = |key: &str| key == "version" || key == "figure";
    for (key, value) in overrides.iter().filter(|(key, _)| !about_the_file(key)) {
        merge_value(&mut merged, key, value.clone());
    }
    let text = toml::to_string(&merged).context("settings to TOML")?;
    let mut merged: Settings =
        toml::from_str(&text).map_err(|e: toml::de::Error| anyhow!("{source}: {}", e.message()))?;
    merged.model_radius = settings.model_radius;
    check_size(merged.size).map_err(|message| anyhow!("{source}: {message} (the `size` key)"))?;
    merged
        .check_finite()
        .map_err(|e| anyhow!("{source}: {e}"))?;
    let clamped = merged.clamp_all();
    warnings.extend(clamped.iter().map(|w| format!("warning: {source}: {w}")));
    merged.check().map_err(|e| anyhow!("{source}: {e}"))?;
    Ok(merged)
}

/// Every key must be one the settings have, with a value of the same kind, so a typo
/// is an error that names the key rather than a setting silently ignored.
fn check_keys(defaults: &Table, overrides: &Table, prefix: &str, source: &str) -> Result<()> {
    for (key, value) in overrides {
        let name = format!("{prefix}{key}");
        let Some(default) = defaults.get(key) else {
            let known: Vec<&str> = defaults.keys().map(String::as_str).collect();
            if prefix == "materials." {
                // `Material.001` split at its dot by an unquoted key: say how to quote it.
                let hint = match known.iter().find(|k| k.starts_with(&format!("{key}."))) {
                    Some(name) => format!(
                        "; a name with a dot is quoted: materials.{}",
                        crate::settings::quoted_key(name)
                    ),
                    None => String::new(),
                };
                bail!(
                    "{source}: the model has no material `{key}` (it has: {}){hint}",
                    known.join(", ")
                );
            }
            if ["model", "fragment_shader", "version", "figure"].contains(&key.as_str())
                && prefix.is_empty()
            {
                // Optional paths, the file's version and a figure's description
                // (lab_render::figures), absent from the defaults.
                continue;
            }
            bail!(
                "{source}: unknown setting `{name}` (known here: {})",
                known.join(", ")
            );
        };
        let numbers = match value {
            Value::Array(items) => items.iter().collect(),
            single => vec![single],
        };
        if numbers
            .iter()
            .any(|v| v.as_float().is_some_and(|f| !f.is_finite()))
        {
            bail!("{source}: `{name}` must be a finite number, not {value}");
        }
        match (default, value) {
            (Value::Table(d), Value::Table(o)) => check_keys(d, o, &format!("{name}."), source)?,
            (Value::Float(_), Value::Float(_) | Value::Integer(_)) => {}
            (Value::Array(d), Value::Array(o)) => {
                let whole = d.iter().all(|v| matches!(v, Value::Integer(_)));
                let fits = |v: &Value| match v {
                    Value::Integer(i) => !whole || *i >= 0,
                    Value::Float(_) => !whole,
                    _ => false,
                };
                if d.len() != o.len() || !o.iter().all(fits) {
                    let (kind, example) = match whole {
                        true => ("whole numbers", default.to_string()),
                        false => ("numbers", ["1", "0.5", "0"][..d.len().min(3)].join(", ")),
                    };
                    bail!(
                        "{source}: `{name}` takes {} {kind}, e.g. [{}], not {value}",
                        d.len(),
                        example.trim_matches(['[', ']'])
                    );
                }
            }
            (Value::Integer(_), o) if !matches!(o, Value::Integer(i) if *i >= 0) => {
                bail!("{source}: `{name}` takes a whole number, e.g. {default}, not {o}")
            }
            (d, o) if d.type_str() == o.type_str() => {}
            (d, o) => bail!("{source}: `{name}` takes {}, not {o}", describe(d)),
        }
    }
    Ok(())
}

fn describe(value: &Value) -> String {
    match value {
        Value::Array(items) => format!("{} numbers, e.g. {value}", items.len()),
        Value::Float(_) | Value::Integer(_) => format!("a number, e.g. {value}"),
        Value::String(_) => format!("a string, e.g. {value}"),
        other => format!("a {}", other.type_str()),
    }
}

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

/// Writes the settings as TOML.
/// Paths given relative to the working directory are written whole, since the file's
/// own are read from its folder ([`read`]); a bundled cube map stays a name.
pub fn save(settings: &Settings, path: &Path) -> Result<()> {
    let whole = |p: &Path| match p.is_relative() {
        true => std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf()),
        false => p.to_path_buf(),
    };
    let mut settings = settings.clone();
    settings.model = settings.model.as_deref().map(whole);
    settings.fragment_shader = settings.fragment_shader.as_deref().map(whole);
    let environment = Path::new(&settings.environment);
    if environment.exists() && environment.is_relative() {
        settings.environment = whole(environment).display().to_string();
    }
    // Not `to_string_pretty`: it puts each number of a colour on a line of its own.
    let text = toml::to_string(&settings).context("settings to TOML")?;
    let header = format!(
        "# Shading Lab settings: load with --settings FILE (any key may be left out).\n\
         version = {VERSION}\n"
    );
    files::write_atomic(path, format!("{header}{text}").as_bytes())
}

fn parse_value(text: &str) -> Value {
    // Parse as the right-hand side of a TOML line; a bare word becomes a string.
    match toml::from_str::<Table>(&format!("value = {text}")) {
        Ok(mut table) => table.remove("value").expect("parsed value"),
        Err(_) => Value::String(text.to_string()),
    }
}

fn merge_value(table: &mut Table, key: &str, value: Value) {
    match (table.get_mut(key), value) {
        (Some(Value::Table(existing)), Value::Table(overrides)) => {
            for (k, v) in overrides {
                merge_value(existing, &k, v);
            }
        }
        (existing, value) => {
            let value = match existing {
                Some(existing) => as_float_where(existing, value),
                None => value,
            };
            table.insert(key.to_string(), value);
        }
    }
}

/// `distance = 0` or `diffuse = [1, 0, 0]` mean floats where the setting is one.
fn as_float_where(existing: &Value, value: Value) -> Value {
    match (existing, value) {
        (Value::Float(_), Value::Integer(i)) => Value::Float(i as f64),
        (Value::Array(old), Value::Array(new)) if old.len() == new.len() => Value::Array(
            old.iter()
                .zip(new)
                .map(|(o, n)| as_float_where(o, n))
                .collect(),
        ),
        (_, value) => value,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::{Mat3, Vec3};

    const CENTRE: Vec3 = Vec3::new(0.3, 1.1, -0.2);

    /// A complete file as *Save settings* wrote it before version 2.
    fn old_save() -> Table {
        let text = "size = [960, 640]\nambient_colour_and_intensity = [0.1, 0.1, 0.1]\n\
                    environment = \"Sky\"\n[materials]\n\
                    [camera]\nyaw_deg = -25.0\npitch_deg = -35.0\ndistance = 5.4\n\
                    [light]\nyaw_deg = 25.0\nyaw_speed = 10.0\npitch_deg = -75.0\n\
                    pitch_speed = 0.0\ndistance = 3.0\ncolour_and_intensity = [0.9, 0.9, 0.6]\n";
        toml::from_str(text).unwrap()
    }

    /// Where version 1 put an orbit: glam's rotations, about the centre.
    fn old_orbit(yaw: f32, pitch: f32, distance: f32) -> Vec3 {
        CENTRE
            + Mat3::from_rotation_y(yaw.to_radians())
                * Mat3::from_rotation_x(pitch.to_radians())
                * Vec3::new(0.0, 0.0, distance)
    }

    #[test]
    fn an_old_save_is_converted_to_show_the_same_view() {
        let mut table = old_save();
        let note = upgrade(&mut table, CENTRE, "old.toml").expect("converted");
        assert!(
            note.contains("old.toml") && note.contains("version = 2"),
            "{note}"
        );
        let defaults = Settings::for_model(Vec3::ZERO, Vec3::ONE, &[]);
        let settings = merge(&defaults, &table, "old.toml").unwrap();
        let eye = settings.camera.position();
        assert!(
            (eye - old_orbit(-25.0, -35.0, 5.4)).length() < 1e-4,
            "{eye}"
        );
        let light = settings.light.position(CENTRE);
        assert!(
            (light - old_orbit(25.0, -75.0, 3.0)).length() < 1e-4,
            "{light}"
        );
        assert_eq!(settings.light.yaw_speed, -10.0);
    }

    #[test]
    fn files_of_this_version_and_hand_written_ones_are_read_as_they_stand() {
        let mut current = old_save();
        current.insert("version".into(), Value::Integer(VERSION));
        assert!(upgrade(&mut current, CENTRE, "new.toml").is_none());
        assert_eq!(current["camera"]["yaw_deg"].as_float(), Some(-25.0));
        let mut by_hand: Table = toml::from_str("[camera]\nyaw_deg = -25\n").unwrap();
        assert!(upgrade(&mut by_hand, CENTRE, "hand.toml").is_none());
        let mut marked_old: Table = toml::from_str("version = 1\n[light]\nyaw_deg = 25\n").unwrap();
        assert!(upgrade(&mut marked_old, CENTRE, "marked.toml").is_some());
        assert_eq!(marked_old["light"]["yaw_deg"].as_float(), Some(-25.0));
    }
}
