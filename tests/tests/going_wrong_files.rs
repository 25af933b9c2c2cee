//! What a user meets when the disk, the quota or the output is against them, on a real
//! step binary: a full quota (`ulimit -f`) keeps the old file and names it, a link in the
//! output folder is replaced and what it pointed to left alone, a full standard output
//! is an error message, not a panic. (`going_wrong_input.rs`: the flags and variables.)

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

use tests::scratch_dir;

/// The student's program (the tests' `lab_step`), at step 5 when started with
/// [`STEP`] set: cargo builds it for these tests.
pub fn lab_binary() -> PathBuf {
    PathBuf::from(env!("CARGO_BIN_EXE_lab_step"))
}

/// The variable that makes `lab_binary` step 5.
const STEP: (&str, &str) = ("SHADING_LAB_TEST_STEP", "5");

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// The binary with `arguments`, under a file-size limit of `blocks` (the shell's units).
fn under_quota(blocks: u32, dir: &Path, arguments: &[&str]) -> Output {
    let mut script = format!("ulimit -f {blocks}; exec \"$0\"");
    for i in 1..=arguments.len() {
        script += &format!(" \"${i}\"");
    }
    Command::new("sh")
        .env(STEP.0, STEP.1)
        .arg("-c")
        .arg(script)
        .arg(lab_binary())
        .args(arguments)
        .current_dir(dir)
        .output()
        .unwrap()
}

/// Names in `dir` that a cut write would leave.
fn partial_files(dir: &Path) -> Vec<String> {
    let names = fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name());
    names
        .map(|n| n.to_string_lossy().into_owned())
        .filter(|n| n.contains("partial") || n.starts_with('.'))
        .collect()
}

#[test]
fn a_full_quota_keeps_the_old_screenshot_and_names_it() {
    let dir = scratch_dir("quota_screenshot");
    fs::write(dir.join("big.png"), "the last good picture").unwrap();
    let output = under_quota(10, &dir, &["--screenshot", "big.png", "--size", "320x240"]);
    let stderr = text(&output.stderr);
    // An exit with a status, not a death by SIGXFSZ.
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("cannot write big.png"), "{stderr}");
    assert!(stderr.contains("ulimit -f"), "{stderr}");
    assert!(stderr.contains("old file is kept"), "{stderr}");
    let kept = fs::read_to_string(dir.join("big.png")).unwrap();
    assert_eq!(kept, "the last good picture");
    assert_eq!(partial_files(&dir), Vec::<String>::new());
    // With room, the same command writes it.
    let output = under_quota(
        100_000,
        &dir,
        &["--screenshot", "big.png", "--size", "32x24"],
    );
    assert!(output.status.success(), "{}", text(&output.stderr));
    assert_eq!(image::open(dir.join("big.png")).unwrap().width(), 32);
}

#[test]
fn a_full_quota_during_a_check_is_the_checks_error_not_the_shaders() {
    let dir = scratch_dir("quota_check");
    let shader = dir.join("mine.glsl");
    fs::copy(&tests::step(5).fragment_shader, &shader).unwrap();
    let output = under_quota(10, &dir, &["--check", "mine.glsl", "--report", "report"]);
    let (stdout, stderr) = (text(&output.stdout), text(&output.stderr));
    // Exit 2: the check's error; 1 would be the shader's FAIL.
    assert_eq!(output.status.code(), Some(2), "{stdout}{stderr}");
    assert!(!stdout.contains("FAIL"), "{stdout}");
    assert!(stderr.contains("could not write"), "{stderr}");
    assert!(stderr.contains("not judged"), "{stderr}");
    assert!(stderr.contains("no report was written"), "{stderr}");
    assert!(!dir.join("report/report.txt").exists());
}

#[test]
fn a_link_in_the_output_folder_is_replaced_and_its_target_left_alone() {
    let dir = scratch_dir("links_out");
    let outside = dir.join("outside");
    let out = dir.join("out");
    fs::create_dir_all(&outside).unwrap();
    fs::create_dir_all(&out).unwrap();
    let precious = outside.join("precious.txt");
    fs::write(&precious, "not the lab's").unwrap();
    for name in ["shot.png", "report.txt"] {
        std::os::unix::fs::symlink(&precious, out.join(name)).unwrap();
    }
    let output = Command::new(lab_binary())
        .env(STEP.0, STEP.1)
        .args(["--screenshot", "out/shot.png", "--size", "32x24"])
        .current_dir(&dir)
        .output()
        .unwrap();
    assert!(output.status.success(), "{}", text(&output.stderr));
    // The step's own shader checked, its report into the folder with the link.
    let shader = dir.join("mine.glsl");
    fs::copy(&tests::step(1).fragment_shader, &shader).unwrap();
    let output = Command::new(lab_binary())
        .env(STEP.0, STEP.1)
        .args(["--check", "mine.glsl", "--report", "out"])
        .current_dir(&dir)
        .output()
        .unwrap();
    // Step 1's shader is not step 5's: a verdict (exit 1), with its report written.
    assert_eq!(output.status.code(), Some(1), "{}", text(&output.stderr));
    // A settings save through a link, as the window's Save does.
    let settings = out.join("view.toml");
    std::os::unix::fs::symlink(&precious, &settings).unwrap();
    let defaults = lab_scene::settings::Settings::for_model(
        common::glam::Vec3::ZERO,
        common::glam::Vec3::ONE,
        &[],
    );
    lab_scene::settings_file::save(&defaults, &settings).unwrap();

    assert_eq!(fs::read_to_string(&precious).unwrap(), "not the lab's");
    for name in ["shot.png", "report.txt", "view.toml"] {
        let kind = fs::symlink_metadata(out.join(name)).unwrap().file_type();
        assert!(kind.is_file(), "{name} is the lab's own file now");
    }
    assert_eq!(image::open(out.join("shot.png")).unwrap().width(), 32);
    let report = fs::read_to_string(out.join("report.txt")).unwrap();
    assert!(report.contains("Check of mine.glsl"), "{report}");
    assert_eq!(partial_files(&out), Vec::<String>::new());
}

#[test]
fn a_full_standard_output_is_an_error_message_not_a_panic() {
    let dir = scratch_dir("full_stdout");
    fs::copy(&tests::step(5).fragment_shader, dir.join("mine.glsl")).unwrap();
    let commands: [&[&str]; 4] = [
        &["--stats", "--size", "16x16"],
        &["--probe", "8,8", "--size", "16x16"],
        &["--list-figures"],
        &["--check", "mine.glsl", "--report", "report"],
    ];
    for arguments in commands {
        let full = fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .unwrap();
        let output = Command::new(lab_binary())
            .env(STEP.0, STEP.1)
            .args(arguments)
            .current_dir(&dir)
            .stdout(Stdio::from(full))
            .output()
            .unwrap();
        let stderr = text(&output.stderr);
        let code = output.status.code();
        assert!(
            code.is_some_and(|c| c != 0 && c != 101),
            "{arguments:?}: {code:?} {stderr}"
        );
        assert!(!stderr.contains("panicked"), "{arguments:?}: {stderr}");
        assert!(
            stderr.contains("cannot print to the standard output") && stderr.contains("full"),
            "{arguments:?}: {stderr}"
        );
    }
}
