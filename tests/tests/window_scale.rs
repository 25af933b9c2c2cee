//! High-DPI: the window is sized in logical pixels, so at a scale factor of 2 the panel
//! and the 3D view keep their shares, and `--window-capture` holds the view's physical
//! pixels. The window runs under Xvfb with `WINIT_X11_SCALE_FACTOR`, in a child process
//! (this test binary again: a process has one event loop).

use common::Options;
use lab_scene::cli::Size;
use lab_testkit::PANEL_WIDTH;
use tests::display::{window_child, Display};
use tests::{scratch_dir, step};

const CHILD: &str = "SHADING_LAB_TEST_WINDOW_SCALE";
/// The window in logical pixels: the 400-point panel and a 320×240 view.
const WINDOW: [u32; 2] = [720, 240];

#[test]
fn at_scale_factor_2_the_view_keeps_its_share_and_the_capture_is_physical() {
    if let Some(capture) = std::env::var_os(CHILD) {
        let options = Options {
            size: Some(Size {
                width: WINDOW[0],
                height: WINDOW[1],
            }),
            frames: Some(3),
            window_capture: Some(capture.into()),
            ..Options::default()
        };
        common::run_with(step(4), options).expect("the window runs");
        return;
    }
    let Some(display) = Display::find() else {
        return Display::skip_without();
    };
    let dir = scratch_dir("window_scale");
    for scale in [1, 2] {
        let capture = dir.join(format!("capture-{scale}.png"));
        let test = "at_scale_factor_2_the_view_keeps_its_share_and_the_capture_is_physical";
        let output = window_child(test, (CHILD, capture.as_os_str()), &display)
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
