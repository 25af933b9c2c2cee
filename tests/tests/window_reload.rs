//! A student's save in the real window: the file saved in place, the new program built
//! and drawn, its phases marked in order for the bench, and the NaN count of a reloaded
//! program, which waits until the saves pause, still said.

use std::process::Command;

use tests::display::{has_xdotool, Display, Session};
use tests::{scratch_dir, step};

#[test]
fn a_saved_nan_shader_is_drawn_then_its_nan_pixels_are_said() {
    if !has_xdotool() {
        return;
    }
    let Some(display) = Display::xvfb() else {
        return Display::skip_without();
    };
    let dir = scratch_dir("a_saved_nan_shader_is_drawn_then_its_nan_pixels_are_said");
    let source = std::fs::read_to_string(step(1).fragment_shader).unwrap();
    let shader = dir.join("mine.glsl");
    std::fs::write(&shader, &source).unwrap();
    let mut command = Command::new(env!("CARGO_BIN_EXE_lab_step"));
    command
        .env("SHADING_LAB_TEST_STEP", "1")
        .env("SHADING_LAB_MARK_RELOAD", "1")
        .env("DISPLAY", &display.name)
        .args(["--size", "560x160", "--fragment-shader"])
        .arg(&shader);
    let mut s = Session::start(command, &display, &dir);

    // A student's sqrt of a negative number, saved in place (open, truncate, write).
    let nan = source.replace(
        "fragmentColor = vec4(",
        "fragmentColor = vec4(sqrt(-1.0 - v2f_texCoord.x)) + vec4(",
    );
    assert_ne!(
        nan, source,
        "step 1's shader has no `fragmentColor = vec4(`"
    );
    std::fs::write(&shader, nan).unwrap();

    // The phases, in the order the bench reads them, each at its time or later.
    let mut last = 0u128;
    for phase in [
        "seen",
        "read",
        "preprocessed",
        "compiled",
        "linked",
        "built",
    ] {
        let line = s.error_line(|l| l.starts_with(&format!("reload phase {phase} ")));
        let micros: u128 = line.rsplit(' ').next().unwrap().parse().unwrap();
        assert!(
            micros >= last,
            "{phase} before the phase ahead of it: {line}"
        );
        last = micros;
    }
    let loaded = s.error_line(|l| l.starts_with("Reloaded shader"));
    assert_eq!(
        loaded,
        format!("Reloaded shader, ok! ({})", shader.display())
    );
    // The count comes once the saves pause, for the new program.
    let warning = s.error_line(|l| l.contains("pixels are NaN or infinite"));
    let count: u64 = (warning.strip_prefix("warning: "))
        .and_then(|rest| rest.split(' ').next()?.parse().ok())
        .unwrap_or_else(|| panic!("no count of pixels: {warning}"));
    assert!(count > 0, "{warning}");

    // A broken save keeps the new program drawing, and says so: the file, line and
    // column of the compiler's error, then what the window does about it.
    std::fs::write(&shader, "void main() {").unwrap();
    let error = s.error_line(|l| l.starts_with("error: "));
    assert_eq!(
        error,
        format!(
            "error: {}:1:14: error: syntax error, unexpected end of file",
            shader.display()
        )
    );
    let kept = s.error_line(|_| true);
    assert_eq!(kept, "(keeping the last good shader)");
    s.key("Escape");
    let _ = s.exits_within(std::time::Duration::from_secs(10));
}
