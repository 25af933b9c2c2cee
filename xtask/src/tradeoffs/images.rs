//! Frames as 8-bit sRGB code values and the error between two of them.
//!
//! Every error in the report is in 8-bit sRGB codes (0 to 255), the unit a student
//! sees on screen. A linear float frame (GPU RGBA32F or the f64 reference) becomes
//! codes by the exact sRGB encode, clamped to [0, 1] as a display buffer clamps, and
//! not rounded, so that sub-code differences still show; a frame read back from an
//! 8-bit target is its integer codes.

use xtask::tradeoffs_math::linear_to_srgb;

#[derive(Clone)]
pub struct CodeImage {
    pub width: u32,
    pub height: u32,
    pub codes: Vec<[f64; 3]>,
}

impl CodeImage {
    pub fn from_linear(width: u32, height: u32, linear: &[[f64; 3]]) -> CodeImage {
        let codes = linear
            .iter()
            .map(|p| p.map(|c| 255.0 * linear_to_srgb(c)))
            .collect();
        CodeImage {
            width,
            height,
            codes,
        }
    }

    pub fn from_linear_f32(width: u32, height: u32, linear: &[[f32; 3]]) -> CodeImage {
        let wide: Vec<[f64; 3]> = linear.iter().map(|p| p.map(f64::from)).collect();
        CodeImage::from_linear(width, height, &wide)
    }

    pub fn from_bytes(width: u32, height: u32, bytes: &[[u8; 3]]) -> CodeImage {
        let codes = bytes.iter().map(|p| p.map(f64::from)).collect();
        CodeImage {
            width,
            height,
            codes,
        }
    }

    /// Pixels that show the model (or the light marker): not exactly the clear colour,
    /// which a shaded surface never is.
    pub fn showing_model(&self) -> Vec<bool> {
        let clear = common::settings::CLEAR_COLOUR.to_array();
        let clear = clear.map(|c| 255.0 * linear_to_srgb(c as f64));
        self.codes.iter().map(|c| *c != clear).collect()
    }

    /// The codes an ideal 8-bit target stores: each value rounded to the nearest code.
    pub fn rounded(&self) -> CodeImage {
        CodeImage {
            codes: self.codes.iter().map(|p| p.map(f64::round)).collect(),
            ..*self
        }
    }
}

/// Averages `factor`×`factor` blocks of a linear frame: the box filter of supersampling.
pub fn box_downsample(width: u32, linear: &[[f32; 3]], factor: u32) -> Vec<[f64; 3]> {
    let height = linear.len() as u32 / width;
    let (w, h) = (width / factor, height / factor);
    let mut out = vec![[0.0f64; 3]; (w * h) as usize];
    for y in 0..height {
        for x in 0..width {
            let p = linear[(y * width + x) as usize];
            let o = &mut out[((y / factor) * w + x / factor) as usize];
            for c in 0..3 {
                o[c] += p[c] as f64;
            }
        }
    }
    let samples = (factor * factor) as f64;
    for p in &mut out {
        *p = p.map(|c| c / samples);
    }
    out
}

/// How far one frame is from another on a set of pixels, in codes.
#[derive(Clone, Copy, Debug, Default)]
pub struct ImageError {
    pub pixels: usize,
    /// Mean absolute difference over the pixels' channels.
    pub mean: f64,
    /// The largest channel difference.
    pub max: f64,
    /// 99% of the pixels have no channel further off than this.
    pub p99: f64,
    /// Peak signal-to-noise ratio, dB (infinite when the frames are equal).
    pub psnr: f64,
    /// Share of the pixels with a channel more than one code off.
    pub over_one_code: f64,
}

impl ImageError {
    /// Compares `image` with `reference` where `mask` is true (everywhere without one).
    /// Pixels where the reference is not a number are skipped.
    pub fn between(image: &CodeImage, reference: &CodeImage, mask: Option<&[bool]>) -> ImageError {
        assert_eq!(
            (image.width, image.height),
            (reference.width, reference.height)
        );
        let mut pixel_max = Vec::with_capacity(image.codes.len());
        let (mut sum, mut squares, mut max, mut over_one) = (0.0, 0.0, 0.0f64, 0usize);
        for (i, (a, b)) in image.codes.iter().zip(&reference.codes).enumerate() {
            if mask.is_some_and(|m| !m[i]) || b.iter().any(|c| !c.is_finite()) {
                continue;
            }
            let mut worst = 0.0f64;
            for c in 0..3 {
                let d = (a[c] - b[c]).abs();
                let d = if d.is_nan() { 255.0 } else { d };
                sum += d;
                squares += d * d;
                worst = worst.max(d);
            }
            max = max.max(worst);
            if worst > 1.0 {
                over_one += 1;
            }
            pixel_max.push(worst);
        }
        let pixels = pixel_max.len();
        if pixels == 0 {
            return ImageError::default();
        }
        pixel_max.sort_by(f64::total_cmp);
        let p99 = pixel_max[((0.99 * pixels as f64).ceil() as usize).clamp(1, pixels) - 1];
        let mse = squares / (3 * pixels) as f64;
        ImageError {
            pixels,
            mean: sum / (3 * pixels) as f64,
            max,
            p99,
            psnr: 10.0 * (255.0 * 255.0 / mse).log10(),
            over_one_code: over_one as f64 / pixels as f64,
        }
    }
}
