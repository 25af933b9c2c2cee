//! The sRGB transfer function both ways, and the 8-bit codes an SRGB8 texture or target
//! stores, with tables for the mip chains' texel loops.

/// An sRGB-encoded 8-bit code to linear: the exact sRGB transfer function.
pub fn srgb_to_linear(code: u8) -> f64 {
    let c = code as f64 / 255.0;
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// Linear to sRGB-encoded, in [0, 1] (the input is clamped, as a UNORM target does).
pub fn linear_to_srgb(value: f64) -> f64 {
    let v = value.clamp(0.0, 1.0);
    if v <= 0.0031308 {
        v * 12.92
    } else {
        1.055 * v.powf(1.0 / 2.4) - 0.055
    }
}

/// The 8-bit code an sRGB target stores for a linear value.
pub fn srgb_code(value: f64) -> u8 {
    (linear_to_srgb(value) * 255.0).round() as u8
}

/// The linear value of each 8-bit sRGB code.
pub(crate) fn decoded() -> &'static [f64; 256] {
    static TABLE: std::sync::OnceLock<[f64; 256]> = std::sync::OnceLock::new();
    TABLE.get_or_init(|| std::array::from_fn(|code| srgb_to_linear(code as u8)))
}

/// The linear values at which [`srgb_code`] steps from code c − 1 to c (index c).
fn code_steps() -> &'static [f64; 256] {
    static TABLE: std::sync::OnceLock<[f64; 256]> = std::sync::OnceLock::new();
    TABLE.get_or_init(|| {
        std::array::from_fn(|code| {
            let c = (code as f64 - 0.5) / 255.0;
            if code == 0 {
                f64::NEG_INFINITY
            } else if c <= 0.04045 {
                c / 12.92
            } else {
                ((c + 0.055) / 1.055).powf(2.4)
            }
        })
    })
}

/// [`srgb_code`] by table: the same code, with the exact formula near a step.
pub(crate) fn srgb_code_fast(value: f64) -> u8 {
    let steps = code_steps();
    let code = steps
        .partition_point(|&step| step <= value)
        .saturating_sub(1);
    let near = |c: usize| steps.get(c).is_some_and(|s| (value - s).abs() < 1e-9);
    if near(code) || near(code + 1) || !value.is_finite() {
        srgb_code(value)
    } else {
        code as u8
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_encode_is_the_formula() {
        let steps = code_steps();
        let mut values: Vec<f64> = (0..=1_000_000).map(|k| k as f64 / 1e6).collect();
        for &step in &steps[1..] {
            values.extend([
                step,
                step.next_up(),
                step.next_down(),
                step + 1e-9,
                step - 1e-9,
            ]);
        }
        values.extend([-1.0, 2.0, f64::NAN, f64::INFINITY]);
        for v in values {
            assert_eq!(srgb_code_fast(v), srgb_code(v), "{v}");
        }
    }
}
