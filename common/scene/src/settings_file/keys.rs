//! Checking a file's or a `--set`'s keys against the settings', so that a typo is an
//! error that names the key.

use anyhow::{bail, Result};
use toml::{Table, Value};

/// Every key must be one the settings have, with a value of the same kind, so a typo
/// is an error that names the key rather than a setting silently ignored.
pub(super) fn check_keys(
    defaults: &Table,
    overrides: &Table,
    prefix: &str,
    source: &str,
) -> Result<()> {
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
