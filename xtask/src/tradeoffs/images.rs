//! Frames as 8-bit sRGB code values and the error between two of them.
//!
//! Every error in the report is in 8-bit sRGB codes (0 to 255), the unit a student
//! sees on screen. A linear float frame (GPU RGBA32F or the f64 reference) becomes
//! codes by the exact sRGB encode, clamped to [0, 1] as a display buffer clamps, and
//! not rounded, so that sub-code differences still show; a frame read back from an
//! 8-bit target is its integer codes.

use xtask::tradeoffs_math::linear_to_srgb;

/// A frame's sRGB codes (as floats), row by row.
#[derive(Clone)]
pub struct CodeImage {
    pub codes: Vec<[f64; 3]>,
}

impl CodeImage {
    pub fn from_linear(width: u32, height: u32, linear: &[[f64; 3]]) -> CodeImage {
        let codes: Vec<_> = linear
            .iter()
            .map(|p| p.map(|c| 255.0 * linear_to_srgb(c)))
            .collect();
        debug_assert_eq!(codes.len(), (width * height) as usize, "a pixel each");
        CodeImage { codes }
    }

    pub fn from_linear_f32(width: u32, height: u32, linear: &[[f32; 3]]) -> CodeImage {
        let wide: Vec<[f64; 3]> = linear.iter().map(|p| p.map(f64::from)).collect();
        CodeImage::from_linear(width, height, &wide)
    }

    pub fn from_bytes(width: u32, height: u32, bytes: &[[u8; 3]]) -> CodeImage {
        let codes: Vec<_> = bytes.iter().map(|p| p.map(f64::from)).collect();
        debug_assert_eq!(codes.len(), (width * height) as usize, "a pixel each");
        CodeImage { codes }
    }

    /// Pixels that show the model (or the light marker): not exactly the clear colour,
    /// which a shaded surface never is.
    pub fn showing_model(&self) -> Vec<bool> {
        let clear = lab_scene::settings::CLEAR_COLOUR.to_array();
        let clear = clear.map(|c| 255.0 * linear_to_srgb(c as f64));
        self.codes.iter().map(|c| *c != clear).collect()
    }

    /// The codes an ideal 8-bit target stores: each value rounded to the nearest code.
    pub fn rounded(&self) -> CodeImage {
        CodeImage {
            codes: self.codes.iter().map(|p| p.map(f64::round)).collect(),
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

/// The error measure: the trade module's, so that the report's numbers are the window's.
pub use lab_check::trade::error::ImageError;

/// An image's codes as the slice [`ImageError::between`] compares.
impl std::ops::Deref for CodeImage {
    type Target = [[f64; 3]];
    fn deref(&self) -> &[[f64; 3]] {
        &self.codes
    }
}
