//! Exercise mode in a real window, as a student uses it: a verdict belongs to one file
//! and one version of it. After a PASS, a save that does not build marks it out of date,
//! and so does drawing another shader from the Fragment Shader combo; the shader's status
//! under its name says when it was last built, or its error. Screenshots of the whole
//! screen go to target/test-scratch/<test>/, to look at.

use std::fs;
use std::process::Command;

use tests::display::{has_xdotool, Display, Session};
use tests::widgets::Hook;
use tests::{scratch_dir, step};

#[test]
fn a_pass_is_marked_out_of_date_by_a_broken_save_and_another_shader() {
    if !has_xdotool() {
        return;
    }
    let Some(display) = Display::xvfb() else {
        return Display::skip_without();
    };
    let dir = scratch_dir("a_pass_is_marked_out_of_date_by_a_broken_save_and_another_shader");
    let exercise = dir.join("exercises/step05_specular.glsl");
    // The student's program: step 5 with `--exercise`, its exercises folder a scratch one.
    let mut command = Command::new(env!("CARGO_BIN_EXE_lab_step"));
    command
        .env("SHADING_LAB_TEST_STEP", "5")
        .env("DISPLAY", &display.name)
        .env("SHADING_LAB_EXERCISES", dir.join("exercises"))
        .args(["--exercise", "--size", "760x760"]);
    let hook = Hook::on(&mut command, &dir, 1.0);
    let s = Session::start(command, &display, &dir);
    // "reloaded HH:MM:SS" under the shader's name.
    let reloaded = |s: &Session| hook.says(s, "reloaded ");
    let check = |s: &Session| s.error_line(|l| l.starts_with("check: "));
    // The check runs beside the window: its first verdict comes after the first frame.
    let first = check(&s);
    assert!(first.contains("FAIL"), "{first}");
    // The pixel to look at, in the terminal as in the panel; a PASS has none.
    assert!(first.contains(" worst pixel: "), "{first}");
    // The heat map over a FAIL: the 3D view's corner, the clear colour before, is the
    // map's black (no difference there) with it on.
    let corner = |screen: &image::RgbImage| screen.get_pixel(420, 40).0;
    let failed = s.shot("0-fail");
    let clear = corner(&failed);
    assert!(!reloaded(&s), "no reload yet");
    assert!(
        clear[1] > clear[0] + 10,
        "the clear colour is green: {clear:?}"
    );
    hook.press(&s, "CheckBox", "Show the worst view's heat map");
    let map = corner(&s.shot("0b-heat-map"));
    assert!(map.iter().all(|&c| c < 12), "the heat map's black: {map:?}");

    let answer = fs::read_to_string(step(5).fragment_shader).unwrap();
    fs::write(&exercise, &answer).unwrap();
    let pass = check(&s);
    assert!(
        pass.contains("PASS") && !pass.contains("worst pixel"),
        "{pass}"
    );
    let passed = s.shot("1-pass");
    let after_pass = corner(&passed);
    assert!(
        reloaded(&s),
        "the save's reload is said under the shader's name"
    );
    assert_eq!(
        after_pass, clear,
        "no heat map over a PASS: it would show nothing"
    );

    // A misspelt name after the PASS: the save does not build.
    let broken = answer.replacen("dot(halfVector,", "dot(halfVectr,", 1);
    assert!(broken != answer, "the step's shader has dot(halfVector, …)");
    fs::write(&exercise, &broken).unwrap();
    let stale = check(&s);
    assert!(
        stale.starts_with("check: out of date: the last save of"),
        "{stale}"
    );
    let broken_shot = s.shot("2-broken-save");
    assert!(red_pixels(&broken_shot) > 100, "the error is shown in red");

    // Mended: checked again.
    fs::write(&exercise, &answer).unwrap();
    assert!(check(&s).contains("PASS"));
    let mended = s.shot("3-mended");
    assert_eq!(red_pixels(&mended), 0, "no error left once mended");
    assert!(reloaded(&s), "reloaded again");
    // The previous step's shader picked in the combo: the PASS was the exercise file's.
    // (In an exercise the list holds no answer: no step 5 or later.)
    hook.pick(&s, "Fragment Shader", "step04_ambient");
    let other = check(&s);
    assert!(
        other.starts_with("check: out of date: the window now draws")
            && other.contains("step04_ambient/shaders/fragment.glsl"),
        "{other}"
    );
    s.shot("5-other-shader");
}

/// The panel's pure red: its shader-error heading.
fn red_pixels(screen: &image::RgbImage) -> usize {
    (0..screen.height())
        .flat_map(|y| (0..400).map(move |x| (x, y)))
        .filter(|&(x, y)| {
            let [r, g, b] = screen.get_pixel(x, y).0;
            r > 200 && g < 60 && b < 60
        })
        .count()
}
