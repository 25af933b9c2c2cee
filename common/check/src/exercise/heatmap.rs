//! "What changed on screen": the difference between two frames as an amplified heat map,
//! for the handout's figures and the exercise check.

/// Differences are multiplied by this before they are coloured, so that a change of
/// `FULL_SCALE_CODES` or more is white.
pub const GAIN: u32 = 4;
pub const FULL_SCALE_CODES: u32 = 255 / GAIN;

/// The scale in words, for captions.
pub fn scale() -> String {
    format!(
        "the largest channel difference per pixel, amplified {GAIN}×: black is no change, \
         then red, yellow, and white at {FULL_SCALE_CODES} or more of 255 codes"
    )
}

/// Per pixel, the largest channel difference of `a` and `b`, amplified and coloured
/// black → red → yellow → white.
pub fn heat_map(a: &image::RgbImage, b: &image::RgbImage) -> image::RgbImage {
    image::RgbImage::from_fn(a.width(), a.height(), |x, y| {
        let (p, q) = (a.get_pixel(x, y), b.get_pixel(x, y));
        let difference = (0..3)
            .map(|c| p[c].abs_diff(q[c]) as u32)
            .max()
            .unwrap_or(0);
        let t = (difference * GAIN).min(255) * 3; // 0 ..= 765: three ramps
        let ramp = |start: u32| t.saturating_sub(start).min(255) as u8;
        image::Rgb([ramp(0), ramp(255), ramp(510)])
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn no_change_is_black_and_a_full_scale_change_is_white() {
        let a = image::RgbImage::from_pixel(2, 1, image::Rgb([10, 20, 30]));
        let mut b = a.clone();
        b.put_pixel(1, 0, image::Rgb([10, 20 + FULL_SCALE_CODES as u8 + 1, 30]));
        let map = heat_map(&a, &b);
        assert_eq!(map.get_pixel(0, 0).0, [0, 0, 0]);
        assert_eq!(map.get_pixel(1, 0).0, [255, 255, 255]);
    }
}
