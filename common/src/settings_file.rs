//! Settings as a TOML file (`--settings`, the UI's Save and Screenshot buttons) and as
//! `--set KEY=VALUE` overrides. A file or override only needs the keys it changes: it
//! is laid over the defaults, and an unknown key is an error that names it.

use std::path::{Path, PathBuf};

use anyhow::{anyhow, bail, Context as _, Result};
use toml::{Table, Value};

use crate::settings::{check_size, Settings};

/// Reads a settings file; relative paths in it are taken from the file's folder.
pub fn read(path: &Path) -> Result<Table> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("cannot read settings {}: check the path", path.display()))?;
    let mut table: Table =
        toml::from_str(&text).map_err(|e| anyhow!("settings {}: {e}", path.display()))?;
    let folder = path.parent().unwrap_or(Path::new("."));
    for key in ["model", "fragment_shader"] {
        if let Some(Value::String(file)) = table.get_mut(key) {
            *file = folder.join(&*file).display().to_string();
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

/// Lays `overrides` over `settings`. `source` names where they came from, for errors.
pub fn merge(settings: &Settings, overrides: &Table, source: &str) -> Result<Settings> {
    let mut merged = Table::try_from(settings).context("settings to TOML")?;
    check_keys(&merged, overrides, "", source)?;
    for (key, value) in overrides {
        merge_value(&mut merged, key, value.clone());
    }
    let text = toml::to_string(&merged).context("settings to TOML")?;
    let merged: Settings =
        toml::from_str(&text).map_err(|e: toml::de::Error| anyhow!("{source}: {}", e.message()))?;
    check_size(merged.size).map_err(|message| anyhow!("{source}: {message}"))?;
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
                bail!(
                    "{source}: the model has no material `{key}` (it has: {})",
                    known.join(", ")
                );
            }
            if ["model", "fragment_shader"].contains(&key.as_str()) && prefix.is_empty() {
                continue; // optional paths, absent from the defaults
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
            (Value::Array(d), Value::Array(o)) if d.len() == o.len() => {
                if o.iter()
                    .any(|v| !matches!(v, Value::Float(_) | Value::Integer(_)))
                {
                    bail!("{source}: `{name}` takes {} numbers, not {value}", d.len());
                }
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
/// or `light.distance=0`. The value is TOML (`0`, `[1, 0, 0]`, `"Sky"`); a bare word is
/// taken as a string.
pub fn set(settings: &Settings, assignment: &str) -> Result<Settings> {
    let source = format!("--set {assignment}");
    let (key, value) = assignment
        .split_once('=')
        .ok_or_else(|| anyhow!("{source}: write KEY=VALUE, e.g. light.distance=0"))?;
    let value = parse_value(value.trim());
    let mut path: Vec<&str> = key.trim().split('.').collect();
    // Singular `material.` reads better on the command line; the file says `materials`.
    if path.first() == Some(&"material") {
        path[0] = "materials";
    }
    let mut table = Table::new();
    let mut current = &mut table;
    for (i, part) in path.iter().enumerate() {
        if part.is_empty() {
            bail!("{source}: empty name in key `{key}`");
        }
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
    merge(settings, &table, &source)
}

/// Writes the settings as TOML.
pub fn save(settings: &Settings, path: &Path) -> Result<()> {
    let text = toml::to_string_pretty(settings).context("settings to TOML")?;
    let header = "# Shading Lab settings: load with --settings FILE (any key may be left out).\n";
    std::fs::write(path, format!("{header}{text}"))
        .with_context(|| format!("cannot write settings {}", path.display()))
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
