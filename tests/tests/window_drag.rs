//! Dragging in a real window turns the scene the way the original program does: dragging
//! right increases the camera's yaw (the model's near side moves right, as if grabbed),
//! dragging down increases its pitch. The mouse is the X server's own (xdotool's XTest
//! input, under Xvfb), the window the student's program (`lab_step`, as step 5); F12 saves
//! what it shows with its settings, which a headless render must reproduce.

use std::path::{Path, PathBuf};
use std::process::Stdio;
use std::time::Duration;

use common::Options;
use lab_render::headless::HeadlessContext;
use lab_render::Lab;
use lab_scene::settings::{view_to_clip, CameraSettings};
use lab_window::ui::PANEL_WIDTH;
use tests::display::{
    exits_within, focus, has_xdotool, lab_window, lines_of, wait_for_line, xdotool, Display,
};
use tests::{compare, render_srgb, scratch_dir, step};

/// The 3D view's size; the window adds the 400 px panel to its left.
const VIEW: [u32; 2] = [320, 240];
/// Camera degrees per dragged pixel (`CameraSettings::orbit`).
const DEG_PER_PIXEL: f32 = 0.3;

/// Drags with the left button from the 3D view's middle by (dx, dy) pixels, in steps.
fn drag(display: &str, dx: i32, dy: i32) {
    let (x0, y0) = (PANEL_WIDTH as i32 + VIEW[0] as i32 / 2, VIEW[1] as i32 / 2);
    let at =
        |x: i32, y: i32| ["mousemove", "--sync", &x.to_string(), &y.to_string()].map(String::from);
    let run = |args: [String; 4]| xdotool(display, &args.each_ref().map(String::as_str));
    run(at(x0, y0));
    xdotool(display, &["mousedown", "1"]);
    for i in 1..=10 {
        run(at(x0 + dx * i / 10, y0 + dy * i / 10));
        std::thread::sleep(Duration::from_millis(20));
    }
    xdotool(display, &["mouseup", "1"]);
}

fn start_settings(dir: &Path) -> PathBuf {
    let path = dir.join("start.toml");
    let text = format!(
        "size = [{}, {}]\n[camera]\nyaw_deg = -25\npitch_deg = -35\n",
        VIEW[0], VIEW[1]
    );
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn dragging_right_and_down_turns_the_scene_as_the_original_does() {
    if !has_xdotool() {
        return;
    }
    let Some(display) = Display::find() else {
        return Display::skip_without();
    };
    let dir = scratch_dir("window_drag");
    let settings = start_settings(&dir);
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
    let first = wait_for_line(&errors, Duration::from_secs(60), |l| {
        l == "first frame done"
    });
    first.expect("the window draws its first frame");

    focus(&display.name, &child);

    let (dx, dy) = (60, 40);
    drag(&display.name, dx, dy);
    xdotool(&display.name, &["key", "F12"]);
    let wrote = wait_for_line(&output, Duration::from_secs(30), |l| {
        l.starts_with("wrote ")
    });
    xdotool(&display.name, &["key", "Escape"]);
    let closed = exits_within(&mut child, Duration::from_secs(30));
    wrote.expect("F12 writes a screenshot");
    assert!(closed, "Esc closes the window");
    drop(display);

    let shots: Vec<PathBuf> = std::fs::read_dir(dir.join("saved"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    let png = shots
        .iter()
        .find(|p| p.extension() == Some("png".as_ref()))
        .unwrap();
    let saved = lab_scene::settings_file::read(&png.with_extension("toml")).unwrap();
    let camera = saved["camera"].as_table().unwrap();
    let yaw = camera["yaw_deg"].as_float().unwrap() as f32;
    let pitch = camera["pitch_deg"].as_float().unwrap() as f32;
    let (want_yaw, want_pitch) = (
        -25.0 + dx as f32 * DEG_PER_PIXEL,
        -35.0 + dy as f32 * DEG_PER_PIXEL,
    );
    assert!((yaw - want_yaw).abs() < 0.01, "yaw {yaw}, want {want_yaw}");
    assert!(
        (pitch - want_pitch).abs() < 0.01,
        "pitch {pitch}, want {want_pitch}"
    );

    // The picture is the lab's view at those angles, and not its mirror image.
    let window_shot = image::open(png).unwrap().to_rgb8();
    let context = HeadlessContext::new().unwrap();
    let render_at = |yaw: f32| {
        let options = Options {
            settings: Some(settings.clone()),
            camera_yaw: Some(yaw),
            camera_pitch: Some(want_pitch),
            ..Options::default()
        };
        let mut lab = Lab::new(&context.gl, step(5), &options).unwrap();
        render_srgb(&context, &mut lab, VIEW[0], VIEW[1]).unwrap()
    };
    let same = compare(&window_shot, &render_at(want_yaw));
    let mirrored = compare(&window_shot, &render_at(-25.0 - dx as f32 * DEG_PER_PIXEL));
    println!("after the drag: {same:?}; against the other direction: {mirrored:?}");
    assert!(same.mean < 0.5 && same.outlier_share < 0.005, "{same:?}");
    assert!(mirrored.outlier_share > 0.05, "{mirrored:?}");
}

/// Dragging right moves the camera so that a point on the model's near side moves
/// right on screen, as if the student had grabbed the model and turned it.
#[test]
fn dragging_right_moves_the_near_side_right_on_screen() {
    let centre = common::glam::Vec3::new(0.0, 1.0, 0.0);
    let mut camera = CameraSettings {
        yaw_deg: -25.0,
        pitch_deg: -35.0,
        distance: 5.0,
    };
    // The model's surface point nearest the camera, on a unit sphere about the centre.
    let near_point = centre + (camera.position() - centre).normalize();
    let screen_x = |camera: &CameraSettings| {
        let clip = view_to_clip(1.5) * camera.world_to_view(centre);
        clip.project_point3(near_point).x
    };
    let before = screen_x(&camera);
    camera.orbit(20.0, 0.0);
    assert!(
        screen_x(&camera) > before + 0.01,
        "the near side moved left"
    );
}
