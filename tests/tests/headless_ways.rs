//! `--screenshot` by each way to a headless context (an EGL device, surfaceless EGL, a
//! hidden window under X11 and under Wayland), forced by the variables that skip the
//! earlier ones: the same picture each time, and the way named. With none left, the error names each way it tried.
//! Each run is a child process (this test binary again), which reads the variables.

use std::ffi::OsStr;
use std::path::Path;
use std::process::{Command, Output};

use common::Options;
use lab_render::headless::HeadlessWay;
use lab_scene::cli::Size;
use tests::display::Display;
use tests::weston::Weston;
use tests::{compare, scratch_dir, step};

const CHILD: &str = "SHADING_LAB_TEST_HEADLESS_WAY";
const NO_DEVICE: &str = "SHADING_LAB_NO_EGL_DEVICE";
const NO_SURFACELESS: &str = "SHADING_LAB_NO_SURFACELESS";

/// The child's branch: `--screenshot` of step 5 at 200×150 to the file in `CHILD`.
#[test]
fn screenshot_child() {
    let Some(path) = std::env::var_os(CHILD) else {
        return; // run by the tests below only
    };
    let options = Options {
        screenshot: Some(path.into()),
        size: Some(Size {
            width: 200,
            height: 150,
        }),
        ..Options::default()
    };
    if let Err(e) = common::run_with(step(5), options) {
        println!("error: {e:#}");
        std::process::exit(1);
    }
}

fn screenshot(path: &Path, envs: &[(&str, &OsStr)], remove: &[&str]) -> Output {
    screenshot_by(
        Command::new(std::env::current_exe().unwrap()),
        path,
        envs,
        remove,
    )
}

/// The screenshot child, run by `command` (this test binary, as some display's client).
fn screenshot_by(
    mut command: Command,
    path: &Path,
    envs: &[(&str, &OsStr)],
    remove: &[&str],
) -> Output {
    command
        .args(["--exact", "--nocapture", "screenshot_child"])
        .env(CHILD, path)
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
        let text = stdout(&output);
        if !output.status.success() && std::env::var_os("CI").is_none() {
            // Not every machine has every way (NVIDIA's driver lists no EGL devices).
            eprintln!("skipped {way}, which this machine lacks:\n{text}");
            continue;
        }
        assert!(output.status.success(), "{way}:\n{text}");
        let wrote = text.lines().find(|l| l.starts_with("wrote ")).unwrap();
        // Only a fallback is named; the usual way says nothing more.
        let named = wrote.contains(&format!("through {way}"));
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
    let text = stdout(&output);
    assert!(!output.status.success(), "{text}");
    let error = text.lines().skip_while(|l| !l.starts_with("error: "));
    let error: Vec<&str> = error.collect();
    let error = error.join("\n");
    assert!(
        error.contains("cannot create a headless OpenGL 3.3 context"),
        "{error}"
    );
    for way in [
        HeadlessWay::EglDevice,
        HeadlessWay::Surfaceless,
        HeadlessWay::HiddenWindow,
    ] {
        assert!(
            error.contains(&way.to_string()),
            "{way} not named:\n{error}"
        );
    }
    for variable in [NO_DEVICE, NO_SURFACELESS, "DISPLAY"] {
        assert!(error.contains(variable), "{variable} not named:\n{error}");
    }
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
    assert!(screenshot(&device, &[], &[]).status.success());
    let window = dir.join("window.png");
    let one = OsStr::new("1");
    let client = weston.client(std::env::current_exe().unwrap());
    let output = screenshot_by(
        client,
        &window,
        &[(NO_DEVICE, one), (NO_SURFACELESS, one)],
        &[],
    );
    drop(weston);
    let text = stdout(&output);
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
