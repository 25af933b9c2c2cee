//! A real window (under Xvfb when there is no display): the same settings give the same
//! pixels in the window's 3D view, read back from its framebuffer, as `--screenshot`.

use std::fs;

use common::Options;
use lab_render::headless::HeadlessContext;
use lab_render::Lab;
use lab_scene::cli::Size;
use tests::display::{window_child, Display};
use tests::{compare, render_srgb, scratch_dir, step};

#[test]
fn the_window_shows_what_the_screenshot_shows() {
    let Some(display) = Display::find() else {
        return Display::skip_without();
    };
    // The other test of this binary only reads the environment in its own child.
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
    // (A process has one event loop, so this window opens in a child.)
    let narrow_capture = dir.join("narrow.png");
    let child = ("SHADING_LAB_NARROW_CHILD", narrow_capture.as_os_str());
    let narrow = window_child("a_window_too_narrow_to_capture", child, &display)
        .output()
        .unwrap();
    drop(display);
    let narrow = String::from_utf8_lossy(&narrow.stdout);
    assert!(
        narrow.contains("narrow.png") && narrow.contains("panel"),
        "{narrow}"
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

/// The child of the test above: a 300 px window (under the 400 px panel) with a capture.
#[test]
fn a_window_too_narrow_to_capture() {
    let Some(capture) = std::env::var_os("SHADING_LAB_NARROW_CHILD") else {
        return; // run by the test above only
    };
    let options = Options {
        size: Some(Size {
            width: 300,
            height: 150,
        }),
        frames: Some(2),
        window_capture: Some(capture.into()),
        ..Options::default()
    };
    let error = common::run_with(step(1), options).unwrap_err();
    println!("error: {error:#}");
}
