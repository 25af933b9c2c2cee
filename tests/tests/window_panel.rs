//! The panel at any size, as a student meets it: under Xvfb at 640×360 and larger, at
//! scale factors 1, 1.5 and 2, the test hook (`SHADING_LAB_DUMP_WIDGETS`, on `lab_step`)
//! says where egui drew each widget. No two overlap, and each can be scrolled into view (Page
//! Down, the wheel, the scroll bar) and used there. Screenshots of the whole screen go to
//! target/test-scratch/<test>/, to look at.

use std::path::Path;
use std::process::Command;

use tests::display::{has_xdotool, Display, Session};
use tests::scratch_dir;
use tests::widgets::{Hook, Widget, Widgets, PANEL_WIDTH};

/// The panel's width in points.
const PANEL: f32 = PANEL_WIDTH;

/// A step's window with the hook on.
struct Panel {
    s: Session,
    hook: Hook,
}

impl Panel {
    fn open(step: u32, scale: &str, args: &[&str], display: &Display, dir: &Path) -> Panel {
        let mut command = Command::new(env!("CARGO_BIN_EXE_lab_step"));
        command
            .env("SHADING_LAB_TEST_STEP", step.to_string())
            .env("DISPLAY", &display.name)
            .env("WINIT_X11_SCALE_FACTOR", scale)
            .env("SHADING_LAB_EXERCISES", dir.join("exercises"))
            .args(args);
        let hook = Hook::on(&mut command, dir, scale.parse().unwrap());
        let s = Session::start(command, display, dir);
        Panel { s, hook }
    }

    fn widgets(&self) -> Widgets {
        self.hook.widgets(&self.s)
    }

    fn find(&self, role: &str, name: &str) -> Widget {
        self.hook.find(&self.s, role, name)
    }

    fn click(&self, widget: &Widget) {
        self.hook.click(&self.s, widget)
    }

    /// The panel's visible part, in points.
    fn view(&self, widgets: &Widgets) -> [f32; 4] {
        [0.0, 0.0, PANEL, widgets.window[1]]
    }
}

/// Where a widget of the first frame is in a later one: the same role and name, the same
/// column, moved by as much as the panel's first widget (the title) was scrolled.
fn in_view_somewhere(first: &Widgets, frames: &[Widgets]) -> Vec<Widget> {
    let panel = first.panel(PANEL);
    let title = panel[0].clone();
    let mut never = Vec::new();
    for widget in &panel {
        let seen = frames.iter().any(|frame| {
            let Some(now) =
                (frame.list.iter()).find(|w| w.role == title.role && w.name == title.name)
            else {
                return false;
            };
            let shift = now.rect[1] - title.rect[1];
            let [x0, y0, x1, y1] = widget.rect;
            let moved = Widget {
                rect: [x0, y0 + shift, x1, y1 + shift],
                ..widget.clone()
            };
            moved.inside([0.0, 0.0, PANEL - 8.0, frame.window[1]])
        });
        if !seen {
            never.push(widget.clone());
        }
    }
    never
}

/// The widgets at each Page Down from the top until the bottom, checking at each that
/// no two overlap.
fn page_through(p: &Panel, shots: &str) -> Vec<Widgets> {
    p.s.key("Home");
    let mut frames: Vec<Widgets> = Vec::new();
    for page in 0..60 {
        let widgets = p.widgets();
        let overlapping = widgets.overlapping(PANEL);
        if !overlapping.is_empty() {
            p.s.shot(&format!("{shots}-overlap"));
        }
        assert!(
            overlapping.is_empty(),
            "{shots}: widgets overlap: {overlapping:#?}"
        );
        if frames
            .last()
            .is_some_and(|last| last.list.len() == widgets.list.len() && same(last, &widgets))
        {
            return frames;
        }
        if page < 3 {
            p.s.shot(&format!("{shots}-page-{page}"));
        }
        frames.push(widgets);
        p.s.key("Next");
    }
    panic!("{shots}: Page Down never reaches the bottom");
}

fn same(a: &Widgets, b: &Widgets) -> bool {
    let mut a: Vec<_> = a
        .list
        .iter()
        .map(|w| (w.rect.map(f32::to_bits), &w.name))
        .collect();
    let mut b: Vec<_> = b
        .list
        .iter()
        .map(|w| (w.rect.map(f32::to_bits), &w.name))
        .collect();
    a.sort();
    b.sort();
    a == b
}

/// The panel at a size and scale: no overlap, every widget within the panel's width
/// and reached by Page Down.
fn check_size(display: &Display, dir: &Path, step: u32, scale: &str, args: &[&str]) {
    let name = format!("step{step}-scale{scale}-{}", args.join(" "));
    let p = Panel::open(step, scale, args, display, dir);
    if args.contains(&"--exercise") {
        // The verdict comes after the first frame, and makes the check's part taller.
        p.s.error_line(|l| l.starts_with("check: "));
    }
    // The thumbnails and the cube map come after the first frame, and move rows down.
    p.s.settle();
    let first = p.widgets();
    let frames = page_through(&p, &name.replace(' ', "_"));
    let never = in_view_somewhere(&first, &frames);
    assert!(never.is_empty(), "{name}: never wholly in view: {never:#?}");
    assert!(
        frames.len() > 1 || first.window[1] >= 900.0,
        "{name}: a window {} points tall holds the whole panel?",
        first.window[1]
    );
}

#[test]
fn no_two_widgets_overlap_and_each_can_be_scrolled_into_view_at_every_size() {
    if !has_xdotool() {
        return;
    }
    let Some(display) = Display::xvfb() else {
        return Display::skip_without();
    };
    let dir = scratch_dir("no_two_widgets_overlap_and_each_can_be_scrolled_into_view");
    std::fs::create_dir_all(dir.join("exercises")).unwrap();
    for scale in ["1", "1.5", "2"] {
        check_size(&display, &dir, 5, scale, &["--size", "640x360"]);
    }
    check_size(&display, &dir, 9, "1", &["--size", "1280x720"]);
    // With the exercise check open, whose verdict is long.
    check_size(&display, &dir, 5, "2", &["--exercise", "--size", "640x360"]);
    check_size(&display, &dir, 5, "1", &["--exercise", "--size", "960x640"]);
}

#[test]
fn the_wheel_the_bar_and_the_keys_scroll_and_save_is_reached_and_used() {
    if !has_xdotool() {
        return;
    }
    let Some(display) = Display::xvfb() else {
        return Display::skip_without();
    };
    let dir = scratch_dir("the_wheel_the_bar_and_the_keys_scroll_and_save_is_reached");
    let p = Panel::open(5, "2", &["--size", "640x360"], &display, &dir);
    let top = |p: &Panel| p.widgets().panel(PANEL)[0].rect[1];
    let start = top(&p);
    // The wheel over the panel.
    p.s.xdotool(&["mousemove", "--sync", "200", "300"]);
    p.s.xdotool(&["click", "5"]);
    p.s.settle();
    let wheeled = top(&p);
    assert!(
        wheeled < start - 10.0,
        "the wheel scrolls: {start} → {wheeled}"
    );
    // The scroll bar, dragged down.
    p.s.key("Home");
    let bar = p.find("ScrollBar", "");
    let (x, y) = (
        bar.centre(p.hook.scale).0,
        (bar.rect[1] * p.hook.scale) as i32 + 20,
    );
    let to = |y: i32| {
        p.s.xdotool(&["mousemove", "--sync", &x.to_string(), &y.to_string()])
    };
    to(y);
    p.s.settle();
    p.s.xdotool(&["mousedown", "1"]);
    p.s.settle();
    for step in 1..=6 {
        to(y + 20 * step);
        p.s.settle();
    }
    p.s.xdotool(&["mouseup", "1"]);
    p.s.settle();
    let dragged = top(&p);
    assert!(
        dragged < start - 10.0,
        "dragging the bar scrolls: {start} → {dragged}"
    );
    // Tab from control to control: the panel follows the focus.
    p.s.key("Home");
    for _ in 0..40 {
        p.s.key("Tab");
    }
    let tabbed = top(&p);
    assert!(
        tabbed < start - 10.0,
        "Tab scrolls to the focus: {start} → {tabbed}"
    );
    // End: Save settings in view, and it saves.
    p.s.key("End");
    let widgets = p.widgets();
    let save = widgets
        .find("Button", "Save settings")
        .expect("Save settings")
        .clone();
    assert!(
        save.inside(p.view(&widgets)),
        "End shows Save settings: {save:?}"
    );
    p.s.shot("end");
    p.click(&save);
    let saved = p.s.output_line(|l| l.starts_with("saved "));
    assert!(saved.ends_with("saved/step05_specular.toml"), "{saved}");
    assert!(dir.join("saved/step05_specular.toml").exists());
}

#[test]
fn at_scale_factor_2_the_first_window_fits_the_screen() {
    if !has_xdotool() {
        return;
    }
    let Some(display) = Display::xvfb() else {
        return Display::skip_without();
    };
    let dir = scratch_dir("at_scale_factor_2_the_first_window_fits_the_screen");
    // Xvfb's screen is 1280×800: the lab's 960×640 at scale 2 would be 1920×1280.
    let p = Panel::open(4, "2", &[], &display, &dir);
    let [width, height] = p.widgets().window;
    assert!(
        width * 2.0 <= 1280.0 && height * 2.0 <= 800.0 && width >= PANEL,
        "{width}×{height} points at scale 2"
    );
    drop(p);
    let p = Panel::open(4, "1", &[], &display, &dir);
    assert_eq!(
        p.widgets().window,
        [960.0, 640.0],
        "the lab's size where it fits"
    );
}
