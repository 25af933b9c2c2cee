//! Exercise mode in a real window: the exercise file starts as the previous step's
//! shader, and after each good save the panel's check (also printed, a line per check)
//! names the mistake the saved shader looks like, then passes the step's own shader.
//! The window is the step's program (the tests' `lab_step`) under an X display.

use std::fs;
use std::process::{Command, Stdio};
use std::time::Duration;

use tests::display::{lines_of, Display};
use tests::{scratch_dir, step};

#[test]
fn the_exercise_window_checks_each_good_save_and_names_the_mistake() {
    let Some(display) = Display::find() else {
        return Display::skip_without();
    };
    let dir = scratch_dir("window_exercise");
    let exercise = dir.join("exercises/step05_specular.glsl");
    // The student's program: step 5 with `--exercise`, its exercises folder a scratch one.
    let mut child = Command::new(env!("CARGO_BIN_EXE_lab_step"))
        .env("SHADING_LAB_TEST_STEP", "5")
        .env("DISPLAY", &display.name)
        .env("SHADING_LAB_EXERCISES", dir.join("exercises"))
        .args(["--exercise", "--size", "720x320"])
        .current_dir(&dir)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let lines = lines_of(child.stderr.take().unwrap());
    // The next check's line, or what came instead within a minute (a liveness limit).
    let next_check = || -> Result<String, Vec<String>> {
        let mut other = Vec::new();
        while let Ok(line) = lines.recv_timeout(Duration::from_secs(60)) {
            if line.starts_with("check: ") {
                return Ok(line);
            }
            other.push(line);
        }
        Err(other)
    };
    let started = next_check();
    let mistake = fs::read_to_string(
        step(5)
            .fragment_shader
            .parent()
            .unwrap()
            .parent()
            .unwrap()
            .join("mistakes/half-vector-not-normalized.glsl"),
    )
    .unwrap();
    let saved_mistake = started.is_ok().then(|| {
        fs::write(&exercise, &mistake).unwrap();
        next_check()
    });
    let saved_answer = started.is_ok().then(|| {
        fs::write(
            &exercise,
            fs::read_to_string(step(5).fragment_shader).unwrap(),
        )
        .unwrap();
        next_check()
    });
    let _ = child.kill();
    let _ = child.wait();
    drop(display);
    let first = started.expect("the window checked the exercise file it started with");
    assert!(
        first.contains("previous step's shader (step04_ambient)"),
        "{first}"
    );
    let second = saved_mistake.unwrap().expect("a check after the save");
    assert!(
        second.contains("FAIL") && second.contains("the half vector is not normalized"),
        "{second}"
    );
    let third = saved_answer.unwrap().expect("a check after the save");
    assert!(third.contains("PASS"), "{third}");
}
