//! GPU frame against reference frame: per-pixel errors on the interior pixels, the
//! excluded edge pixels counted, and a summary a test can assert on and print.

use std::fmt;

use glam::DVec3;

use super::image::ReferenceImage;
use super::sampling::{linear_to_srgb, srgb_to_linear};
use crate::FloatImage;

/// A pixel passes when every channel is within `absolute + relative × |reference|`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tolerance {
    pub absolute: f64,
    pub relative: f64,
}

impl Tolerance {
    pub fn allowed(&self, reference: f64) -> f64 {
        self.absolute + self.relative * reference.abs()
    }
}

/// The tolerances of a comparison: for pixels computed without a mipmapped texture
/// lookup, and beyond the range of values GL's level-of-detail freedom allows for
/// pixels whose value depends on one.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tolerances {
    pub plain: Tolerance,
    pub filtered: Tolerance,
}

#[derive(Clone, Debug, Default)]
pub struct ErrorStats {
    pub pixels: usize,
    pub sum: f64,
    pub max: f64,
}

impl ErrorStats {
    fn add(&mut self, error: f64) {
        self.pixels += 1;
        self.sum += error;
        self.max = self.max.max(error);
    }

    pub fn mean(&self) -> f64 {
        self.sum / self.pixels.max(1) as f64
    }
}

/// How a GPU frame compares with the reference.
#[derive(Clone, Debug, Default)]
pub struct Comparison {
    pub label: String,
    /// Errors (the largest channel difference from the value at GL's exact level of
    /// detail) of interior model pixels, without and with a mipmapped lookup.
    pub plain: ErrorStats,
    pub filtered: ErrorStats,
    /// Widths (largest channel) of the ranges filtered pixels may lie in.
    pub range_width: ErrorStats,
    /// Interior background pixels, which must be the clear colour.
    pub background: usize,
    /// Pixels near silhouettes, creases and depth steps: not compared.
    pub excluded: usize,
    /// Interior pixels the GPU covered and the reference did not, or the other way.
    pub coverage_mismatches: usize,
    /// Interior pixels where the reference formula is undefined (NaN).
    pub undefined_reference: usize,
    /// Interior pixels beyond the tolerance, and the first few of them.
    pub failing: usize,
    pub examples: Vec<String>,
    /// The largest error as a share of the allowed error (≤ 1 passes).
    pub worst_share_of_tolerance: f64,
}

impl Comparison {
    pub fn passed(&self) -> bool {
        self.failing == 0 && self.coverage_mismatches == 0 && self.undefined_reference == 0
    }
}

impl fmt::Display for Comparison {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        write!(
            f,
            "{:<22} plain {:>5} px mean {:.2e} max {:.2e} | filtered {:>5} px mean {:.2e} max {:.2e} | \
             range width mean {:.1e} | worst {:.0}% of tolerance | {} edge px excluded, {} failing",
            self.label,
            self.plain.pixels,
            self.plain.mean(),
            self.plain.max,
            self.filtered.pixels,
            self.filtered.mean(),
            self.filtered.max,
            self.range_width.mean(),
            100.0 * self.worst_share_of_tolerance,
            self.excluded,
            self.failing,
        )
    }
}

/// The GPU's value of a pixel, linear, and whether it shows the model (not the clear colour).
pub trait GpuFrame {
    fn width(&self) -> u32;
    fn linear(&self, i: usize) -> DVec3;
    fn covered(&self, i: usize) -> bool;
    /// How far a GPU channel value is outside the reference's range [low, high], and
    /// how far it may be.
    fn channel_error(&self, gpu: f64, low: f64, high: f64, tolerance: &Tolerance) -> (f64, f64);
    /// What the frame can store of a reference value (a UNORM target clamps).
    fn representable(&self, value: DVec3) -> DVec3 {
        value
    }
}

fn outside(value: f64, low: f64, high: f64) -> f64 {
    if value.is_nan() {
        f64::INFINITY
    } else {
        (low - value).max(value - high).max(0.0)
    }
}

impl GpuFrame for FloatImage {
    fn width(&self) -> u32 {
        self.width
    }

    fn linear(&self, i: usize) -> DVec3 {
        let [r, g, b, _] = self.pixels[i];
        DVec3::new(r as f64, g as f64, b as f64)
    }

    fn covered(&self, i: usize) -> bool {
        let [r, g, b, _] = self.pixels[i];
        glam::Vec3::new(r, g, b) != super::input::CLEAR_COLOUR
    }

    fn channel_error(&self, gpu: f64, low: f64, high: f64, tolerance: &Tolerance) -> (f64, f64) {
        let allowed = tolerance.allowed(low.abs().max(high.abs()));
        (outside(gpu, low, high), allowed)
    }
}

/// An SRGB8 frame: the GPU clamps to [0, 1], encodes and rounds to 8 bits, so the
/// error is measured in linear units after decoding, and one 8-bit step of the sRGB
/// curve at the reference value is added to the error allowed: GL does not require an
/// exactly rounded encode (llvmpipe's is up to about 0.6 codes off).
pub struct SrgbFrame<'a>(pub &'a image::RgbImage);

impl GpuFrame for SrgbFrame<'_> {
    fn width(&self) -> u32 {
        self.0.width()
    }

    fn linear(&self, i: usize) -> DVec3 {
        let p = self.0.as_raw();
        DVec3::new(
            srgb_to_linear(p[3 * i]),
            srgb_to_linear(p[3 * i + 1]),
            srgb_to_linear(p[3 * i + 2]),
        )
    }

    fn covered(&self, i: usize) -> bool {
        let p = &self.0.as_raw()[3 * i..3 * i + 3];
        let clear = super::input::CLEAR_COLOUR.as_dvec3();
        let codes = clear.to_array().map(super::sampling::srgb_code);
        p != codes
    }

    fn representable(&self, value: DVec3) -> DVec3 {
        value.clamp(DVec3::ZERO, DVec3::ONE)
    }

    fn channel_error(&self, gpu: f64, low: f64, high: f64, tolerance: &Tolerance) -> (f64, f64) {
        let (low, high) = (low.clamp(0.0, 1.0), high.clamp(0.0, 1.0));
        let nearest = gpu.clamp(low, high);
        let encoded = linear_to_srgb(nearest);
        let step = |d: f64| (srgb_inverse((encoded + d).clamp(0.0, 1.0)) - nearest).abs();
        let one_step = step(1.0 / 255.0).max(step(-1.0 / 255.0));
        let allowed = tolerance.allowed(high) + one_step;
        (outside(gpu, low, high), allowed)
    }
}

/// The sRGB decode of a real value in [0, 1].
fn srgb_inverse(c: f64) -> f64 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// Compares the interior pixels of a GPU frame with the reference frame.
pub fn compare(
    label: &str,
    gpu: &dyn GpuFrame,
    reference: &ReferenceImage,
    interior: &[bool],
    tolerances: &Tolerances,
) -> Comparison {
    assert_eq!(gpu.width(), reference.width, "frames differ in size");
    let mut c = Comparison {
        label: label.to_string(),
        ..Comparison::default()
    };
    for (i, pixel) in reference.pixels.iter().enumerate() {
        if !interior[i] {
            c.excluded += 1;
            continue;
        }
        if gpu.covered(i) != pixel.is_some() {
            c.coverage_mismatches += 1;
            continue;
        }
        let (want, range, tolerance, stats) = match pixel {
            None => {
                c.background += 1;
                let clear = reference.colour(i);
                (clear, [clear; 2], &tolerances.plain, None)
            }
            Some(p) if !p.colour.is_finite() => {
                c.undefined_reference += 1;
                continue;
            }
            Some(p) if p.filtered => (
                p.colour,
                p.range,
                &tolerances.filtered,
                Some(&mut c.filtered),
            ),
            Some(p) => (p.colour, p.range, &tolerances.plain, Some(&mut c.plain)),
        };
        let got = gpu.linear(i);
        let mut share = 0.0f64;
        for k in 0..3 {
            let (e, allowed) = gpu.channel_error(got[k], range[0][k], range[1][k], tolerance);
            share = share.max(e / allowed);
        }
        if pixel.is_some_and(|p| p.filtered) {
            c.range_width.add((range[1] - range[0]).max_element());
        }
        if let Some(stats) = stats {
            let error = (got - gpu.representable(want)).abs().max_element();
            stats.add(if error.is_nan() { f64::INFINITY } else { error });
        }
        c.worst_share_of_tolerance = c.worst_share_of_tolerance.max(share);
        if share > 1.0 {
            c.failing += 1;
            if c.examples.len() < 5 {
                let (x, y) = (i as u32 % reference.width, i as u32 / reference.width);
                c.examples.push(format!(
                    "({x}, {y}): GPU {got:.5}, reference {want:.5} in [{:.5}, {:.5}]",
                    range[0], range[1]
                ));
            }
        }
    }
    c
}
