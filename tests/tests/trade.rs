//! The trades as a student meets them: `--trade NAME=VARIANT` on the step's program, its
//! errors and `--trade list`, the pictures the variants draw (headless and in a window
//! under an Xvfb of the test's own), and `--stats`'s error against the reference.

use std::path::Path;
use std::process::{Command, Output};

use tests::display::Display;
use tests::scratch_dir;

/// The step program the student runs, any step (`SHADING_LAB_TEST_STEP`).
const LAB: &str = env!("CARGO_BIN_EXE_lab_step");

fn lab(step: usize, args: &[&str]) -> Output {
    Command::new(LAB)
        .env("SHADING_LAB_TEST_STEP", step.to_string())
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .args(args)
        .output()
        .expect("the step's program starts")
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

fn screenshot(step: usize, dir: &Path, name: &str, trades: &[&str]) -> image::RgbImage {
    let path = dir.join(format!("{name}.png"));
    let mut args = vec!["--size", "320x240", "--screenshot", path.to_str().unwrap()];
    for trade in trades {
        args.extend(["--trade", trade]);
    }
    let out = lab(step, &args);
    assert!(out.status.success(), "{args:?}: {}", text(&out.stderr));
    image::open(&path).expect("the screenshot").to_rgb8()
}

/// Per pixel, the largest channel difference, in codes.
fn differences(a: &image::RgbImage, b: &image::RgbImage) -> Vec<f64> {
    (a.pixels().zip(b.pixels()))
        .map(|(p, q)| {
            (0..3)
                .map(|c| (p[c] as f64 - q[c] as f64).abs())
                .fold(0.0, f64::max)
        })
        .collect()
}

/// Mean channel difference over the pixels where `mask` holds.
fn mean_difference(a: &image::RgbImage, b: &image::RgbImage, mask: &[bool]) -> f64 {
    let (mut sum, mut n) = (0.0, 0usize);
    for ((p, q), &m) in a.pixels().zip(b.pixels()).zip(mask) {
        if m {
            sum += (0..3)
                .map(|c| (p[c] as f64 - q[c] as f64).abs())
                .sum::<f64>();
            n += 3;
        }
    }
    sum / n.max(1) as f64
}

/// The pixels that show the model: not the lab's background code.
fn model_pixels(lab: &image::RgbImage) -> Vec<bool> {
    let background = lab.get_pixel(0, 0).0;
    lab.pixels().map(|p| p.0 != background).collect()
}

/// The encodings against the lab's: none far off everywhere, pow near it on the model
/// but not equal.
fn check_encodings(lab: &image::RgbImage, pow: &image::RgbImage, none: &image::RgbImage) {
    let everywhere = vec![true; lab.pixels().len()];
    let moved = mean_difference(none, lab, &everywhere);
    assert!(
        moved >= 40.0,
        "encoding=none moves the mean by {moved} codes only"
    );
    let model = model_pixels(lab);
    assert!(
        model.iter().filter(|&&m| m).count() > 1000,
        "the model shows"
    );
    let pow_off = differences(pow, lab);
    let on_model: Vec<f64> = (pow_off.iter().zip(&model))
        .filter_map(|(d, &m)| m.then_some(*d))
        .collect();
    let worst = on_model.iter().copied().fold(0.0, f64::max);
    let mean = mean_difference(pow, lab, &model);
    // The curves differ by at most 8.55 codes; each frame rounds to a code.
    assert!(
        worst <= 9.0 && mean <= 8.6,
        "pow is off by {worst} codes (mean {mean})"
    );
    assert!(worst >= 1.0, "pow draws the lab's codes exactly");
}

#[test]
fn trade_list_names_the_steps_trades_and_marks_the_labs() {
    let out = lab(3, &["--trade", "list"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let list = text(&out.stdout);
    assert!(list.contains("encoding=srgb (the lab's)"), "{list}");
    assert!(
        list.contains("encoding=pow") && list.contains("msaa=4"),
        "{list}"
    );
    assert!(
        !list.contains("fresnel"),
        "Fresnel is not a trade of step 3: {list}"
    );
    let list = text(&lab(9, &["--trade", "list"]).stdout);
    assert!(list.contains("fresnel=schlick (the lab's)"), "{list}");
    assert!(list.contains("normalization=lab (the lab's)"), "{list}");
}

#[test]
fn a_wrong_trade_says_what_is_valid() {
    let out = lab(9, &["--trade", "encoding=gamma", "--stats"]);
    assert!(!out.status.success());
    let error = text(&out.stderr);
    assert!(error.contains("srgb|pow|none"), "{error}");
    let error = text(&lab(9, &["--trade", "aa=4", "--stats"]).stderr);
    assert!(
        error.contains("no trade `aa`") && error.contains("msaa"),
        "{error}"
    );
    let error = text(&lab(3, &["--trade", "fresnel=equations", "--stats"]).stderr);
    assert!(error.contains("steps 7 to 9"), "{error}");
    let error = text(&lab(9, &["--trade", "encoding"]).stderr);
    assert!(error.contains("NAME=VARIANT"), "{error}");
}

#[test]
fn the_encodings_draw_what_they_should_headless() {
    let dir = scratch_dir("trade-encodings");
    let lab_frame = screenshot(9, &dir, "lab", &[]);
    let pow = screenshot(9, &dir, "pow", &["encoding=pow"]);
    let none = screenshot(9, &dir, "none", &["encoding=none"]);
    check_encodings(&lab_frame, &pow, &none);
    // The lab's variant named is the lab's picture.
    let srgb = screenshot(9, &dir, "srgb", &["encoding=srgb"]);
    assert_eq!(srgb, lab_frame);
}

/// `error on the edges, …: mean M, …` of `--stats --trade …`.
fn edge_mean(step: usize, trade: &str) -> f64 {
    let out = lab(step, &["--size", "320x240", "--stats", "--trade", trade]);
    let stdout = text(&out.stdout);
    assert!(out.status.success(), "{}{stdout}", text(&out.stderr));
    assert!(
        stdout.contains("error against the f64 reference"),
        "{stdout}"
    );
    assert!(
        stdout.contains("PSNR") && stdout.contains("cost: GPU"),
        "{stdout}"
    );
    let line = (stdout.lines().find(|l| l.starts_with("error on the edges")))
        .unwrap_or_else(|| panic!("no edges line in {stdout}"));
    let mean = line.split("mean ").nth(1).and_then(|r| r.split(',').next());
    mean.and_then(|m| m.trim().parse().ok())
        .unwrap_or_else(|| panic!("no mean in {line}"))
}

#[test]
fn msaa_lowers_the_error_on_the_silhouettes_edges() {
    let single = edge_mean(3, "msaa=1");
    let four = edge_mean(3, "msaa=4");
    assert!(
        four < single * 0.8,
        "MSAA 4x: edges {four} codes against {single}"
    );
}

#[test]
fn a_variant_the_shader_cannot_take_is_an_error_and_writes_nothing() {
    let dir = scratch_dir("trade-renamed");
    let shader = std::fs::read_to_string(tests::step(6).fragment_shader).unwrap();
    let renamed = dir.join("mine.glsl");
    std::fs::write(
        &renamed,
        shader.replace("specularNormalizationFactor", "factor"),
    )
    .unwrap();
    let png = dir.join("out.png");
    let out = lab(
        6,
        &[
            "--fragment-shader",
            renamed.to_str().unwrap(),
            "--trade",
            "normalization=none",
            "--screenshot",
            png.to_str().unwrap(),
            "--size",
            "64x64",
        ],
    );
    assert!(!out.status.success());
    let error = text(&out.stderr);
    assert!(error.contains("specularNormalizationFactor"), "{error}");
    assert!(!png.exists(), "no picture of the wrong variant");
}

fn window_capture(display: &Display, dir: &Path, name: &str, trades: &[&str]) -> image::RgbImage {
    let capture = dir.join(format!("{name}.png"));
    let mut command = Command::new(LAB);
    command
        .env("SHADING_LAB_TEST_STEP", "9")
        .env("DISPLAY", &display.name)
        .env_remove("WAYLAND_DISPLAY")
        .args(["--frames", "4", "--window-capture"])
        .arg(&capture);
    for trade in trades {
        command.args(["--trade", trade]);
    }
    let out = command.output().expect("the window starts");
    assert!(out.status.success(), "{trades:?}: {}", text(&out.stderr));
    image::open(&capture).expect("the capture").to_rgb8()
}

#[test]
fn the_encodings_draw_what_they_should_in_the_window() {
    let Some(display) = Display::xvfb() else {
        return Display::skip_without();
    };
    let dir = scratch_dir("trade-window");
    let lab_frame = window_capture(&display, &dir, "lab", &[]);
    let pow = window_capture(&display, &dir, "pow", &["encoding=pow"]);
    let none = window_capture(&display, &dir, "none", &["encoding=none"]);
    check_encodings(&lab_frame, &pow, &none);
}
