//! Shader hot reload, headless: a broken shader keeps the last good program and reports
//! its line, a fix reloads, an editor's rename-over save is seen, and the same failing
//! text is not tried again.

use std::fs;
use std::path::Path;
use std::time::{Duration, Instant};

use common::Options;
use lab_render::headless::HeadlessContext;
use lab_render::reload::Reload;
use lab_render::Lab;
use tests::{render_float, scratch_dir, step};

const GOOD_RED: &str = "#version 330\nout vec4 fragmentColor;\nvoid main()\n{\n    fragmentColor = vec4(1.0, 0.0, 0.0, 1.0);\n}\n";
const GOOD_GREEN: &str = "#version 330\nout vec4 fragmentColor;\nvoid main()\n{\n    fragmentColor = vec4(0.0, 1.0, 0.0, 1.0);\n}\n";
/// Line 5 lacks its semicolon.
const BROKEN: &str = "#version 330\nout vec4 fragmentColor;\nvoid main()\n{\n    fragmentColor = vec4(0.0, 0.0, 1.0, 1.0)\n}\n";

/// The issue asks for a save to show up within 250 ms.
const DEADLINE: Duration = Duration::from_millis(250);

/// Calls `check_shaders` like the window's frame loop until something happens.
fn wait_for_reload(
    context: &HeadlessContext,
    lab: &mut Lab,
    limit: Duration,
) -> Option<(Reload, Duration)> {
    let start = Instant::now();
    while start.elapsed() < limit {
        if let Some(outcome) = lab.check_shaders(&context.gl) {
            return Some((outcome, start.elapsed()));
        }
        std::thread::sleep(Duration::from_millis(2));
    }
    None
}

fn centre_colour(context: &HeadlessContext, lab: &mut Lab) -> common::glam::Vec3 {
    // The shader ball covers the centre of the view.
    render_float(context, lab, 32, 32).unwrap().rgb(16, 16)
}

fn watched_lab(context: &HeadlessContext, shader: &Path) -> Lab {
    let options = Options {
        fragment_shader: Some(shader.to_path_buf()),
        ..Options::with_size(32, 32)
    };
    let mut lab = Lab::new(&context.gl, step(1), &options).unwrap();
    lab.reloader.watch();
    lab
}

#[test]
fn broken_keeps_the_last_good_program_then_a_fix_reloads() {
    let context = HeadlessContext::new().unwrap();
    let dir = scratch_dir("reload_rules");
    let shader = dir.join("fragment.glsl");
    fs::write(&shader, GOOD_RED).unwrap();
    let mut lab = watched_lab(&context, &shader);
    assert_eq!(centre_colour(&context, &mut lab), common::glam::Vec3::X);

    fs::write(&shader, BROKEN).unwrap();
    let (outcome, _) = wait_for_reload(&context, &mut lab, Duration::from_secs(3))
        .expect("the broken save is seen");
    let Reload::Failed(message) = outcome else {
        panic!("a broken shader must fail: {outcome:?}")
    };
    let line_named = [5, 6]
        .iter()
        .any(|line| message.contains(&format!("{}:{line}:", shader.display())));
    assert!(line_named, "the error names the file and line: {message}");
    assert!(lab.reloader.error.is_some(), "the UI shows the error");
    assert_eq!(
        centre_colour(&context, &mut lab),
        common::glam::Vec3::X,
        "the last good program keeps drawing"
    );

    fs::write(&shader, GOOD_GREEN).unwrap();
    let (outcome, _) =
        wait_for_reload(&context, &mut lab, Duration::from_secs(3)).expect("the fix is seen");
    assert!(
        matches!(outcome, Reload::Loaded(ref m) if m.contains("Reloaded shader, ok!")),
        "{outcome:?}"
    );
    assert!(lab.reloader.error.is_none());
    assert_eq!(centre_colour(&context, &mut lab), common::glam::Vec3::Y);
}

#[test]
fn an_unchanged_failing_text_is_not_tried_again() {
    let context = HeadlessContext::new().unwrap();
    let dir = scratch_dir("reload_retry");
    let shader = dir.join("fragment.glsl");
    fs::write(&shader, GOOD_RED).unwrap();
    let mut lab = watched_lab(&context, &shader);
    fs::write(&shader, BROKEN).unwrap();
    wait_for_reload(&context, &mut lab, Duration::from_secs(3)).expect("the broken save is seen");
    assert_eq!(lab.reloader.attempts, 1);
    // Saving the same text again (an editor touching the file) is not a new attempt,
    // nor is the once-a-second fallback look.
    fs::write(&shader, BROKEN).unwrap();
    assert!(wait_for_reload(&context, &mut lab, Duration::from_millis(1300)).is_none());
    assert_eq!(
        lab.reloader.attempts, 1,
        "the same failing text was compiled again"
    );
}

#[test]
fn rename_over_saves_show_up_within_250_ms() {
    let context = HeadlessContext::new().unwrap();
    let dir = scratch_dir("reload_rename");
    let shader = dir.join("fragment.glsl");
    fs::write(&shader, GOOD_RED).unwrap();
    let mut lab = watched_lab(&context, &shader);
    let mut latencies = Vec::new();
    for (round, text) in [GOOD_GREEN, GOOD_RED, GOOD_GREEN].into_iter().enumerate() {
        // As vim and many editors save: write a new file, then rename it over the old.
        let temporary = dir.join(format!(".fragment.glsl.{round}.tmp"));
        fs::write(&temporary, text).unwrap();
        fs::rename(&temporary, &shader).unwrap();
        let (outcome, latency) = wait_for_reload(&context, &mut lab, DEADLINE)
            .expect("a rename-over save must show within 250 ms");
        assert!(matches!(outcome, Reload::Loaded(_)), "{outcome:?}");
        latencies.push(latency);
    }
    println!("rename-over reload latencies: {latencies:?}");
}

#[test]
fn a_save_caught_half_written_reloads_when_the_write_completes() {
    let context = HeadlessContext::new().unwrap();
    let dir = scratch_dir("reload_half");
    let shader = dir.join("fragment.glsl");
    fs::write(&shader, GOOD_RED).unwrap();
    let mut lab = watched_lab(&context, &shader);
    // The first half of the new text lands, and is read before the rest arrives.
    let half = &GOOD_GREEN[..GOOD_GREEN.len() / 2];
    fs::write(&shader, half).unwrap();
    let (outcome, _) =
        wait_for_reload(&context, &mut lab, Duration::from_secs(3)).expect("the half save is seen");
    assert!(
        matches!(outcome, Reload::Failed(_)),
        "half a shader cannot compile: {outcome:?}"
    );
    fs::write(&shader, GOOD_GREEN).unwrap();
    let (outcome, _) = wait_for_reload(&context, &mut lab, DEADLINE)
        .expect("the completed save shows within 250 ms");
    assert!(matches!(outcome, Reload::Loaded(_)), "{outcome:?}");
    assert_eq!(centre_colour(&context, &mut lab), common::glam::Vec3::Y);
}

#[test]
fn the_vertex_shader_is_watched_too_and_switching_shaders_follows_the_same_rules() {
    let context = HeadlessContext::new().unwrap();
    let dir = scratch_dir("reload_switch");
    let (red, broken) = (dir.join("red.glsl"), dir.join("broken.glsl"));
    fs::write(&red, GOOD_RED).unwrap();
    fs::write(&broken, BROKEN).unwrap();
    let mut lab = Lab::new(&context.gl, step(5), &Options::with_size(32, 32)).unwrap();
    assert_eq!(
        lab.reloader.vertex,
        lab_render::shader::vertex_shader_path()
    );
    let outcome = lab.set_fragment_shader(&context.gl, &broken);
    assert!(matches!(outcome, Some(Reload::Failed(_))), "{outcome:?}");
    let before = centre_colour(&context, &mut lab);
    assert_ne!(
        before,
        common::glam::Vec3::X,
        "step 5's own shader still draws"
    );
    let outcome = lab.set_fragment_shader(&context.gl, &red);
    assert!(matches!(outcome, Some(Reload::Loaded(_))), "{outcome:?}");
    assert_eq!(centre_colour(&context, &mut lab), common::glam::Vec3::X);
    assert_eq!(lab.settings.fragment_shader.as_deref(), Some(red.as_path()));
}
