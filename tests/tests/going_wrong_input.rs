//! What a user meets with a bad flag or environment, on a real step binary: every error
//! names the flag, variable or driver version the trouble came from, a flag is never
//! dropped without a word, and a render that takes too long is stopped with a message.
//! (`going_wrong_files.rs`: the disk, the quota and the output.)

use std::fs;
use std::path::PathBuf;
use std::process::{Command, Output};

use tests::display::Display;
use tests::scratch_dir;

/// The student's program at step 5 (the tests' `lab_step`, which cargo builds for
/// these tests).
fn lab() -> Command {
    // One folder for every test's children, made once: they run side by side.
    static FOLDER: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
    let mut command = Command::new(env!("CARGO_BIN_EXE_lab_step"));
    command.env("SHADING_LAB_TEST_STEP", "5");
    command.current_dir(FOLDER.get_or_init(|| scratch_dir("going_wrong_input")));
    command
}

/// Runs it; the exit status must be a failure, and stderr is returned.
fn fails(command: &mut Command) -> String {
    let output: Output = command.output().unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr).into_owned();
    assert!(
        output.status.code().is_some_and(|c| c != 0 && c != 101),
        "{:?}: {stderr}",
        output.status
    );
    assert!(!stderr.contains("panicked"), "{stderr}");
    stderr
}

fn says(stderr: &str, words: &[&str]) {
    for word in words {
        assert!(stderr.contains(word), "`{word}` in: {stderr}");
    }
}

#[test]
fn a_bad_value_names_its_flag_and_the_value() {
    let cases: [(&[&str], &[&str]); 6] = [
        (&["--probe", "-1,5"], &["--probe", "-1,5", "top-left"]),
        (
            &["--size", "-5x5", "--stats"],
            &["--size", "-5x5", "1 to 8192"],
        ),
        (
            &["--size", "8193x8", "--stats"],
            &["--size", "8193x8", "1 to 8192"],
        ),
        (&["--frames", "-3"], &["--frames", "-3"]),
        (
            &["--camera-distance", "-2", "--frames", "x"],
            &["--frames", "'x'"],
        ),
        (
            &["--set", "light.distance=2\ncamera.yaw_deg=5", "--stats"],
            &["--set", "light.distance=2\\ncamera.yaw_deg=5", "line break"],
        ),
    ];
    for (arguments, words) in cases {
        let stderr = fails(lab().args(arguments));
        says(&stderr, words);
        assert!(!stderr.contains("unexpected argument"), "{stderr}");
    }
}

#[test]
fn a_flag_that_would_be_dropped_is_an_error_naming_both() {
    let cases: [&[&str]; 6] = [
        &["--check", "mine.glsl", "--screenshot", "s.png"],
        &["--check", "mine.glsl", "--fragment-shader", "other.glsl"],
        &["--check", "mine.glsl", "--size", "64x64"],
        &["--list-figures", "--screenshot", "s.png"],
        &["--exercise", "--stats"],
        &["--frames", "3", "--screenshot", "s.png"],
    ];
    for arguments in cases {
        let stderr = fails(lab().args(arguments));
        let last_flag = arguments.iter().rfind(|a| a.starts_with("--")).unwrap();
        says(&stderr, &["cannot be used with", arguments[0], last_flag]);
    }
    // --time-limit means nothing to a window.
    says(&fails(lab().args(["--time-limit", "5"])), &["--screenshot"]);
}

#[test]
fn a_runaway_screenshot_is_stopped_by_its_time_limit() {
    let shader = tests::goldens_dir().join("../shaders/exercise/runaway.glsl");
    let dir = scratch_dir("time_limit");
    let shot = dir.join("slow.png");
    let stderr = fails(lab().args(["--size", "64x48", "--time-limit", "1"]).args([
        "--fragment-shader".as_ref(),
        shader.as_os_str(),
        "--screenshot".as_ref(),
        shot.as_os_str(),
    ]));
    says(
        &stderr,
        &["took longer than the time limit of 1 s", "--time-limit"],
    );
    assert!(!shot.exists());
    assert_eq!(
        fs::read_dir(&dir).unwrap().count(),
        0,
        "no file, whole or cut"
    );
}

#[test]
fn the_exercises_variable_is_named_when_its_folder_cannot_be_used() {
    let dir = scratch_dir("exercises_variable");
    let file = dir.join("a-file");
    fs::write(&file, "not a folder").unwrap();
    let stderr = fails(lab().arg("--exercise").env("SHADING_LAB_EXERCISES", &file));
    says(
        &stderr,
        &["SHADING_LAB_EXERCISES", "a-file", "not a folder"],
    );
    let read_only = read_only_folder(&dir);
    let stderr = fails(
        lab()
            .arg("--exercise")
            .env("SHADING_LAB_EXERCISES", &read_only),
    );
    says(
        &stderr,
        &["SHADING_LAB_EXERCISES", &read_only.to_string_lossy()],
    );
    says(&stderr, &["no file was made"]);
}

/// A folder this process cannot write into: one made read-only, or where that does
/// not stop this user (root), a kernel folder.
fn read_only_folder(dir: &std::path::Path) -> PathBuf {
    use std::os::unix::fs::PermissionsExt;
    let folder = dir.join("read-only");
    fs::create_dir_all(&folder).unwrap();
    fs::set_permissions(&folder, fs::Permissions::from_mode(0o555)).unwrap();
    if fs::write(folder.join("probe"), "").is_err() {
        return folder;
    }
    let kernel = PathBuf::from("/sys/kernel");
    assert!(kernel.is_dir(), "no folder this user cannot write to");
    kernel
}

#[test]
fn a_wayland_display_that_cannot_be_reached_is_named_as_wayland() {
    let runtime = scratch_dir("wayland_runtime");
    let mut window = lab();
    window
        .env_remove("DISPLAY")
        .env("WAYLAND_DISPLAY", "no-such-compositor");
    let stderr = fails(window.env("XDG_RUNTIME_DIR", &runtime));
    says(
        &stderr,
        &["Wayland socket", "WAYLAND_DISPLAY", "no-such-compositor"],
    );
    assert!(!stderr.contains("X server"), "{stderr}");
    let mut window = lab();
    window
        .env_remove("DISPLAY")
        .env("WAYLAND_DISPLAY", "wayland-0");
    let stderr = fails(window.env_remove("XDG_RUNTIME_DIR"));
    says(
        &stderr,
        &["XDG_RUNTIME_DIR", "is not set", "WAYLAND_DISPLAY"],
    );
}

#[test]
fn an_old_opengl_is_named_with_its_version() {
    let headless = ["--screenshot", "old.png", "--size", "16x16"];
    let stderr = fails(lab().args(headless).env("MESA_GL_VERSION_OVERRIDE", "3.0"));
    says(
        &stderr,
        &[
            "needs OpenGL 3.3 core",
            "gives 3.0",
            "MESA_GL_VERSION_OVERRIDE",
        ],
    );
    // And in a window, where GLX says only "BadFBConfig".
    let Some(display) = Display::find() else {
        return Display::skip_without();
    };
    let mut window = lab();
    window.args(["--frames", "2", "--size", "500x100"]);
    window
        .env("DISPLAY", &display.name)
        .env_remove("WAYLAND_DISPLAY");
    let stderr = fails(window.env("MESA_GL_VERSION_OVERRIDE", "3.0"));
    says(&stderr, &["needs OpenGL 3.3 core", "gives 3.0"]);
}
