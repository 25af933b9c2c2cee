//! The window as a student uses it, by the X server's own mouse and keys (xdotool, on an
//! Xvfb of each test's own, never the user's display): an edit kept through a figure and
//! back, A/B, undo and redo, the resets, Esc closing a pop-up or leaving a field before
//! the window, the quit question, the lab's "33" typed, a clamped value said, controls
//! the shader does not read, and where a save goes. Each step is also a screenshot of
//! the whole screen, in target/test-scratch/<test>-step<N>/, to look at. The clicks are
//! at the panel's widgets where the window's test hook says they are (`tests::widgets`),
//! scrolled into view, in a 760×760 window at scale factor 1.

use std::path::{Path, PathBuf};
use std::time::Duration;

use tests::display::{has_xdotool, lab_window, Display, Session};
use tests::scratch_dir;
use tests::widgets::{Hook, Widget};

/// The window: the 400 px panel and a 3D view beside it.
const WINDOW: [u32; 2] = [760, 760];

/// The quit question's first button.
const SAVE_AND_QUIT: &str = "Save settings and quit";

/// The window of a step, its widgets found by the test hook (`tests::widgets`).
struct Window {
    s: Session,
    hook: Hook,
}

fn start(test: &str, step_number: &str) -> Option<(Display, Window)> {
    if !has_xdotool() {
        return None;
    }
    let Some(display) = Display::xvfb() else {
        Display::skip_without();
        return None;
    };
    let dir = scratch_dir(&format!("{test}-step{step_number}"));
    let size = format!("{}x{}", WINDOW[0], WINDOW[1]);
    let n = step_number.parse().expect("a step's number");
    let mut command = lab_window(
        env!("CARGO_BIN_EXE_lab_step"),
        n,
        ["--size", &size],
        &display,
    );
    let hook = Hook::on(&mut command, &dir, 1.0);
    let s = Session::start(command, &display, &dir);
    Some((display, Window { s, hook }))
}

impl Window {
    /// The specular exponent's number box, beside its slider.
    fn exponent_field(&self) -> Widget {
        let row = self.hook.row(&self.s, "Specular exponent", "SpinButton");
        row.last().expect("the exponent's box").clone()
    }

    /// The diffuse colour's three fields.
    fn diffuse_fields(&self) -> Vec<Widget> {
        self.hook.row(&self.s, "Diffuse (of 255)", "SpinButton")
    }

    /// Types `text` into the number field, as a student does: a click to edit it,
    /// select all, the text, Enter.
    fn type_into(&self, field: &Widget, text: &str) {
        self.hook.click(&self.s, field);
        self.s.key("ctrl+a");
        self.s.type_text(text);
        self.s.key("Return");
    }
}

/// F12's screenshot: the path it printed, and the settings written beside it.
fn f12(s: &Session) -> (PathBuf, toml::Table) {
    s.key("F12");
    let line = s.output_line(|l| l.starts_with("wrote "));
    let png = line["wrote ".len()..].split(" (").next().unwrap();
    let png = PathBuf::from(png);
    let settings = lab_scene::settings_file::read(&png.with_extension("toml")).unwrap();
    (png, settings)
}

fn main_sphere(settings: &toml::Table) -> &toml::Table {
    settings["materials"]["main_sphere"].as_table().unwrap()
}

fn exponent(settings: &toml::Table) -> f64 {
    main_sphere(settings)["specular_exponent"]
        .as_float()
        .unwrap()
}

#[test]
fn an_edit_survives_a_figure_and_undo_redo_and_esc_asks_before_losing_it() {
    let test = "an_edit_survives_a_figure_and_undo_redo_and_esc_asks_before_losing_it";
    let Some((_display, w)) = start(test, "6") else {
        return;
    };
    w.type_into(&w.exponent_field(), "10");
    let Window {
        s: mut session,
        hook,
    } = w;
    let (s, hook) = (&mut session, &hook);
    s.shot("1-exponent-10");
    assert_eq!(exponent(&f12(s).1), 10.0, "the typed exponent");

    // A figure, then "none": the student's 10, not the step's 55.
    hook.pick(s, "Figure", "xponent 1");
    s.shot("2-figure-exponent-1");
    assert_eq!(exponent(&f12(s).1), 1.0, "the figure's exponent");
    // A/B: the figure the lab compares it with, and back.
    let ab = hook.find(s, "Button", "A/B: ");
    hook.click(s, &ab);
    s.shot("2b-a-b-exponent-55");
    assert_eq!(exponent(&f12(s).1), 55.0, "A/B shows exponent 55");
    // At the same place, whatever the caption.
    hook.click(s, &ab);
    s.shot("2c-a-b-back");
    assert_eq!(exponent(&f12(s).1), 1.0, "A/B again comes back");
    hook.pick(s, "Figure", "none: your own settings");
    s.shot("3-back-to-none");
    assert_eq!(
        exponent(&f12(s).1),
        10.0,
        "none gives the student's own back"
    );

    // Undo and redo of the edit, with the keys: "none" gave back the student's own edits.
    s.click(700, 700); // the 3D view: away from the panel's fields
    s.key("ctrl+z");
    s.shot("4-undone");
    assert_eq!(exponent(&f12(s).1), 55.0, "Ctrl+Z undoes the edit");
    s.key("ctrl+shift+z");
    assert_eq!(exponent(&f12(s).1), 10.0, "Ctrl+Shift+Z redoes it");
    // Reset material puts the step's back; Undo brings the student's back again.
    hook.press(s, "Button", "Reset material");
    s.shot("4b-reset-material");
    assert_eq!(exponent(&f12(s).1), 55.0, "Reset material");
    s.click(700, 700);
    s.key("ctrl+z");
    assert_eq!(exponent(&f12(s).1), 10.0, "Ctrl+Z undoes the reset");

    // Esc with the colour picker open closes the picker, not the window.
    let picker = hook.row(s, "Diffuse (of 255)", "Unknown");
    hook.click(s, &picker[0]);
    let open = s.shot("5-picker-open");
    s.key("Escape");
    let closed = s.shot("6-picker-closed");
    assert!(
        s.child.try_wait().unwrap().is_none(),
        "Esc closed the window"
    );
    assert_ne!(open, closed, "Esc closes the picker");

    // Esc now, with the edit unsaved: the window asks; Esc again keeps working.
    s.key("Escape");
    let asking = s.shot("7-asks");
    assert!(
        s.child.try_wait().unwrap().is_none(),
        "it asks before quitting"
    );
    s.key("Escape");
    let working = s.shot("8-keep-working");
    assert_ne!(asking, working, "Esc closes the question");
    assert!(s.child.try_wait().unwrap().is_none());
    // Esc, then its "Save settings and quit": the edit is in the saved file.
    s.key("Escape");
    s.shot("9-asks-again");
    hook.click(s, &hook.find(s, "Button", SAVE_AND_QUIT));
    assert!(s.exits_within(Duration::from_secs(30)), "it quits");
    let saved = s.dir.join("saved/step06_normalized.toml");
    let saved = lab_scene::settings_file::read(&saved).expect("the settings were saved");
    assert_eq!(exponent(&saved), 10.0);
}

/// §8: "a low grey value ('33' for all components in the UI)": the fields take 0–255 of
/// the linear value, as the original's editor does, so 33 is 33/255.
#[test]
fn typing_the_labs_33_gives_the_labs_grey() {
    let Some((_display, w)) = start("typing_the_labs_33_gives_the_labs_grey", "6") else {
        return;
    };
    for field in w.diffuse_fields() {
        w.type_into(&field, "33");
    }
    for field in w.diffuse_fields() {
        assert!(
            field.name.starts_with("33 of 255"),
            "shown as typed: {field:?}"
        );
    }
    w.s.shot("diffuse-33");
    let (_, settings) = f12(&w.s);
    let diffuse = main_sphere(&settings)["diffuse"].as_array().unwrap();
    for c in diffuse {
        let c = c.as_float().unwrap();
        assert!((c - 33.0 / 255.0).abs() < 1e-6, "33 gives {c}, not 0.129");
    }
    // Esc while typing leaves the field (egui applies what was typed as it is typed), not
    // the window.
    let field = w.exponent_field();
    let Window {
        s: mut session,
        hook,
    } = w;
    let s = &mut session;
    hook.click(s, &field);
    s.key("ctrl+a");
    s.type_text("77");
    s.key("Escape");
    s.shot("esc-in-a-field");
    assert!(s.child.try_wait().unwrap().is_none(), "Esc in a field quit");
    assert_eq!(exponent(&f12(s).1), 77.0, "the value typed before Esc");
}

/// Save settings and F12 write under saved/ with a readable time, and say the full path.
#[test]
fn saves_go_to_the_ignored_folder_and_say_where() {
    let test = "saves_go_to_the_ignored_folder_and_say_where";
    let Some((_display, mut w)) = start(test, "5") else {
        return;
    };
    let (png, _) = f12(&w.s);
    let folder = w.s.dir.join("saved").canonicalize().unwrap();
    assert_eq!(png.parent(), Some(folder.as_path()), "{}", png.display());
    let name = png.file_name().unwrap().to_string_lossy().into_owned();
    // step05_specular-2026-12-17_18-31-02.png
    let time = name
        .strip_prefix("step05_specular-")
        .and_then(|t| t.strip_suffix(".png"))
        .unwrap_or_else(|| panic!("{name}"));
    assert!(
        time.len() == 19 && time.as_bytes()[10] == b'_' && time.as_bytes()[4] == b'-',
        "a date and time in the name, not {time}"
    );
    w.s.shot("1-before-save");
    w.hook.press(&w.s, "Button", "Save settings");
    w.s.shot("2-saved");
    let line = w.s.output_line(|l| l.starts_with("saved "));
    let saved = folder.join("step05_specular.toml");
    assert_eq!(Path::new(&line["saved ".len()..]), saved, "{line}");
    assert!(saved.is_file());
    w.s.key("Escape");
    assert!(
        w.s.exits_within(Duration::from_secs(30)),
        "nothing unsaved: Esc quits"
    );
}

/// §2's shader reads no diffuse colour, ambient light or cube map: their controls are
/// dimmed and marked "not read" (step 5 reads the diffuse colour: the same field there
/// is drawn as usual).
#[test]
fn a_control_the_shader_does_not_read_is_dimmed() {
    let test = "a_control_the_shader_does_not_read_is_dimmed";
    let field = |step_number: &str| {
        let (_display, w) = start(test, step_number)?;
        let first = w.diffuse_fields()[0].clone();
        let screen = w.s.shot("panel");
        // The diffuse colour's first number field, just inside its left edge.
        let (_, y) = first.centre(1.0);
        Some(screen.get_pixel(first.rect[0] as u32 + 3, y as u32).0)
    };
    let Some(read) = field("5") else {
        return;
    };
    let not_read = field("2").unwrap();
    assert!(
        not_read[0] + 8 < read[0],
        "the field is dimmed in step 2 ({not_read:?}) against step 5 ({read:?})"
    );
}

/// Yellow text (the panel's notes) in the panel's rows from `top` to `bottom`.
fn yellow_pixels(screen: &image::RgbImage, top: u32, bottom: u32) -> usize {
    (top..bottom)
        .flat_map(|y| (0..400).map(move |x| (x, y)))
        .filter(|&(x, y)| {
            let [r, g, b] = screen.get_pixel(x, y).0;
            r > 180 && g > 180 && b < 90
        })
        .count()
}

/// An exponent of -5 or "abc" does not become 0 without a word: the panel says what
/// it did with it under the field (0 itself is in the rule's range, `limits.rs`).
#[test]
fn a_clamped_value_is_said() {
    let Some((_display, w)) = start("a_clamped_value_is_said", "6") else {
        return;
    };
    let field = w.exponent_field();
    let s = &w.s;
    let below = field.rect[3] as u32;
    assert_eq!(yellow_pixels(&s.shot("1-start"), below, below + 16), 0);
    // xdotool would take "-5" for an option of its own: the minus key, then 5.
    w.hook.click(s, &field);
    s.key("ctrl+a");
    s.key("minus");
    s.type_text("5");
    s.key("Return");
    let clamped = s.shot("2-typed-minus-5");
    assert_eq!(exponent(&f12(s).1), 0.0, "-5 is clamped to 0");
    assert!(
        yellow_pixels(&clamped, below, below + 16) > 50,
        "a note under the exponent says it was clamped"
    );
    let note = "-5 is below the lowest value, so it was clamped to 0";
    let label = w.hook.find(s, "Label", note);
    assert!(
        label.rect[2] <= 392.0,
        "the note is whole, inside the panel: {label:?}"
    );
    w.type_into(&field, "abc");
    s.shot("3-typed-abc");
    assert_eq!(exponent(&f12(s).1), 0.0, "abc leaves it as it was");
}
