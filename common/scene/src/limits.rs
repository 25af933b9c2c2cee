//! The one rule for a setting's value, whichever way it arrives (the panel, a flag,
//! `--set`, a settings file, an MTL file): the range the panel offers. A value outside
//! it is brought to the nearest end, and the warning says so, naming the key. A leaf
//! module: the loaders and the settings both use it, and it uses neither.

use std::ops::RangeInclusive;

use toml::Value;

/// The largest distance or value a setting may have: beyond it the frame's arithmetic
/// overflows to infinity and draws nothing.
pub const LARGEST_VALUE: f32 = 1e15;

/// The highest specular exponent, as the panel's slider.
pub const MAX_SPECULAR_EXPONENT: f32 = 2000.0;
/// The camera's nearest distance to the origin (for a model smaller than that, its own
/// size: `Settings::range`, which the panel, the wheel and right-drag keep to).
pub const NEAREST_CAMERA: f32 = 1.0;
/// The fastest the light's animation turns, degrees per second, as the panel's sliders.
pub const FASTEST_LIGHT: f32 = 360.0;

/// The range of a setting by its key (`camera.pitch_deg`, `materials.NAME.alpha`,
/// `light.colour_and_intensity` for each of its components). A key that is not a
/// number setting gets the widest range a frame can draw.
pub fn range_of(key: &str) -> RangeInclusive<f32> {
    let any = -LARGEST_VALUE..=LARGEST_VALUE;
    let positive = 0.0..=LARGEST_VALUE;
    if let Some(material) = key.strip_prefix("materials.") {
        // A material's name may hold dots: the field is what follows the last one.
        return match material.rsplit('.').next() {
            Some("alpha") => 0.0..=1.0,
            Some("specular_exponent") => 0.0..=MAX_SPECULAR_EXPONENT,
            Some("diffuse" | "specular" | "emissive" | "ambient") => positive,
            _ => any,
        };
    }
    match key {
        "camera.pitch_deg" => -89.0..=89.0,
        "camera.distance" => NEAREST_CAMERA..=LARGEST_VALUE,
        "light.yaw_speed" | "light.pitch_speed" => -FASTEST_LIGHT..=FASTEST_LIGHT,
        "light.distance" | "light.colour_and_intensity" | "ambient_colour_and_intensity" => {
            positive
        }
        _ => any,
    }
}

/// A value brought into its setting's range.
#[derive(Clone, Debug, PartialEq)]
pub struct Clamped {
    pub value: f32,
    /// Set when the value was outside the range: what it was and what it became, with
    /// the key, e.g. "`camera.pitch_deg` = 100 is outside -89 to 89: clamped to 89".
    pub warning: Option<String>,
}

/// `value` within `range`, with a warning naming `key` when it was not. A value that
/// is not a number (NaN) is left as it is: `Settings::validate` refuses it.
pub fn clamp_to(key: &str, value: f32, range: RangeInclusive<f32>) -> Clamped {
    if value.is_nan() || range.contains(&value) {
        return Clamped {
            value,
            warning: None,
        };
    }
    let clamped = value.clamp(*range.start(), *range.end());
    Clamped {
        value: clamped,
        warning: Some(format!(
            "`{key}` = {value} is outside {} to {}: clamped to {clamped}",
            range.start(),
            range.end()
        )),
    }
}

/// [`clamp_to`] the range of the key ([`range_of`]).
pub fn clamp(key: &str, value: f32) -> Clamped {
    clamp_to(key, value, range_of(key))
}

/// A key as TOML writes it: bare when it can be, else quoted (`"Material.001"`).
pub fn quoted_key(name: &str) -> String {
    let bare = |c: char| c.is_ascii_alphanumeric() || c == '_' || c == '-';
    if !name.is_empty() && name.chars().all(bare) {
        name.to_string()
    } else {
        Value::String(name.to_string()).to_string()
    }
}
