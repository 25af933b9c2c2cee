//! An idle window (no input, no animation) draws nothing until something changes, still
//! shows a saved shader at once (with no error on the way: a save in place is not built
//! half-written), goes idle again after it, and reports a broken save by file and line.
//! The window runs in a child process (this test binary again) under a real X display,
//! so that it can run until the test ends it.

use std::fs;
use std::process::Stdio;
use std::sync::mpsc::Receiver;
use std::time::Duration;

use common::cli::Size;
use common::Options;
use tests::display::{lines_of, wait_for_line, window_child, Display};
use tests::{scratch_dir, step};

const CHILD: &str = "SHADING_LAB_TEST_WINDOW_SHADER";

#[test]
fn an_idle_window_draws_a_saved_shader_goes_idle_again_and_reports_a_broken_one() {
    if let Some(shader) = std::env::var_os(CHILD) {
        // The child: the window itself, until the parent ends it.
        let options = Options {
            fragment_shader: Some(shader.into()),
            size: Some(Size {
                width: 480,
                height: 200,
            }),
            ..Options::default()
        };
        common::run_with(step(9), options).expect("the window runs");
        return;
    }
    let Some(display) = Display::find() else {
        return Display::skip_without();
    };
    let dir = scratch_dir("idle_window_reload");
    let shader = dir.join("fragment.glsl");
    let original = fs::read_to_string(&step(9).fragment_shader).unwrap();
    fs::write(&shader, &original).unwrap();
    let test = "an_idle_window_draws_a_saved_shader_goes_idle_again_and_reports_a_broken_one";
    let mut child = window_child(test, (CHILD, shader.as_os_str()), &display)
        .env("SHADING_LAB_MARK_FIRST_FRAME", "1")
        .env("SHADING_LAB_MARK_FRAMES", "1")
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let lines = lines_of(child.stderr.take().unwrap());

    let first = wait_for(&lines, |l| l == "first frame done");
    // Long enough for the window to have gone idle (it draws a frame or two and waits).
    std::thread::sleep(Duration::from_millis(300));
    let closing = original.rfind('}').unwrap();
    let edit = format!(
        "{}    fragmentColor.rgb = fragmentColor.rgb.gbr;\n{}",
        &original[..closing],
        &original[closing..]
    );
    fs::write(&shader, edit).unwrap();
    let reloaded = wait_for(&lines, |l| l == "reloaded frame done");
    // Settled, an idle window draws nothing, where one that kept drawing would draw
    // dozens of frames a second. (A frame or two more would be egui's own.)
    std::thread::sleep(Duration::from_millis(500));
    let _settling: Vec<String> = lines.try_iter().collect();
    std::thread::sleep(Duration::from_secs(1));
    let idle_frames = lines.try_iter().filter(|l| l == "frame done").count();
    fs::write(
        &shader,
        original.replace("vec3 viewSpaceNormal =", "vec3 viewSpaceNormal"),
    )
    .unwrap();
    let broken = wait_for(&lines, |l| {
        l.starts_with("error:") && l.contains("fragment.glsl:")
    });

    let _ = child.kill();
    let _ = child.wait();
    drop(display);
    first.expect("the window drew its first frame");
    let on_the_way = reloaded.expect("the idle window drew the saved shader");
    let errors: Vec<&String> = on_the_way.iter().filter(|l| l.contains("error")).collect();
    assert!(errors.is_empty(), "a good save reported errors: {errors:?}");
    assert!(
        idle_frames <= 2,
        "the window kept drawing after the reload: {idle_frames} frames in 1 s"
    );
    broken.expect("the idle window reported the broken save by file and line");
}

/// A liveness check, not a timing one: at most 30 s for a line that `matches`.
fn wait_for(
    lines: &Receiver<String>,
    matches: impl Fn(&str) -> bool,
) -> Result<Vec<String>, Vec<String>> {
    wait_for_line(lines, Duration::from_secs(30), matches)
}
