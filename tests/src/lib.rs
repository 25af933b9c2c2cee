//! Helpers for the workspace tests (and the tools in `xtask`): every step, headless
//! renders, image checks, an X display and a Wayland compositor for window tests. The
//! f64 reference renderer is its own crate, re-exported here.

use std::path::{Path, PathBuf};

use anyhow::Result;
use common::headless::{render_frame, HeadlessContext, TargetFormat};
use common::Lab;

pub mod display;
pub mod probe;
pub mod weston;

pub use all_steps::{all_steps, step};
/// The f64 reference renderer, a crate of its own (`reference/`).
pub use reference::{self, FloatImage};

/// One frame of a step as sRGB bytes (what a PNG holds).
pub fn render_srgb(
    context: &HeadlessContext,
    lab: &mut Lab,
    width: u32,
    height: u32,
) -> Result<image::RgbImage> {
    common::headless::render_srgb(&context.gl, lab, width, height)
}

/// One frame of a step as linear floats.
pub fn render_float(
    context: &HeadlessContext,
    lab: &mut Lab,
    width: u32,
    height: u32,
) -> Result<FloatImage> {
    let target = render_frame(&context.gl, lab, width, height, TargetFormat::Float32)?;
    let pixels = target.read_rgba32f(&context.gl);
    target.delete(&context.gl);
    Ok(FloatImage {
        width,
        height,
        pixels,
    })
}

/// How far an image is from a golden one.
#[derive(Debug)]
pub struct ImageDifference {
    /// Mean absolute difference over all channels, in 8-bit codes.
    pub mean: f64,
    /// The largest channel difference.
    pub max: u8,
    /// Share of pixels with a channel off by more than `GOLDEN_PIXEL_TOLERANCE`.
    pub outlier_share: f64,
}

/// A pixel may be off by this many codes in a channel without counting as an outlier.
pub const GOLDEN_PIXEL_TOLERANCE: u8 = 8;

pub fn compare(a: &image::RgbImage, b: &image::RgbImage) -> ImageDifference {
    assert_eq!(a.dimensions(), b.dimensions(), "images differ in size");
    let mut sum = 0u64;
    let mut max = 0u8;
    let mut outliers = 0usize;
    for (pa, pb) in a.pixels().zip(b.pixels()) {
        let d = [0, 1, 2].map(|c| pa[c].abs_diff(pb[c]));
        sum += d.iter().map(|&v| v as u64).sum::<u64>();
        let pixel_max = d.into_iter().max().unwrap();
        max = max.max(pixel_max);
        if pixel_max > GOLDEN_PIXEL_TOLERANCE {
            outliers += 1;
        }
    }
    let pixels = (a.width() * a.height()) as f64;
    ImageDifference {
        mean: sum as f64 / (pixels * 3.0),
        max,
        outlier_share: outliers as f64 / pixels,
    }
}

pub fn goldens_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("goldens")
}

/// A fresh, empty folder under the target directory for a test's files.
pub fn scratch_dir(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../target/test-scratch")
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("create scratch folder");
    dir
}

/// Lines in one text and not the other (a minimal line diff's insertions and
/// deletions): how far a variant or figure shader is from the step shader it copies.
pub fn changed_lines(a: &str, b: &str) -> usize {
    let (a, b): (Vec<&str>, Vec<&str>) = (a.lines().collect(), b.lines().collect());
    similar::capture_diff_slices(similar::Algorithm::Myers, &a, &b)
        .iter()
        .map(|op| match op.as_tag_tuple() {
            (similar::DiffTag::Equal, _, _) => 0,
            (_, old, new) => old.len() + new.len(),
        })
        .sum()
}

#[cfg(test)]
mod changed_lines_tests {
    use super::changed_lines;

    #[test]
    fn counts_the_lines_removed_and_added() {
        assert_eq!(changed_lines("a\nb\nc\n", "a\nb\nc"), 0);
        assert_eq!(changed_lines("a\nb\nc", "a\nx\nc"), 2);
        assert_eq!(changed_lines("a\nb", "a\nb\nc\nd"), 2);
        assert_eq!(changed_lines("", "a\nb"), 2);
        // A moved line is one removal and one addition.
        assert_eq!(changed_lines("a\nb\nc", "b\nc\na"), 2);
    }
}
