//! How far a frame is from the reference, in 8-bit sRGB codes (0 to 255), the unit a
//! student sees on screen: mean, p99, max and PSNR, and the heat map of it.

use std::fmt;

/// A frame as sRGB codes per channel: integer codes read from an 8-bit target, or
/// exact (unrounded) codes of a linear frame.
#[derive(Clone, Debug)]
pub struct Codes {
    pub width: u32,
    pub height: u32,
    pub codes: Vec<[f64; 3]>,
}

/// A frame's codes as the slice [`ImageError::between`] compares.
impl std::ops::Deref for Codes {
    type Target = [[f64; 3]];
    fn deref(&self) -> &[[f64; 3]] {
        &self.codes
    }
}

impl Codes {
    pub fn from_bytes(width: u32, height: u32, bytes: &[u8]) -> Codes {
        let codes = (bytes.chunks_exact(3))
            .map(|p| [p[0], p[1], p[2]].map(f64::from))
            .collect();
        Codes {
            width,
            height,
            codes,
        }
    }

    /// A linear frame's codes, encoded exactly and rounded, as an ideal 8-bit target
    /// stores them.
    pub fn from_linear_rounded(width: u32, height: u32, linear: &[[f64; 3]]) -> Codes {
        let encode = |c: f64| (255.0 * reference::srgb::linear_to_srgb(c)).round();
        Codes {
            width,
            height,
            codes: linear.iter().map(|p| p.map(encode)).collect(),
        }
    }

    /// The largest channel difference at each pixel (255 where one is not a number).
    pub fn difference(&self, other: &Codes) -> Vec<f32> {
        (self.codes.iter().zip(&other.codes))
            .map(|(a, b)| {
                (0..3)
                    .map(|c| (a[c] - b[c]).abs())
                    .map(|d| if d.is_nan() { 255.0 } else { d })
                    .fold(0.0f64, f64::max) as f32
            })
            .collect()
    }
}

/// The error of a frame against the reference over a set of pixels, in codes.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ImageError {
    pub pixels: usize,
    /// Mean absolute difference over the pixels' channels.
    pub mean: f64,
    /// 99% of the pixels have no channel further off than this.
    pub p99: f64,
    /// The largest channel difference.
    pub max: f64,
    /// Peak signal-to-noise ratio, dB (infinite when the frames are equal).
    pub psnr: f64,
    /// Share of the pixels with a channel more than one code off.
    pub over_one_code: f64,
}

impl ImageError {
    /// Compares `image` with `reference`, pixel by pixel in codes, where `mask` is true
    /// (everywhere without one). The window's trade, `--stats` and the tradeoffs report
    /// all measure with this.
    pub fn between(
        image: &[[f64; 3]],
        reference: &[[f64; 3]],
        mask: Option<&[bool]>,
    ) -> ImageError {
        debug_assert_eq!(image.len(), reference.len(), "frames of one size");
        let mut worst_of_pixels = Vec::with_capacity(image.len());
        let (mut sum, mut squares, mut max) = (0.0, 0.0, 0.0f64);
        for (i, (a, b)) in image.iter().zip(reference).enumerate() {
            // Where the reference is undefined (NaN), nothing can be compared.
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
            worst_of_pixels.push(worst);
        }
        let pixels = worst_of_pixels.len();
        if pixels == 0 {
            return ImageError::default();
        }
        worst_of_pixels.sort_by(f64::total_cmp);
        let p99 = worst_of_pixels[((0.99 * pixels as f64).ceil() as usize).clamp(1, pixels) - 1];
        let mse = squares / (3 * pixels) as f64;
        let over_one = worst_of_pixels.iter().filter(|&&w| w > 1.0).count();
        ImageError {
            pixels,
            mean: sum / (3 * pixels) as f64,
            p99,
            max,
            psnr: 10.0 * (255.0 * 255.0 / mse).log10(),
            over_one_code: over_one as f64 / pixels as f64,
        }
    }
}

impl fmt::Display for ImageError {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        let psnr = if self.psnr.is_finite() {
            format!("{:.1} dB", self.psnr)
        } else {
            "infinite (equal)".into()
        };
        write!(
            f,
            "mean {:.2}, p99 {:.2}, max {:.2} codes, PSNR {psnr} ({} pixels)",
            self.mean, self.p99, self.max, self.pixels
        )
    }
}

/// A heat map's colour for an error of `codes`: dark blue (none) through to yellow at
/// `scale` codes and above, ordered in lightness so that it reads in grey too.
pub fn heat_colour(codes: f32, scale: f32) -> [u8; 3] {
    let t = (codes / scale.max(f32::MIN_POSITIVE)).clamp(0.0, 1.0);
    // A few stops of a viridis-like ramp, linearly interpolated.
    const STOPS: [[f32; 3]; 5] = [
        [68.0, 1.0, 84.0],
        [59.0, 82.0, 139.0],
        [33.0, 145.0, 140.0],
        [94.0, 201.0, 98.0],
        [253.0, 231.0, 37.0],
    ];
    let x = t * (STOPS.len() - 1) as f32;
    let i = (x.floor() as usize).min(STOPS.len() - 2);
    let f = x - i as f32;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    [0, 1, 2].map(|c| (a[c] + (b[c] - a[c]) * f).round() as u8)
}
