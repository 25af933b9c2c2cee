//! A real window (under Xvfb when there is no display): the same settings give the same
//! pixels in the window's 3D view, read back from its framebuffer, as `--screenshot`.

use std::fs;
use std::io::{BufRead, BufReader};
use std::process::{Child, Command, Stdio};

use common::cli::Size;
use common::headless::HeadlessContext;
use common::{Lab, Options};
use tests::{compare, render_srgb, scratch_dir, step};

/// Starts Xvfb on a free display when there is none; `None` when it cannot.
fn ensure_display() -> Option<Option<Child>> {
    if std::env::var_os("DISPLAY").is_some() {
        return Some(None);
    }
    // -displayfd: Xvfb picks a free display itself (clearing stale locks) and writes its
    // number to stdout once it is ready for clients.
    let mut child = Command::new("Xvfb")
        .args([
            "-displayfd",
            "1",
            "-screen",
            "0",
            "1280x800x24",
            "-nolisten",
            "tcp",
        ])
        .stdout(Stdio::piped())
        .spawn()
        .ok()?;
    let mut line = String::new();
    BufReader::new(child.stdout.take()?)
        .read_line(&mut line)
        .ok()?;
    let number: u32 = line.trim().parse().ok()?;
    // Only this test runs in this binary, so no other thread reads the environment.
    unsafe { std::env::set_var("DISPLAY", format!(":{number}")) };
    Some(Some(child))
}

/// Ends Xvfb with SIGTERM, so that it removes its socket and lock file.
fn stop(mut xvfb: Child) {
    let _ = Command::new("kill").arg(xvfb.id().to_string()).status();
    let _ = xvfb.wait();
}

#[test]
fn the_window_shows_what_the_screenshot_shows() {
    let Some(xvfb) = ensure_display() else {
        assert!(
            std::env::var_os("CI").is_none(),
            "CI must have Xvfb (see .ci/run)"
        );
        eprintln!("skipped: no display and no Xvfb (apt-get install xvfb)");
        return;
    };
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
    let result = common::window::run(step(8), options);
    if let Some(xvfb) = xvfb {
        stop(xvfb);
    }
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
