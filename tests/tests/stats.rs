//! `--stats`: the frame statistics, and the extremes tried by hand through `--set`
//! render no NaN or Inf in any step.

use common::Options;
use lab_render::headless::{render_frame, FrameStats, HeadlessContext, TargetFormat};
use lab_render::Lab;
use tests::all_steps;

#[test]
fn stats_count_non_finite_pixels_and_summarise_the_rest() {
    let pixels = [
        [0.0, 1.0, 2.0, 1.0],
        [f32::NAN, 0.0, 0.0, 1.0],
        [2.0, 3.0, 4.0, 1.0],
        [0.0, f32::INFINITY, 0.0, 1.0],
    ];
    let stats = FrameStats::of(&pixels);
    assert_eq!(stats.non_finite_pixels, 2);
    assert_eq!(stats.min, [0.0, 1.0, 2.0]);
    assert_eq!(stats.max, [2.0, 3.0, 4.0]);
    assert_eq!(stats.mean, [1.0, 2.0, 3.0]);
    assert!(
        stats.to_string().ends_with("non-finite pixels: 2"),
        "{stats}"
    );
}

#[test]
fn extremes_set_from_the_command_line_render_finite_frames() {
    let context = HeadlessContext::new().unwrap();
    let extremes = [
        "material.main_sphere.specular_exponent=0",
        "material.main_sphere.specular_exponent=1000000",
        "light.distance=0",
        "light.colour_and_intensity=[1000000, 1000000, 1000000]",
        "camera.pitch_deg=89",
    ];
    for step in all_steps() {
        for extreme in extremes {
            let options = Options {
                set: vec![extreme.to_string()],
                ..Options::with_size(64, 48)
            };
            let name = step.name;
            let mut lab = Lab::new(&context.gl, step.clone(), &options).unwrap();
            let target =
                render_frame(&context.gl, &mut lab, 64, 48, TargetFormat::Float32).unwrap();
            let stats = FrameStats::of(&target.read_rgba32f(&context.gl));
            assert_eq!(
                stats.non_finite_pixels, 0,
                "{name} with --set {extreme}:\n{stats}"
            );
        }
    }
}

/// `--screenshot` of a shader that writes NaN says so: the PNG alone shows black.
/// Runs the student's program (`lab_step`, as step 1), so that its stderr is read.
#[test]
fn a_screenshot_with_nan_pixels_warns() {
    let dir = tests::scratch_dir("nan_screenshot");
    let shader = dir.join("nan.glsl");
    let source = std::fs::read_to_string(tests::step(1).fragment_shader).unwrap();
    // A student's sqrt of a negative number, on the whole surface.
    let nan = source.replace(
        "fragmentColor = vec4(",
        "fragmentColor = vec4(sqrt(-1.0 - v2f_texCoord.x)) + vec4(",
    );
    assert_ne!(
        nan, source,
        "step 1's shader has no `fragmentColor = vec4(`"
    );
    std::fs::write(&shader, nan).unwrap();
    let png = dir.join("nan.png");
    let (ok, _, stderr) = tests::run_lab(
        env!("CARGO_BIN_EXE_lab_step"),
        1,
        &[
            "--screenshot",
            png.to_str().unwrap(),
            "--size",
            "64x48",
            "--fragment-shader",
            shader.to_str().unwrap(),
        ],
    );
    assert!(ok, "{stderr}");
    // The whole line: how many of the 64×48 pixels, the likely causes, what the image shows.
    let warning = (stderr.lines())
        .find(|l| l.starts_with("warning: "))
        .unwrap_or_else(|| panic!("no warning on stderr:\n{stderr}"));
    let count: usize = (warning.strip_prefix("warning: "))
        .and_then(|rest| {
            rest.strip_suffix(
                " of 3072 pixels are NaN or infinite (a division by zero, or a pow, sqrt or log \
             of a negative number, in the shader?); they are black in the image",
            )
        })
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("not the NaN warning for 64x48: {warning}"));
    // The model's pixels, not the background's clear colour.
    assert!(count > 0 && count < 3072, "{warning}");
    let image = image::open(&png).expect("the PNG is written").to_rgb8();
    assert_eq!(image.dimensions(), (64, 48));
}
