//! A shader that writes NaN in the real window: the screen shows such pixels black, so
//! the window counts them once for each new program and says so.

use common::Options;
use lab_scene::cli::Size;
use tests::display::{window_child, Display};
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
    let child = ("SHADING_LAB_NAN_WINDOW", shader.as_os_str());
    let output = window_child("the_nan_window", child, &display)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(output.status.success(), "{stderr}");
    assert!(stderr.contains("pixels are NaN or infinite"), "{stderr}");
    // Once, for the one program, not on every frame.
    assert_eq!(
        stderr.matches("pixels are NaN or infinite").count(),
        1,
        "{stderr}"
    );
}

/// The child of the test above: the window on the NaN shader for a few frames.
#[test]
fn the_nan_window() {
    let Some(shader) = std::env::var_os("SHADING_LAB_NAN_WINDOW") else {
        return; // run by the test above only
    };
    let options = Options {
        size: Some(Size {
            width: 560,
            height: 160,
        }),
        frames: Some(5),
        fragment_shader: Some(shader.into()),
        ..Options::default()
    };
    common::run_with(step(1), options).unwrap();
}
