//! The window's mouse wheel and keys (`lab_scene::cli::CONTROLS`), pressed by the X server's
//! own input (xdotool's XTest, under Xvfb) in a real window, a child process (this test
//! binary again). Each step is read back from the settings F12 saves beside its screenshot.

use std::path::Path;
use std::process::Stdio;
use std::sync::mpsc::Receiver;
use std::time::Duration;

use common::Options;
use lab_render::headless::HeadlessContext;
use lab_render::Lab;
use lab_window::ui::PANEL_WIDTH;
use tests::display::{
    exits_within, focus, has_xdotool, lab_window, lines_of, wait_for_line, xdotool, Display,
};
use tests::{scratch_dir, step};

/// The 3D view's size; the window adds the 400 px panel to its left.
const VIEW: [u32; 2] = [320, 240];

/// The window's settings, as F12 saves them: presses it and reads the newest `.toml` in
/// `saved/`.
fn saved_settings(display: &str, output: &Receiver<String>, dir: &Path) -> toml::Table {
    xdotool(display, &["key", "F12"]);
    wait_for_line(output, Duration::from_secs(30), |l| l.starts_with("wrote "))
        .expect("F12 writes a screenshot");
    let newest = std::fs::read_dir(dir.join("saved"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension() == Some("toml".as_ref()))
        .max_by_key(|p| p.metadata().unwrap().modified().unwrap())
        .expect("a .toml beside the screenshot");
    lab_scene::settings_file::read(&newest).unwrap()
}

fn float(table: &toml::Table, section: &str, key: &str) -> f32 {
    table[section].as_table().unwrap()[key].as_float().unwrap() as f32
}

#[test]
fn wheel_zooms_r_resets_space_animates_f5_reloads() {
    if !has_xdotool() {
        return;
    }
    let Some(display) = Display::find() else {
        return Display::skip_without();
    };
    let dir = scratch_dir("window_keys");
    let settings = dir.join("start.toml");
    std::fs::write(&settings, format!("size = [{}, {}]\n", VIEW[0], VIEW[1])).unwrap();
    let start_distance = {
        let context = HeadlessContext::new().unwrap();
        let options = Options {
            settings: Some(settings.clone()),
            ..Options::default()
        };
        let lab = Lab::new(&context.gl, step(5), &options).unwrap();
        lab.settings.camera.distance
    };

    let size = format!("{}x{}", PANEL_WIDTH as u32 + VIEW[0], VIEW[1]);
    let mut child = lab_window(
        env!("CARGO_BIN_EXE_lab_step"),
        5,
        ["--size", &size],
        &display,
    )
    .arg("--settings")
    .arg(&settings)
    .current_dir(&dir)
    .env("SHADING_LAB_MARK_FIRST_FRAME", "1")
    .stdout(Stdio::piped())
    .stderr(Stdio::piped())
    .spawn()
    .unwrap();
    let errors = lines_of(child.stderr.take().unwrap());
    let output = lines_of(child.stdout.take().unwrap());
    wait_for_line(&errors, Duration::from_secs(60), |l| {
        l == "first frame done"
    })
    .expect("the window draws its first frame");
    let name = &display.name;
    focus(name, &child);

    // Three notches of the wheel up over the 3D view: 10 % nearer each. winit 0.30 hears
    // a wheel that sends button presses (as XTest does) twice, as the button and as the
    // X server's emulated smooth scroll, so three clicks are three or six notches.
    let middle = [PANEL_WIDTH as u32 + VIEW[0] / 2, VIEW[1] / 2].map(|v| v.to_string());
    xdotool(name, &["mousemove", "--sync", &middle[0], &middle[1]]);
    for _ in 0..3 {
        xdotool(name, &["click", "4"]);
    }
    let zoomed = float(&saved_settings(name, &output, &dir), "camera", "distance");
    let notches = (zoomed / start_distance).ln() / 0.9f32.ln();
    assert!(
        (notches - 3.0).abs() < 0.01 || (notches - 6.0).abs() < 0.01,
        "distance {zoomed} from {start_distance}: {notches} notches nearer, not 3 (or 6)"
    );

    xdotool(name, &["key", "r"]);
    let reset = float(&saved_settings(name, &output, &dir), "camera", "distance");
    assert!(
        (reset - start_distance).abs() < 1e-4,
        "R: {reset}, want {start_distance}"
    );

    xdotool(name, &["key", "space"]);
    let turning = float(&saved_settings(name, &output, &dir), "light", "yaw_speed");
    assert!(turning > 0.0, "Space starts the light turning");
    xdotool(name, &["key", "space"]);
    let stopped = float(&saved_settings(name, &output, &dir), "light", "yaw_speed");
    assert_eq!(stopped, 0.0, "Space again stops it");

    // F5 builds the unchanged shader again: its first frame is marked.
    xdotool(name, &["key", "F5"]);
    wait_for_line(&errors, Duration::from_secs(60), |l| {
        l == "reloaded frame done"
    })
    .expect("F5 reloads the shader and draws it");

    xdotool(name, &["key", "Escape"]);
    assert!(
        exits_within(&mut child, Duration::from_secs(30)),
        "Esc closes the window"
    );
}
