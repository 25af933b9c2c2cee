//! Helpers for the workspace tests: every step, headless renders, image checks, windows
//! on an X display (the display itself is `xtask::display`, which the bench shares) and
//! a Wayland compositor. The f64 reference renderer is its own crate, re-exported here.

use std::path::{Path, PathBuf};

use anyhow::Result;
use lab_render::headless::{render_frame, HeadlessContext, TargetFormat};
use lab_render::Lab;

pub mod display;
pub mod probe;
pub mod weston;
pub mod widgets;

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
    lab_render::headless::render_srgb(&context.gl, lab, width, height)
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
    Ok(FloatImage {
        width,
        height,
        pixels,
    })
}

/// How far an image is from a golden one.
pub struct ImageDifference {
    /// Mean absolute difference over all channels, in 8-bit codes.
    pub mean: f64,
    /// The largest channel difference.
    pub max: u8,
    /// Share of pixels with a channel off by more than `GOLDEN_PIXEL_TOLERANCE`.
    pub outlier_share: f64,
    /// How many pixels have each largest channel difference.
    pub histogram: [usize; 256],
}

/// The numbers, without the histogram's 256 counts.
impl std::fmt::Debug for ImageDifference {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.debug_struct("ImageDifference")
            .field("mean", &self.mean)
            .field("max", &self.max)
            .field("outlier_share", &self.outlier_share)
            .finish()
    }
}

impl ImageDifference {
    /// The share of pixels with a channel more than `codes` apart.
    pub fn share_over(&self, codes: u8) -> f64 {
        let pixels: usize = self.histogram.iter().sum();
        let over: usize = self.histogram[codes as usize + 1..].iter().sum();
        over as f64 / pixels.max(1) as f64
    }
}

/// A pixel may be off by this many codes in a channel without counting as an outlier.
pub const GOLDEN_PIXEL_TOLERANCE: u8 = 8;

/// The difference of two frames, through the comparison the exercise check uses
/// (`kernels::compare`), so that the workspace has one.
pub fn compare(a: &image::RgbImage, b: &image::RgbImage) -> ImageDifference {
    assert_eq!(a.dimensions(), b.dimensions(), "images differ in size");
    let (sum, histogram) = kernels::compare::difference_histogram(a.as_raw(), b.as_raw());
    let pixels = (a.width() * a.height()).max(1) as f64;
    let over = |codes: u8| histogram[codes as usize + 1..].iter().sum::<usize>() as f64 / pixels;
    ImageDifference {
        mean: sum as f64 / (pixels * 3.0),
        max: (histogram.iter().rposition(|&n| n > 0).unwrap_or(0)) as u8,
        outlier_share: over(GOLDEN_PIXEL_TOLERANCE),
        histogram,
    }
}

/// Whether the tests run under CI: `CI` set (as CI services and `.ci/run` set it) to
/// anything but `false` or `0`. There a test that cannot run fails.
pub fn under_ci() -> bool {
    std::env::var_os("CI").is_some_and(|v| !v.is_empty() && v != "false" && v != "0")
}

/// For the test `test`, which cannot run here for want of `missing` (what it lacks and
/// how to install it): under CI a failure that names it; elsewhere a skip, said on
/// stderr past the test harness's capture, so that it is seen.
pub fn cannot_run(test: &str, missing: &str) {
    assert!(
        !under_ci(),
        "{test} cannot run under CI: {missing} (.ci/run installs it)"
    );
    use std::io::Write as _;
    let _ = writeln!(std::io::stderr(), "skipped {test}: {missing}");
}

/// Whether `UPDATE_GOLDENS` is set, to write the goldens afresh rather than compare with
/// them; under CI that is a failure, since nothing would be compared.
pub fn updating_goldens() -> bool {
    let update = std::env::var_os("UPDATE_GOLDENS").is_some();
    assert!(
        !(update && under_ci()),
        "UPDATE_GOLDENS is set under CI: the goldens would be rewritten, not compared; \
         unset it (it is for a machine where you look at the new images)"
    );
    update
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

#[cfg(test)]
mod compare_tests {
    use super::compare;

    #[test]
    fn mean_max_and_shares_come_from_the_largest_channel_difference() {
        let a = image::RgbImage::from_raw(2, 2, vec![0; 12]).unwrap();
        // Pixels off by 0, 2, 9 and 200 in their largest channel.
        let b =
            image::RgbImage::from_raw(2, 2, vec![0, 0, 0, 2, 1, 0, 0, 9, 0, 200, 0, 3]).unwrap();
        let d = compare(&a, &b);
        assert_eq!(d.max, 200);
        assert!((d.mean - 215.0 / 12.0).abs() < 1e-9, "{d:?}");
        assert_eq!(d.outlier_share, 0.5);
        assert_eq!(d.share_over(1), 0.75);
        assert_eq!(d.share_over(200), 0.0);
    }
}

/// Runs the student's program, `lab` (an integration test's
/// `env!("CARGO_BIN_EXE_lab_step")`), as step `n` with the command line `args`: whether
/// it succeeded, its stdout and its stderr.
pub fn run_lab(lab: &str, n: usize, args: &[&str]) -> (bool, String, String) {
    let output = std::process::Command::new(lab)
        .env("SHADING_LAB_TEST_STEP", n.to_string())
        .args(args)
        .output()
        .expect("the step program starts");
    let stdout = String::from_utf8_lossy(&output.stdout).into_owned();
    let stderr = String::from_utf8_lossy(&output.stderr).into_owned();
    (output.status.success(), stdout, stderr)
}

/// How the check starts its render child in these tests: the student's program, `lab`
/// (`env!("CARGO_BIN_EXE_lab_step")`), as step `n` with `--check-render SHADER DIR`,
/// as a step binary starts itself.
pub fn check_child(lab: &'static str, n: usize) -> impl Fn(&Path, &Path) -> std::process::Command {
    move |shader, dir| {
        let mut command = std::process::Command::new(lab);
        command
            .env("SHADING_LAB_TEST_STEP", n.to_string())
            .arg("--check-render")
            .arg(shader)
            .arg(dir);
        command
    }
}
