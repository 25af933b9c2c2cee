//! The handout's "what changed on screen" maps, in a colour map that stays readable in
//! black and white: viridis, whose lightness rises steadily from dark purple to yellow,
//! so a grey photocopy still orders the changes. The amplification is the check's
//! (`lab_check::exercise::heatmap`), so the same change reaches full scale in both.

use std::fmt::Write as _;

/// matplotlib's viridis sampled at nine evenly spaced points (0, 1/8, …, 1), the
/// published control points; between them the map is linear.
const VIRIDIS: [[u8; 3]; 9] = [
    [0x44, 0x01, 0x54],
    [0x47, 0x2d, 0x7b],
    [0x3b, 0x52, 0x8b],
    [0x2c, 0x72, 0x8e],
    [0x21, 0x91, 0x8c],
    [0x28, 0xae, 0x80],
    [0x5e, 0xc9, 0x62],
    [0xad, 0xdc, 0x30],
    [0xfd, 0xe7, 0x25],
];

/// Differences are multiplied by this before they are coloured, as in the check's
/// heat map, so that a change of [`FULL_SCALE_CODES`] or more is the top colour.
pub const GAIN: u32 = 4;
pub const FULL_SCALE_CODES: u32 = 255 / GAIN;

/// The colour of `t` in 0 ..= 1 (clamped).
pub fn viridis(t: f64) -> [u8; 3] {
    let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
    let position = t * (VIRIDIS.len() - 1) as f64;
    let index = (position.floor() as usize).min(VIRIDIS.len() - 2);
    let fraction = position - index as f64;
    let (a, b) = (VIRIDIS[index], VIRIDIS[index + 1]);
    [0, 1, 2].map(|c| (a[c] as f64 + (b[c] as f64 - a[c] as f64) * fraction).round() as u8)
}

/// The colour of a difference of `codes` (of 255).
pub fn colour_of_difference(codes: u32) -> [u8; 3] {
    viridis((codes * GAIN).min(255) as f64 / 255.0)
}

/// Per pixel, the largest channel difference of `a` and `b`, amplified and coloured.
pub fn change_map(a: &image::RgbImage, b: &image::RgbImage) -> image::RgbImage {
    image::RgbImage::from_fn(a.width(), a.height(), |x, y| {
        let (p, q) = (a.get_pixel(x, y), b.get_pixel(x, y));
        let difference = (0..3).map(|c| p[c].abs_diff(q[c]) as u32).max();
        image::Rgb(colour_of_difference(difference.unwrap_or(0)))
    })
}

/// The scale in words, for captions.
pub fn scale() -> String {
    format!(
        "per pixel, the largest channel difference, amplified {GAIN}×: darkest is none, \
         lighter is more, in codes of 255"
    )
}

/// The codes the legend labels, from no change to full scale.
pub fn legend_codes() -> [u32; 5] {
    let full = FULL_SCALE_CODES;
    [0, full / 4, full / 2, full * 3 / 4, full]
}

/// A legend as HTML: a row of swatches, each with the difference in codes it stands
/// for written in it, dark text on the light ones and light on the dark, so it reads
/// without colour.
pub fn legend_html() -> String {
    let mut html = String::from("<div class=\"legend\" aria-label=\"heat map legend\">");
    let codes = legend_codes();
    for (i, &code) in codes.iter().enumerate() {
        let [r, g, b] = colour_of_difference(code);
        let light = luminance([r, g, b]) > 0.45;
        let label = if i + 1 == codes.len() {
            format!("≥{code}")
        } else {
            code.to_string()
        };
        let _ = write!(
            html,
            "<span style=\"background: #{r:02x}{g:02x}{b:02x}; color: {}\">{label}</span>",
            if light { "#000" } else { "#fff" }
        );
    }
    html.push_str("<b>codes of 255</b></div>");
    html
}

/// Relative luminance of an sRGB colour, 0 to 1 (for choosing the text colour).
pub fn luminance(rgb: [u8; 3]) -> f64 {
    let linear = |c: u8| reference::srgb::srgb_to_linear(c);
    0.2126 * linear(rgb[0]) + 0.7152 * linear(rgb[1]) + 0.0722 * linear(rgb[2])
}

#[cfg(test)]
mod unit_tests {
    use super::*;

    #[test]
    fn the_map_ends_at_viridis_ends_and_gets_lighter_all_the_way() {
        assert_eq!(colour_of_difference(0), VIRIDIS[0]);
        assert_eq!(colour_of_difference(FULL_SCALE_CODES + 10), VIRIDIS[8]);
        assert_eq!(viridis(0.5), VIRIDIS[4]);
        let mut last = -1.0;
        for codes in 0..=FULL_SCALE_CODES {
            let l = luminance(colour_of_difference(codes));
            assert!(l >= last, "{codes}: lightness {l} after {last}");
            last = l;
        }
    }

    #[test]
    fn no_change_is_the_darkest_colour() {
        let a = image::RgbImage::from_pixel(2, 1, image::Rgb([10, 20, 30]));
        let mut b = a.clone();
        b.put_pixel(1, 0, image::Rgb([10, 20 + FULL_SCALE_CODES as u8 + 1, 30]));
        let map = change_map(&a, &b);
        assert_eq!(map.get_pixel(0, 0).0, [0x44, 0x01, 0x54]);
        assert_eq!(map.get_pixel(1, 0).0, [0xfd, 0xe7, 0x25]);
    }
}
