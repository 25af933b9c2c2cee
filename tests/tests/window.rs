//! A real window (under Xvfb when there is no display): the same settings give the same
//! pixels in the window's 3D view, read back from its framebuffer, as `--screenshot`.

use std::fs;

use common::Options;
use lab_render::headless::HeadlessContext;
use lab_render::Lab;
use lab_scene::cli::Size;
use tests::display::{lab_window, Display};
use tests::{compare, render_srgb, scratch_dir, step};

#[test]
fn the_window_shows_what_the_screenshot_shows() {
    let Some(display) = Display::find() else {
        return Display::skip_without();
    };
    // This process's own window (below) opens on it.
    // SAFETY: this file's only test, and no thread of its own has started yet to read
    // the environment.
    unsafe { std::env::set_var("DISPLAY", &display.name) };
    let dir = scratch_dir("window_vs_screenshot");
    let settings_path = dir.join("view.toml");
    fs::write(&settings_path, "size = [200, 150]\n[camera]\nyaw_deg = 20\n[materials.main_sphere]\ndiffuse = [0.1, 0.3, 0.6]\n").unwrap();

    // Headless first, then the window on the same thread: each releases its context.
    let context = HeadlessContext::new().unwrap();
    let options = Options {
        settings: Some(settings_path.clone()),
        ..Options::default()
    };
    let mut lab = Lab::new(&context.gl, step(8), &options).unwrap();
    let screenshot = render_srgb(&context, &mut lab, 200, 150).unwrap();
    drop(lab);
    drop(context);

    let capture = dir.join("window.png");
    let options = Options {
        settings: Some(settings_path.clone()),
        // The window is the 3D view plus the 400 px panel.
        size: Some(Size {
            width: 600,
            height: 150,
        }),
        frames: Some(10),
        window_capture: Some(capture.clone()),
        ..Options::default()
    };
    let result = common::run_with(step(8), options);
    // A window no wider than the panel has no 3D view to capture: an error, no file.
    // (A process has one event loop, so this window is the student's program, apart.)
    let narrow_capture = dir.join("narrow.png");
    let args = ["--size", "300x150", "--frames", "2", "--window-capture"];
    let narrow = lab_window(env!("CARGO_BIN_EXE_lab_step"), 1, args, &display)
        .arg(&narrow_capture)
        .output()
        .unwrap();
    drop(display);
    let stderr = String::from_utf8_lossy(&narrow.stderr);
    assert_eq!(narrow.status.code(), Some(1), "{stderr}");
    assert_eq!(
        stderr,
        format!(
            "error: cannot write {}: the window is 300×150, which leaves no 3D view beside \
             the 400 px panel; give --size wider than 400, e.g. --size 720x240\n",
            narrow_capture.display()
        )
    );
    assert!(!narrow_capture.exists());
    result.expect("the window runs and closes cleanly");

    let window = image::open(&capture)
        .expect("the window's frame was captured")
        .to_rgb8();
    assert_eq!(window.dimensions(), screenshot.dimensions());
    let difference = compare(&window, &screenshot);
    println!("window vs screenshot: {difference:?}");
    assert!(
        difference.mean < 0.5 && difference.outlier_share < 0.005,
        "{difference:?}"
    );
}
