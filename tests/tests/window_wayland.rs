//! A real window under a real Wayland compositor, Weston's headless backend, with no X
//! display to fall back to: its 3D view, read back from its framebuffer, shows what
//! `--screenshot` shows with the same settings. (The mouse and keys are tested under
//! X11 only: Weston's headless backend has no seat to send them from; see
//! `tests::weston`.)

use std::fs;
use std::path::Path;
use std::process::Stdio;
use std::time::Duration;

use common::Options;
use lab_render::headless::HeadlessContext;
use lab_render::Lab;
use tests::display::{exits_within, lines_of};
use tests::weston::Weston;
use tests::{compare, render_srgb, scratch_dir, step};

fn settings(dir: &Path) -> Options {
    Options {
        settings: Some(dir.join("view.toml")),
        ..Options::default()
    }
}

#[test]
fn under_wayland_the_window_shows_what_the_screenshot_shows() {
    let Some(weston) = Weston::start() else {
        return;
    };
    let dir = scratch_dir("window_wayland");
    fs::write(dir.join("view.toml"), "size = [200, 150]\n[camera]\nyaw_deg = 20\n[materials.main_sphere]\ndiffuse = [0.1, 0.3, 0.6]\n").unwrap();

    let context = HeadlessContext::new().unwrap();
    let mut lab = Lab::new(&context.gl, step(8), &settings(&dir)).unwrap();
    let screenshot = render_srgb(&context, &mut lab, 200, 150).unwrap();
    drop(context);

    // The student's program (`lab_step`, as step 8), a Wayland client: the window is the
    // 3D view plus the 400 px panel.
    let mut child = weston
        .client(env!("CARGO_BIN_EXE_lab_step"))
        .env("SHADING_LAB_TEST_STEP", "8")
        .args(["--size", "600x150", "--frames", "10", "--settings"])
        .arg(dir.join("view.toml"))
        .arg("--window-capture")
        .arg(dir.join("window.png"))
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let output = lines_of(child.stdout.take().unwrap());
    let errors = lines_of(child.stderr.take().unwrap());
    let closed = exits_within(&mut child, Duration::from_secs(120));
    drop(weston);
    // The child has ended (or was killed), so its pipes close and these end.
    let said: Vec<String> = output.iter().chain(errors.iter()).collect();
    assert!(
        closed,
        "the window under Weston did not close cleanly:\n{}",
        said.join("\n")
    );
    let window = image::open(dir.join("window.png"))
        .expect("the window's frame was captured")
        .to_rgb8();
    assert_eq!(window.dimensions(), screenshot.dimensions());
    let difference = compare(&window, &screenshot);
    println!("Wayland window vs screenshot: {difference:?}");
    assert!(
        difference.mean < 0.5 && difference.outlier_share < 0.005,
        "{difference:?}"
    );
}
