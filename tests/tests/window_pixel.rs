//! One pixel, term by term, in the window: a click on the 3D view (no drag) pins a pixel
//! and the window shows its terms; a drag pins nothing; a click on the marker unpins.
//! The window prints a new pin's values on stdout in `--probe`'s format, which these
//! tests read; the mouse is the X server's own (xdotool, under an Xvfb of the test's
//! own), at scale factors 1 and 2. And headless: the window's reference thread and its
//! GPU read give what `--probe` gives.

use std::time::Duration;

use common::Options;
use lab_check::exercise::references::MAX_CODES;
use lab_check::probe::{gpu_at, reference_at, TextureCache};
use lab_render::headless::HeadlessContext;
use lab_render::Lab;
use lab_window::ui::PANEL_WIDTH;
use lab_window::window::pinned::{GpuPixel, ReferenceWorker, Request};
use tests::display::{capture_screen, has_xdotool, lab_window, Display, Session};
use tests::{scratch_dir, step};

/// The window in logical pixels: the 400-point panel and a 200×320 view.
const WINDOW: [u32; 2] = [600, 320];

/// The lines the window printed for one pin, from `material = ` to its last line; on a
/// surface, then the running shader's variables there, to the line that names the first
/// that differs.
fn pinned_lines(s: &Session) -> Vec<String> {
    s.output_line(|l| l == "pinned pixel:");
    let mut lines = Vec::new();
    loop {
        let line = s.output_line(|_| true);
        let last = line.starts_with("difference = ")
            || (line.starts_with("screen = ") && lines.iter().any(|l| l == "material = none"));
        lines.push(line);
        if last {
            break;
        }
    }
    if lines.iter().any(|l| l.starts_with("difference = ")) {
        assert_eq!(s.output_line(|_| true), "your shader's variables:");
        loop {
            let line = s.output_line(|_| true);
            let last = line.starts_with("first differing: ");
            lines.push(line);
            if last {
                break;
            }
        }
    }
    lines
}

fn value<'a>(lines: &'a [String], name: &str) -> &'a str {
    let prefix = format!("{name} = ");
    (lines.iter())
        .find_map(|l| l.strip_prefix(&prefix))
        .unwrap_or_else(|| panic!("no {name} in {lines:?}"))
}

/// "(12, 34, 56)" as numbers.
fn code(text: &str) -> [u8; 3] {
    let parts: Vec<u8> = (text.trim_matches(['(', ')']).split(", "))
        .map(|n| n.parse().unwrap())
        .collect();
    [parts[0], parts[1], parts[2]]
}

/// Where things are in the window at a scale factor, in physical pixels.
#[derive(Clone, Copy)]
struct Layout {
    scale: i32,
    /// The panel's width: where the 3D view starts.
    panel: i32,
    view: [i32; 2],
    /// The middle of the 3D view, in the window.
    centre: (i32, i32),
}

impl Layout {
    fn at_scale(scale: i32) -> Layout {
        let panel = PANEL_WIDTH as i32 * scale;
        let view = [
            (WINDOW[0] as i32 - PANEL_WIDTH as i32) * scale,
            WINDOW[1] as i32 * scale,
        ];
        let centre = (panel + view[0] / 2, view[1] / 2);
        Layout {
            scale,
            panel,
            view,
            centre,
        }
    }
}

/// A drag over the ball orbits and pins nothing: the next pin printed is the
/// background's click after it.
fn assert_a_drag_pins_nothing(s: &Session, layout: Layout) {
    let Layout {
        scale,
        panel,
        centre,
        ..
    } = layout;
    s.xdotool(&[
        "mousemove",
        "--sync",
        &centre.0.to_string(),
        &centre.1.to_string(),
    ]);
    s.xdotool(&["mousedown", "1"]);
    for i in 1..=6 {
        let (x, y) = (centre.0 + 5 * i, centre.1 + 2 * i);
        s.xdotool(&["mousemove", "--sync", &x.to_string(), &y.to_string()]);
        std::thread::sleep(Duration::from_millis(20));
    }
    s.xdotool(&["mouseup", "1"]);
    s.settle();
    s.click(panel + 3 * scale, 3 * scale);
    let background = pinned_lines(s);
    assert_eq!(
        value(&background, "material"),
        "none",
        "at scale {scale}, a drag pins nothing and the corner is background: {background:?}"
    );
    assert_eq!(
        value(&background, "pixel"),
        format!("({}, {})", 3 * scale, 3 * scale)
    );
}

/// The ball's middle: its material, the GPU's values next to the reference's, and the
/// screen's colour as the X server shows it; returns the material.
fn assert_the_balls_terms(s: &Session, layout: Layout) -> String {
    let Layout {
        scale,
        view,
        centre,
        ..
    } = layout;
    s.click(centre.0, centre.1);
    let ball = pinned_lines(s);
    let material = value(&ball, "material");
    assert!(
        ["main_sphere", "inner_sphere"].contains(&material),
        "at scale {scale} the view's middle is the ball: {ball:?}"
    );
    let want = format!("({}, {})", view[0] / 2, view[1] / 2);
    assert_eq!(value(&ball, "pixel"), want, "the pixel under the pointer");
    for name in [
        "viewSpaceDirToEye",
        "halfVector",
        "specularIntensity",
        "fragmentColor",
    ] {
        value(&ball, name); // step 5's terms, by their GLSL names
    }
    // The step's own shader's variables, read from the GPU, agree with the answer's.
    let first = ball.last().unwrap();
    assert!(
        first.starts_with("first differing: none: your 11 variables"),
        "{ball:?}"
    );
    let yours = ball.iter().filter(|l| l.starts_with("line ")).count();
    assert_eq!(yours, 11, "step 5 declares 11 locals: {ball:?}");
    let difference = value(&ball, "difference");
    let off: u8 = difference.split(' ').next().unwrap().parse().unwrap();
    assert!(
        off <= MAX_CODES,
        "the screen is the reference's colour: {ball:?}"
    );
    // What it says is on screen is what the X server shows there: the marker leaves
    // the pixel itself alone.
    let screen = capture_screen(&s.display).expect("the screen can be read");
    let shown = screen.get_pixel(centre.0 as u32, centre.1 as u32).0;
    assert_eq!(
        code(value(&ball, "screen")),
        shown,
        "at scale {scale}: {ball:?}"
    );
    material.to_string()
}

/// A click on the marker unpins (nothing printed); another click pins again.
fn assert_a_click_on_the_marker_unpins(s: &Session, layout: Layout, material: &str) {
    let centre = layout.centre;
    s.click(centre.0, centre.1);
    std::thread::sleep(Duration::from_millis(500));
    s.settle();
    let printed: Vec<String> = s.output.try_iter().collect();
    assert!(
        printed.is_empty(),
        "a click on the marker unpins: {printed:?}"
    );
    s.click(centre.0, centre.1);
    assert_eq!(value(&pinned_lines(s), "material"), material);
}

#[test]
fn a_click_pins_a_pixel_and_shows_its_terms_and_a_drag_pins_nothing() {
    if !has_xdotool() {
        return;
    }
    for scale in [1, 2] {
        let Some(display) = Display::xvfb() else {
            return Display::skip_without();
        };
        let dir = scratch_dir(&format!("window_pixel-scale{scale}"));
        let size = format!("{}x{}", WINDOW[0], WINDOW[1]);
        let mut command = lab_window(
            env!("CARGO_BIN_EXE_lab_step"),
            5,
            ["--size", &size],
            &display,
        );
        command.env("WINIT_X11_SCALE_FACTOR", scale.to_string());
        let s = Session::start(command, &display, &dir);
        let layout = Layout::at_scale(scale);
        assert_a_drag_pins_nothing(&s, layout);
        let material = assert_the_balls_terms(&s, layout);
        // The panel scrolled to its foot, the Pixel section, to look at.
        s.xdotool(&[
            "mousemove",
            "--sync",
            &(100 * scale).to_string(),
            &(180 * scale).to_string(),
        ]);
        s.xdotool(&["click", "--repeat", "20", "--delay", "30", "5"]);
        s.shot(&format!("pinned-at-scale-{scale}"));
        assert_a_click_on_the_marker_unpins(&s, layout, &material);
        drop(s);
    }
}

/// The window's reference thread and its GPU read give, at a pixel, what `--probe`
/// gives there (a whole-frame target, the reference on the calling thread).
#[test]
fn the_windows_pixel_values_are_the_probes() {
    let context = HeadlessContext::new().unwrap();
    let gl = &context.gl;
    for n in [2, 5, 9] {
        let mut lab = Lab::new(gl, step(n), &Options::with_size(200, 150)).unwrap();
        let size = lab.settings.size;
        let worker = ReferenceWorker::start(|| {});
        let mut gpu_pixel = GpuPixel::default();
        let data = std::sync::Arc::new(lab.model.data.clone());
        let mut cache = TextureCache::default();
        for (generation, pixel) in [[100, 75], [0, 0], [199, 149], [60, 40], [130, 100]]
            .into_iter()
            .enumerate()
        {
            let generation = generation as u64 + 1;
            worker.ask(Request {
                generation,
                data: data.clone(),
                settings: lab.settings.clone(),
                step: n,
                pixel,
            });
            let answer = worker
                .wait_for(generation, Duration::from_secs(60))
                .unwrap();
            let want = reference_at(&lab, size, pixel, &mut cache).unwrap();
            let got = answer.probe.unwrap();
            assert_eq!(
                format!("{got:?}"),
                format!("{want:?}"),
                "step {n} {pixel:?}"
            );
            let (float, _) = gpu_at(gl, &mut lab, size, pixel).unwrap();
            let one = gpu_pixel.read(gl, &mut lab, size, pixel).unwrap();
            assert_eq!(
                one, float,
                "step {n} at {pixel:?}: the window's read is the probe's"
            );
        }
    }
}
