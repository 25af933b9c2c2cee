//! A shader that writes NaN in the real window: the screen shows such pixels black, so
//! the window counts them once for each new program and says so. The window is the
//! student's program (`lab_step`, as step 1), on the display.

use tests::display::{lab_window, Display};
use tests::{scratch_dir, step};

#[test]
fn a_window_says_when_its_shader_writes_nan() {
    let Some(display) = Display::find() else {
        return Display::skip_without();
    };
    let dir = scratch_dir("window_nan");
    let source = std::fs::read_to_string(step(1).fragment_shader).unwrap();
    // A student's sqrt of a negative number, on the whole surface.
    let nan = source.replace(
        "fragmentColor = vec4(",
        "fragmentColor = vec4(sqrt(-1.0 - v2f_texCoord.x)) + vec4(",
    );
    assert_ne!(
        nan, source,
        "step 1's shader has no `fragmentColor = vec4(`"
    );
    let shader = dir.join("nan.glsl");
    std::fs::write(&shader, nan).unwrap();
    // A 160×160 view beside the 400-point panel, for a few frames.
    let args = ["--size", "560x160", "--frames", "5", "--fragment-shader"];
    let output = lab_window(env!("CARGO_BIN_EXE_lab_step"), 1, args, &display)
        .arg(&shader)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(output.status.success(), "{stderr}");
    // Once, for the one program, not on every frame: the whole line, the count of the
    // view's 160×160 pixels.
    let warnings: Vec<&str> = (stderr.lines())
        .filter(|l| l.starts_with("warning: "))
        .collect();
    let [warning] = warnings[..] else {
        panic!("not one warning:\n{stderr}");
    };
    let count: usize = (warning.strip_prefix("warning: "))
        .and_then(|rest| {
            rest.strip_suffix(
                " of 25600 pixels are NaN or infinite (a division by zero, or a pow, sqrt or \
                 log of a negative number, in the shader?); they are black in the image",
            )
        })
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("not the NaN warning for the 160x160 view: {warning}"));
    assert!(count > 0 && count < 25600, "{warning}");
}
