//! A model a centimetre wide in a real window: it opens framed, and the wheel and
//! right-drag over the 3D view bring it nearer, counted in the pixels it covers on a
//! screenshot of the screen. The mouse is the X server's own (xdotool's XTest, on an
//! Xvfb of the test's own), the window the student's program (`lab_step`, as step 5); the
//! OBJ is written here as a user would write one, in metres.

use std::time::Duration;

use lab_window::ui::PANEL_WIDTH;
use tests::display::{has_xdotool, lab_window, Display, Session};
use tests::scratch_dir;

/// The 3D view's size; the window adds the panel to its left.
const VIEW: [u32; 2] = [320, 240];

/// A cube 1 cm on a side about the origin, its faces wound outwards.
const CUBE_1CM: &str = "\
# 1 cm cube, in metres
v -0.005 -0.005 -0.005
v 0.005 -0.005 -0.005
v 0.005 0.005 -0.005
v -0.005 0.005 -0.005
v -0.005 -0.005 0.005
v 0.005 -0.005 0.005
v 0.005 0.005 0.005
v -0.005 0.005 0.005
f 1 4 3 2
f 5 6 7 8
f 1 2 6 5
f 4 8 7 3
f 2 3 7 6
f 1 5 8 4
";

/// The 3D view's pixels in a screenshot of the screen (the window sits at its top left).
fn view_of(screen: &image::RgbImage) -> image::RgbImage {
    image::imageops::crop_imm(screen, PANEL_WIDTH as u32, 0, VIEW[0], VIEW[1]).to_image()
}

/// How many of the view's pixels are not the background (`background`).
fn covered(view: &image::RgbImage, background: image::Rgb<u8>) -> usize {
    let differs =
        |p: &image::Rgb<u8>| (p.0.iter().zip(background.0)).any(|(&a, b)| a.abs_diff(b) > 12);
    view.pixels().filter(|p| differs(p)).count()
}

/// Presses the right button in the middle of the view and moves up by `dy` pixels, in
/// steps, as a hand drags.
fn right_drag_up(s: &Session, dy: i32) {
    let (x, y) = (
        PANEL_WIDTH as i32 + VIEW[0] as i32 / 2,
        VIEW[1] as i32 * 3 / 4,
    );
    let to = |y: i32| ["mousemove", "--sync", &x.to_string(), &y.to_string()].map(String::from);
    let run = |args: [String; 4]| s.xdotool(&args.each_ref().map(String::as_str));
    run(to(y));
    s.xdotool(&["mousedown", "3"]);
    for i in 1..=10 {
        run(to(y - dy * i / 10));
        std::thread::sleep(Duration::from_millis(20));
    }
    s.xdotool(&["mouseup", "3"]);
}

#[test]
fn a_one_centimetre_cube_opens_framed_and_the_wheel_and_right_drag_bring_it_near() {
    if !has_xdotool() {
        return;
    }
    let Some(display) = Display::xvfb() else {
        return Display::skip_without();
    };
    let dir = scratch_dir("window_zoom");
    let model = dir.join("cube_1cm.obj");
    std::fs::write(&model, CUBE_1CM).unwrap();
    let size = format!("{}x{}", PANEL_WIDTH as u32 + VIEW[0], VIEW[1]);
    let mut command = lab_window(
        env!("CARGO_BIN_EXE_lab_step"),
        5,
        ["--size", &size],
        &display,
    );
    command.arg("--model").arg(&model);
    let s = Session::start(command, &display, &dir);
    let area = (VIEW[0] * VIEW[1]) as usize;

    // The view's corner is background at the start: the cube is in the middle.
    let opened = view_of(&s.shot("1-opened"));
    let background = *opened.get_pixel(VIEW[0] - 1, VIEW[1] - 1);
    let at_start = covered(&opened, background);
    // At a distance of 1 (the old clamp) the cube is a dot of some 5 by 5 pixels here.
    assert!(
        at_start > area / 10,
        "the cube covers {at_start} of the view's {area} pixels when it opens: not framed"
    );

    // Three clicks of the wheel up (away from the user): nearer. winit hears each as
    // one notch or two (see window_keys.rs); either brings it nearer.
    let middle = [PANEL_WIDTH as u32 + VIEW[0] / 2, VIEW[1] / 2].map(|v| v.to_string());
    s.xdotool(&["mousemove", "--sync", &middle[0], &middle[1]]);
    for _ in 0..3 {
        s.xdotool(&["click", "4"]);
    }
    let wheeled = covered(&view_of(&s.shot("2-wheel-up")), background);
    assert!(
        wheeled > at_start + area / 20,
        "after the wheel the cube covers {wheeled} pixels, at the start {at_start}: not nearer"
    );

    // R puts the start view back; then a right-drag upwards brings it nearer too.
    s.key("r");
    let reset = covered(&view_of(&s.shot("3-reset")), background);
    assert_eq!(reset, at_start, "R shows the view the window opened with");
    right_drag_up(&s, 40);
    let dragged = covered(&view_of(&s.shot("4-right-drag-up")), background);
    assert!(
        dragged > at_start + area / 20,
        "after a right-drag up the cube covers {dragged} pixels, at the start {at_start}: \
         not nearer"
    );
    println!("pixels covered: {at_start} at the start, {wheeled} after the wheel, {dragged} after a right-drag, of {area}");
    drop(s);
}
