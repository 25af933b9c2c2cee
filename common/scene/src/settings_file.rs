//! Settings as a TOML file (`--settings`, the UI's Save and Screenshot buttons) and as
//! `--set KEY=VALUE` overrides. A file or override only needs the keys it changes: it
//! is laid over the defaults, and an unknown key is an error that names it.

use std::path::{Path, PathBuf};

use anyhow::{anyhow, bail, Context as _, Result};
use toml::{Table, Value};

use crate::files;
use crate::settings::{check_size, Settings};

mod keys;
mod set;
mod upgrade;

use keys::check_keys;
use set::parse_value;
pub use set::{set, set_noting};
pub use upgrade::upgrade;

/// The settings files' version. Version 1 (files with no `version`) was written before
/// the camera and light followed the lab's rotation conventions: its yaws show the
/// lab's view mirrored, and its camera orbited the model's centre, not the origin.
pub const VERSION: i64 = 2;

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
    merged.validate().map_err(|e| anyhow!("{source}: {e}"))?;
    Ok(merged)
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
