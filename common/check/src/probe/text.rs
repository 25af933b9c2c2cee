//! The probe's text: each quantity a line, `name = value`, in the shader's order.

use std::fmt::{self, Write as _};

use glam::DVec3;
use reference::pixel::Seen;
use reference::shading::Value;

use super::{seen_name, PixelProbe};

/// A scalar or vector the way the probe prints it (a clamped term: its clamped value).
pub fn format_value(value: &Value) -> String {
    match value {
        Value::Scalar(v) | Value::Clamped { value: v, .. } => format!("{v:.4}"),
        Value::Vector(v) | Value::Colour(v) => vector(*v),
    }
}

/// The dot product a clamp cut off, where `max(0.0, dot)` made a term 0 (or NaN stayed):
/// the raw value says why the term is 0 (the light behind the surface, or a vector the
/// wrong way round).
pub fn raw_of(value: &Value) -> Option<f64> {
    match value {
        Value::Clamped { value, raw } if raw != value => Some(*raw),
        _ => None,
    }
}

/// As [`format_value`], with the raw value beside a clamped one: `0.0000 (raw dot =
/// -0.4200)`.
pub fn format_with_raw(value: &Value) -> String {
    match raw_of(value) {
        Some(raw) => format!("{} (raw dot = {raw:.4})", format_value(value)),
        None => format_value(value),
    }
}

/// A vector as the probe prints it.
pub fn vector(v: DVec3) -> String {
    format!("({:.4}, {:.4}, {:.4})", v.x, v.y, v.z)
}

/// The reference's part of the probe's text: the pixel, its surface and the step's terms,
/// one `name = value` a line (the handout's table of one pixel quotes it).
pub fn reference_lines(r: &PixelProbe) -> String {
    let mut out = String::new();
    // Writing to a String cannot fail.
    let _ = write_reference(&mut out, r, false);
    out
}

/// [`reference_lines`] as `--probe` prints them (and the check's report quotes them):
/// after a term that a clamp made 0, a line `NAME (raw dot) = V` with the dot product
/// before the clamp, which says why.
pub fn probe_lines(r: &PixelProbe) -> String {
    let mut out = String::new();
    let _ = write_reference(&mut out, r, true);
    out
}

fn write_reference(out: &mut String, r: &PixelProbe, raw_lines: bool) -> fmt::Result {
    writeln!(out, "pixel = ({}, {})", r.x, r.y)?;
    match &r.seen {
        Seen::Nothing => {
            writeln!(out, "material = none")?;
            write_others(out, r)?;
        }
        Seen::LightMarker => {
            writeln!(out, "material = light marker")?;
            write_others(out, r)?;
        }
        Seen::Surface(s) => {
            writeln!(out, "material = {}", s.material)?;
            write_others(out, r)?;
            for note in &s.notes {
                writeln!(out, "note = {note}")?;
            }
            let n = s.input.view_space_normal;
            writeln!(out, "v2f_viewSpaceNormal = {}", vector(n))?;
            writeln!(out, "length(v2f_viewSpaceNormal) = {:.4}", n.length())?;
            writeln!(
                out,
                "v2f_viewSpacePosition = {}",
                vector(s.input.view_space_position)
            )?;
            let uv = s.input.tex_coord;
            writeln!(out, "v2f_texCoord = ({:.4}, {:.4})", uv.x, uv.y)?;
            for (name, value) in &s.terms {
                writeln!(out, "{name} = {}", format_value(value))?;
                // A line of its own, so that the term's line reads as it always did.
                if let Some(raw) = raw_of(value).filter(|_| raw_lines) {
                    writeln!(out, "{name} (raw dot) = {raw:.4}")?;
                }
            }
            let c = s.colour;
            writeln!(
                out,
                "fragmentColor = ({:.4}, {:.4}, {:.4}, {:.4})",
                c.x, c.y, c.z, s.alpha
            )?;
        }
    }
    Ok(())
}

/// What else may show at the pixel, if anything.
fn write_others(out: &mut String, r: &PixelProbe) -> fmt::Result {
    if r.others.is_empty() {
        return Ok(());
    }
    let names: Vec<String> = r.others.iter().map(seen_name).collect();
    writeln!(
        out,
        "edge = {} may show here instead: the pixel's centre is within 1/128 pixel of an \
         edge, and which side the GPU draws is up to its f32 arithmetic (or, exactly on the \
         edge, its driver)",
        names.join(", ")
    )
}
