//! `--screenshot` by each way to a headless context (an EGL device, surfaceless EGL, a
//! hidden window under X11 and under Wayland), forced by the variables that skip the
//! earlier ones: the same picture each time, and the way named. With none left, the error names each way it tried.
//! Each run is the student's program (`lab_step`, as step 5), which reads the variables.

use std::ffi::OsStr;
use std::path::Path;
use std::process::{Command, Output};

use lab_render::headless::HeadlessWay;
use tests::display::Display;
use tests::weston::Weston;
use tests::{compare, scratch_dir};

const LAB: &str = env!("CARGO_BIN_EXE_lab_step");
const NO_DEVICE: &str = "SHADING_LAB_NO_EGL_DEVICE";
const NO_SURFACELESS: &str = "SHADING_LAB_NO_SURFACELESS";

fn screenshot(path: &Path, envs: &[(&str, &OsStr)], remove: &[&str]) -> Output {
    screenshot_by(Command::new(LAB), path, envs, remove)
}

/// `--screenshot` of step 5 at 200×150 to `path`, run by `command` (the student's
/// program, as some display's client).
fn screenshot_by(
    mut command: Command,
    path: &Path,
    envs: &[(&str, &OsStr)],
    remove: &[&str],
) -> Output {
    command
        .env("SHADING_LAB_TEST_STEP", "5")
        .arg("--screenshot")
        .arg(path)
        .args(["--size", "200x150"])
        .env_remove(NO_DEVICE)
        .env_remove(NO_SURFACELESS)
        .envs(envs.iter().copied());
    for name in remove {
        command.env_remove(name);
    }
    command.output().unwrap()
}

fn stdout(output: &Output) -> String {
    String::from_utf8_lossy(&output.stdout).into_owned()
}

/// Both streams, to show when a run failed.
fn said(output: &Output) -> String {
    format!(
        "{}{}",
        stdout(output),
        String::from_utf8_lossy(&output.stderr)
    )
}

#[test]
fn every_way_gives_the_same_screenshot_and_says_which_it_took() {
    let Some(display) = Display::find() else {
        return Display::skip_without();
    };
    let dir = scratch_dir("headless_ways");
    let one = OsStr::new("1");
    let ways: [(HeadlessWay, Vec<(&str, &OsStr)>); 3] = [
        (HeadlessWay::EglDevice, vec![]),
        (HeadlessWay::Surfaceless, vec![(NO_DEVICE, one)]),
        (
            HeadlessWay::HiddenWindow,
            vec![
                (NO_DEVICE, one),
                (NO_SURFACELESS, one),
                ("DISPLAY", OsStr::new(&display.name)),
            ],
        ),
    ];
    let mut first: Option<image::RgbImage> = None;
    for (way, envs) in ways {
        let path = dir.join(format!("{way:?}.png"));
        let output = screenshot(&path, &envs, &[]);
        let text = said(&output);
        if !output.status.success() && !tests::under_ci() {
            // Not every machine has every way (NVIDIA's driver lists no EGL devices).
            eprintln!("skipped {way}, which this machine lacks:\n{text}");
            continue;
        }
        assert!(output.status.success(), "{way}:\n{text}");
        let wrote = text.lines().find(|l| l.starts_with("wrote ")).unwrap();
        // Only a fallback is named; the usual way says nothing more.
        let named = wrote.ends_with(&format!(", through {way})"));
        assert_eq!(named, way != HeadlessWay::EglDevice, "{way}: {wrote}");
        let image = image::open(&path).unwrap().to_rgb8();
        assert_eq!(image.dimensions(), (200, 150));
        match &first {
            None => first = Some(image),
            Some(first) => {
                let difference = compare(&image, first);
                println!("{way} vs an EGL device: {difference:?}");
                assert!(
                    difference.mean < 0.5 && difference.outlier_share < 0.005,
                    "{way}: {difference:?}"
                );
            }
        }
    }
}

#[test]
fn with_no_way_left_the_error_names_each_and_writes_nothing() {
    let dir = scratch_dir("headless_no_way");
    let path = dir.join("none.png");
    let one = OsStr::new("1");
    let output = screenshot(
        &path,
        &[(NO_DEVICE, one), (NO_SURFACELESS, one)],
        &["DISPLAY", "WAYLAND_DISPLAY", "WAYLAND_SOCKET"],
    );
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert_eq!(stdout(&output), "", "nothing but the error is said");
    // Each way, why it was not taken (the variable that skips it, or no display), and
    // what to install.
    assert_eq!(
        stderr,
        format!(
            "error: cannot create a headless OpenGL 3.3 context; tried\n  \
             {}: skipped, {NO_DEVICE} is set\n  \
             {}: skipped, {NO_SURFACELESS} is set\n  \
             {}: cannot create an OpenGL window: no display to open it on: neither DISPLAY \
             nor WAYLAND_DISPLAY is set\n\
             Install Mesa's EGL and llvmpipe (on Debian: apt-get install libegl1 libegl-mesa0 \
             libgl1-mesa-dri), or run it on a desktop, where a window can open\n",
            HeadlessWay::EglDevice,
            HeadlessWay::Surfaceless,
            HeadlessWay::HiddenWindow
        )
    );
    assert!(!path.exists(), "a file was written");
}

/// The hidden window on a Wayland desktop (Weston's headless backend, no X display):
/// the same picture as an EGL device's.
#[test]
fn under_wayland_a_hidden_window_gives_the_same_screenshot() {
    let Some(weston) = Weston::start() else {
        return;
    };
    let dir = scratch_dir("headless_wayland");
    let device = dir.join("device.png");
    let output = screenshot(&device, &[], &[]);
    assert!(output.status.success(), "{}", said(&output));
    let window = dir.join("window.png");
    let one = OsStr::new("1");
    let client = weston.client(LAB);
    let output = screenshot_by(
        client,
        &window,
        &[(NO_DEVICE, one), (NO_SURFACELESS, one)],
        &[],
    );
    drop(weston);
    let text = said(&output);
    assert!(output.status.success(), "{text}");
    assert!(
        text.contains(&format!("through {}", HeadlessWay::HiddenWindow)),
        "{text}"
    );
    let [device, window] = [device, window].map(|p| image::open(p).unwrap().to_rgb8());
    let difference = compare(&window, &device);
    println!("a hidden window under Wayland vs an EGL device: {difference:?}");
    assert!(
        difference.mean < 0.5 && difference.outlier_share < 0.005,
        "{difference:?}"
    );
}
