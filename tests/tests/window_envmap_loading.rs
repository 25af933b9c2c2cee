//! The window's first frame does not wait for a big cube map: it draws with the black
//! stand-in and takes the faces one by one between frames, then draws the reflection.
//! A saved picture (`--screenshot`, `--window-capture`) never shows the stand-in, a
//! shader switch while it loads is right, and a face that fails at the end is an error.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use common::Options;
use lab_render::headless::HeadlessContext;
use lab_render::lab::{Polled, Preparing};
use lab_render::reload::Reload;
use lab_render::texture::CUBE_FACES;
use lab_render::Lab;
use tests::display::{lab_window, Display};
use tests::{compare, render_srgb, scratch_dir, step};

/// The 3D view's size; the window is this plus the 400 px panel.
const VIEW: u32 = 200;

/// Six 1024² JPEG faces, each its own bright colour with a gradient, as a photograph's
/// sky would be (the reflection then differs from black everywhere on the ball); with
/// `odd`, that face is 512², a mistake that only decoding it finds.
fn big_cube_map(dir: &Path, name: &str, odd: Option<&str>) -> PathBuf {
    let folder = dir.join(name);
    std::fs::create_dir_all(&folder).unwrap();
    for (index, face) in CUBE_FACES.iter().enumerate() {
        let side = if odd == Some(face) { 512 } else { 1024 };
        let image = image::RgbImage::from_fn(side, side, |x, y| {
            let i = index as u32;
            image::Rgb([
                (120 + 20 * i + x / 16) as u8,
                (200 - 15 * i + y / 32) as u8,
                (60 + 30 * i) as u8,
            ])
        });
        image.save(folder.join(format!("{face}.jpg"))).unwrap();
    }
    folder
}

fn options(envmap: &Path) -> Options {
    Options {
        envmap: Some(envmap.display().to_string()),
        ..Options::with_size(VIEW, VIEW)
    }
}

/// Polls as the window does between frames until the loading is over.
fn poll_until_done(lab: &mut Lab, context: &HeadlessContext) -> anyhow::Result<()> {
    let end = Instant::now() + Duration::from_secs(60);
    loop {
        match lab.poll_environment(&context.gl)? {
            Polled::Done => return Ok(()),
            Polled::Face => {}
            Polled::Idle => {
                assert!(Instant::now() < end, "the cube map never finished loading");
                std::thread::sleep(Duration::from_millis(2));
            }
        }
    }
}

fn no_wake() -> std::sync::Arc<dyn Fn() + Send + Sync> {
    std::sync::Arc::new(|| {})
}

/// A picture's difference from another, as the window test of `window.rs` allows it.
fn assert_same(a: &image::RgbImage, b: &image::RgbImage, what: &str) {
    let difference = compare(a, b);
    assert!(
        difference.mean < 0.5 && difference.outlier_share < 0.005,
        "{what}: {difference:?}"
    );
}

fn assert_differs(a: &image::RgbImage, b: &image::RgbImage, what: &str) {
    let difference = compare(a, b);
    assert!(difference.outlier_share > 0.05, "{what}: {difference:?}");
}

#[test]
fn the_window_draws_the_reflection_once_the_cube_map_is_in() {
    let Some(display) = Display::find() else {
        return Display::skip_without();
    };
    let dir = scratch_dir("window_envmap_loading");
    let sky = big_cube_map(&dir, "big_sky", None);

    // `--screenshot` with the same flags, and with `--envmap None`, which draws what
    // the black stand-in draws.
    let screenshot = |envmap: &Path, name: &str| {
        let path = dir.join(name);
        let options = Options {
            screenshot: Some(path.clone()),
            ..options(envmap)
        };
        common::run_with(step(9), options).unwrap();
        image::open(&path).unwrap().to_rgb8()
    };
    let complete = screenshot(&sky, "screenshot.png");
    let black = screenshot(Path::new("None"), "none.png");
    assert_differs(&complete, &black, "--screenshot shows the stand-in");

    let capture = dir.join("window.png");
    let size = format!("{}x{VIEW}", 400 + VIEW);
    let args = ["--size", &size, "--frames", "1"];
    let output = lab_window(env!("CARGO_BIN_EXE_lab_step"), 9, args, &display)
        .arg("--window-capture")
        .arg(&capture)
        .arg("--envmap")
        .arg(&sky)
        .env("SHADING_LAB_MARK_FIRST_FRAME", "1")
        .env("SHADING_LAB_MARK_FRAMES", "1")
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(output.status.success(), "{stderr}");
    // The first frame is drawn before any face is uploaded (with the stand-in), and
    // frames go on until one is drawn with the complete cube map.
    let lines: Vec<&str> = stderr.lines().collect();
    let first = lines.iter().position(|l| *l == "first frame done");
    let complete_at = lines.iter().position(|l| *l == "complete frame done");
    let (Some(first), Some(complete_at)) = (first, complete_at) else {
        panic!("no first and complete frame marks: {stderr}");
    };
    assert!(first < complete_at, "{stderr}");
    let frames_before = lines[..complete_at]
        .iter()
        .filter(|l| **l == "frame done")
        .count();
    assert!(
        frames_before >= 1,
        "no frame before the complete one: {stderr}"
    );

    // `--frames 1 --window-capture` ends on the complete frame: the reflection.
    let window = image::open(&capture).unwrap().to_rgb8();
    assert_same(
        &window,
        &complete,
        "the window's last frame against --screenshot",
    );
}

#[test]
fn a_window_whose_cube_map_fails_at_the_end_says_which_face() {
    let Some(display) = Display::find() else {
        return Display::skip_without();
    };
    let dir = scratch_dir("window_envmap_broken");
    let sky = big_cube_map(&dir, "odd_face", Some("negz"));
    let size = format!("{}x{VIEW}", 400 + VIEW);
    let args = ["--size", &size, "--frames", "3"];
    let output = lab_window(env!("CARGO_BIN_EXE_lab_step"), 9, args, &display)
        .arg("--envmap")
        .arg(&sky)
        .env("SHADING_LAB_MARK_FIRST_FRAME", "1")
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    let errors: Vec<&str> = (stderr.lines())
        .filter(|l| l.starts_with("error: "))
        .collect();
    let [error] = errors[..] else {
        panic!("not one error:\n{stderr}");
    };
    // The face by its path, what is wrong with it against which, and the rule.
    assert_eq!(
        error,
        format!(
            "error: the shader samples the environment cube map `{sky}`: cube map face \
             {sky}/negz.jpg is 512×512 but posx is 1024×1024: all faces must be the same size",
            sky = sky.display()
        )
    );
    assert!(!stderr.contains("complete frame done"), "{stderr}");
}

#[test]
fn the_stand_in_is_drawn_until_the_faces_are_in_then_the_reflection() {
    let dir = scratch_dir("envmap_loading_frames");
    let sky = big_cube_map(&dir, "big_sky", None);
    let context = HeadlessContext::new().unwrap();
    let gl = &context.gl;
    let mut waiting = Lab::new(gl, step(9), &options(&sky)).unwrap();
    let complete = render_srgb(&context, &mut waiting, VIEW, VIEW).unwrap();
    let mut none = Lab::new(gl, step(9), &options(Path::new("None"))).unwrap();
    let black = render_srgb(&context, &mut none, VIEW, VIEW).unwrap();

    let mut lab = Preparing::start(step(9), &options(&sky))
        .finish_while_loading(gl, no_wake())
        .unwrap();
    assert!(lab.environment.is_loading());
    let first = render_srgb(&context, &mut lab, VIEW, VIEW).unwrap();
    assert_same(
        &first,
        &black,
        "the first frame against the black stand-in's",
    );
    poll_until_done(&mut lab, &context).unwrap();
    assert!(lab.environment.is_loaded() && !lab.environment.is_loading());
    let later = render_srgb(&context, &mut lab, VIEW, VIEW).unwrap();
    assert_same(&later, &complete, "the frame after the last face");

    // The window's Screenshot button (F12) while it loads waits for the rest.
    let mut lab = Preparing::start(step(9), &options(&sky))
        .finish_while_loading(gl, no_wake())
        .unwrap();
    lab.finish_loading(gl).unwrap();
    assert!(lab.environment.is_loaded() && !lab.environment.is_loading());
    let saved = render_srgb(&context, &mut lab, VIEW, VIEW).unwrap();
    assert_same(&saved, &complete, "a picture saved while it loaded");
}

#[test]
fn a_shader_switch_while_the_cube_map_loads() {
    let dir = scratch_dir("envmap_loading_switch");
    let sky = big_cube_map(&dir, "big_sky", None);
    let context = HeadlessContext::new().unwrap();
    let gl = &context.gl;
    let open = || {
        Preparing::start(step(9), &options(&sky))
            .finish_while_loading(gl, no_wake())
            .unwrap()
    };
    // To a shader that samples no cube map: the loading goes on, and ends.
    let mut lab = open();
    let outcome = lab.set_fragment_shader(gl, &step(1).fragment_shader);
    assert!(matches!(outcome, Some(Reload::Loaded(_))), "{outcome:?}");
    assert!(lab.environment.is_loading());
    poll_until_done(&mut lab, &context).unwrap();
    assert!(lab.environment.is_loaded());

    // To another that samples it: it is built with the complete cube map, so that its
    // first frame shows the reflection.
    let mut lab = open();
    let outcome = lab.set_fragment_shader(gl, &step(8).fragment_shader);
    assert!(matches!(outcome, Some(Reload::Loaded(_))), "{outcome:?}");
    assert!(lab.environment.is_loaded() && !lab.environment.is_loading());
    assert_eq!(lab.poll_environment(gl).unwrap(), Polled::Idle);

    // Another cube map chosen while it loads: the loading stops, the new one is in.
    let mut lab = open();
    lab.set_environment(gl, "Debug").unwrap();
    assert!(lab.environment.is_loaded() && !lab.environment.is_loading());
}

#[test]
fn a_face_that_fails_at_the_end_keeps_the_last_good_shader() {
    let dir = scratch_dir("envmap_loading_broken");
    let sky = big_cube_map(&dir, "odd_face", Some("negz"));
    let context = HeadlessContext::new().unwrap();
    let gl = &context.gl;
    let open = || {
        Preparing::start(step(9), &options(&sky))
            .finish_while_loading(gl, no_wake())
            .unwrap()
    };
    // The program it started with samples it: that is the error, naming the face.
    let mut lab = open();
    let error = poll_until_done(&mut lab, &context).unwrap_err();
    assert!(format!("{error:#}").contains("negz.jpg"), "{error:#}");
    assert!(!lab.environment.is_loaded() && !lab.environment.is_loading());

    // A shader that samples none took over meanwhile: a warning, and it keeps drawing.
    let mut lab = open();
    lab.set_fragment_shader(gl, &step(1).fragment_shader);
    poll_until_done(&mut lab, &context).unwrap();
    assert!(lab.messages.iter().any(|m| m.contains("negz.jpg")));
    assert!(!lab.environment.is_loaded());
    // Back to one that samples it: refused as at any time, the last good one kept.
    let kept = *lab.program.program;
    let outcome = lab.set_fragment_shader(gl, &step(9).fragment_shader);
    let Some(Reload::Failed(message)) = outcome else {
        panic!("a shader sampling a broken cube map was accepted: {outcome:?}");
    };
    assert!(message.contains("negz.jpg"), "{message}");
    assert_eq!(*lab.program.program, kept);

    // A reload of a shader that samples it, while the one it started with (which does
    // too) is drawn: refused, and then the start's program cannot draw either, which
    // the window's next poll says as the start-up's error.
    let mut lab = open();
    let outcome = lab.set_fragment_shader(gl, &step(8).fragment_shader);
    let Some(Reload::Failed(message)) = outcome else {
        panic!("a shader sampling a broken cube map was accepted: {outcome:?}");
    };
    assert!(message.contains("negz.jpg"), "{message}");
    let error = lab.poll_environment(gl).unwrap_err();
    assert!(format!("{error:#}").contains("negz.jpg"), "{error:#}");
}
