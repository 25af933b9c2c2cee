//! High-DPI: the window is sized in logical pixels, so at a scale factor of 2 the panel
//! and the 3D view keep their shares, and `--window-capture` holds the view's physical
//! pixels. The window is the student's program (`lab_step`, as step 4) under Xvfb with
//! `WINIT_X11_SCALE_FACTOR`.

use lab_window::ui::PANEL_WIDTH;
use tests::display::{lab_window, Display};
use tests::scratch_dir;

/// The window in logical pixels: the 400-point panel and a 320×240 view.
const WINDOW: [u32; 2] = [720, 240];

#[test]
fn at_scale_factor_2_the_view_keeps_its_share_and_the_capture_is_physical() {
    let Some(display) = Display::find() else {
        return Display::skip_without();
    };
    let dir = scratch_dir("window_scale");
    let size = format!("{}x{}", WINDOW[0], WINDOW[1]);
    for scale in [1, 2] {
        let capture = dir.join(format!("capture-{scale}.png"));
        let args = ["--size", &size, "--frames", "3", "--window-capture"];
        let output = lab_window(env!("CARGO_BIN_EXE_lab_step"), 4, args, &display)
            .arg(&capture)
            .env("WINIT_X11_SCALE_FACTOR", scale.to_string())
            .output()
            .unwrap();
        assert!(
            output.status.success(),
            "the window at scale {scale}: {}",
            String::from_utf8_lossy(&output.stderr)
        );
        let image = image::open(&capture).unwrap();
        let view = [(WINDOW[0] - PANEL_WIDTH as u32) * scale, WINDOW[1] * scale];
        assert_eq!(
            [image.width(), image.height()],
            view,
            "at scale factor {scale} the 3D view is {view:?} physical pixels"
        );
    }
}
