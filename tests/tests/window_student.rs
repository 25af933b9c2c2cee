//! The window as a student uses it, by the X server's own mouse and keys (xdotool, on an
//! Xvfb of each test's own, never the user's display): an edit kept through a figure and
//! back, A/B, undo and redo, the resets, Esc closing a pop-up or leaving a field before
//! the window, the quit question, the lab's "33" typed, a clamped value said, controls
//! the shader does not read, and where a save goes. Each step is also a screenshot of
//! the whole screen, in target/test-scratch/<test>-step<N>/, to look at. The clicks are
//! at the panel's widgets in a 760×760 window at scale factor 1 (egui's layout there
//! does not vary).

use std::path::{Path, PathBuf};
use std::time::Duration;

use common::cli::Size;
use common::Options;
use tests::display::{has_xdotool, window_child, Display, Session};
use tests::{scratch_dir, step};

const CHILD: &str = "SHADING_LAB_TEST_WINDOW_STUDENT";
/// The window: the 400 px panel and a 3D view beside it.
const WINDOW: [u32; 2] = [760, 760];

// Where the panel's widgets are in the window (step 6, the shader ball).
const FIGURE_COMBO: (i32, i32) = (135, 36);
const FIGURE_NONE: (i32, i32) = (92, 63);
const FIGURE_EXPONENT_1: (i32, i32) = (110, 86);
/// The A/B button under a figure's caption of one line, and of two.
const AB_BUTTON: (i32, i32) = (120, 72);
const AB_BUTTON_UNDER_TWO_LINES: (i32, i32) = (120, 84);
const EXPONENT_FIELD: (i32, i32) = (153, 624);
const DIFFUSE_BUTTON: (i32, i32) = (45, 532);
const DIFFUSE_FIELDS: [(i32, i32); 3] = [(98, 532), (150, 532), (198, 532)];
const RESET_MATERIAL: (i32, i32) = (76, 647);
const SAVE_SETTINGS: (i32, i32) = (349, 723);
/// The quit question's first button, in the middle of the window.
const SAVE_AND_QUIT: (i32, i32) = (172, 409);

/// The child: step N (the variable's value) in a window.
fn child_window(step_number: &str) {
    let options = Options {
        size: Some(Size {
            width: WINDOW[0],
            height: WINDOW[1],
        }),
        ..Options::default()
    };
    common::run_with(step(step_number.parse().unwrap()), options).expect("the window runs");
}

fn start(test: &str, step_number: &str) -> Option<(Display, Session)> {
    if !has_xdotool() {
        return None;
    }
    let Some(display) = Display::xvfb() else {
        Display::skip_without();
        return None;
    };
    let dir = scratch_dir(&format!("{test}-step{step_number}"));
    let command = window_child(test, (CHILD, step_number.as_ref()), &display);
    let session = Session::start(command, &display, &dir);
    Some((display, session))
}

/// Types `text` into the number field at `at`, as a student does: a click to edit it,
/// select all, the text, Enter.
fn type_into(s: &Session, at: (i32, i32), text: &str) {
    s.click(at.0, at.1);
    s.key("ctrl+a");
    s.type_text(text);
    s.key("Return");
}

/// F12's screenshot: the path it printed, and the settings written beside it.
fn f12(s: &Session) -> (PathBuf, toml::Table) {
    s.key("F12");
    let line = s.output_line(|l| l.starts_with("wrote "));
    let png = line["wrote ".len()..].split(" (").next().unwrap();
    let png = PathBuf::from(png);
    let settings = common::settings_file::read(&png.with_extension("toml")).unwrap();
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
    if let Some(n) = std::env::var_os(CHILD) {
        return child_window(&n.to_string_lossy());
    }
    let test = "an_edit_survives_a_figure_and_undo_redo_and_esc_asks_before_losing_it";
    let Some((_display, mut s)) = start(test, "6") else {
        return;
    };
    type_into(&s, EXPONENT_FIELD, "10");
    s.shot("1-exponent-10");
    assert_eq!(exponent(&f12(&s).1), 10.0, "the typed exponent");

    // A figure, then "none": the student's 10, not the step's 55.
    s.click(FIGURE_COMBO.0, FIGURE_COMBO.1);
    s.click(FIGURE_EXPONENT_1.0, FIGURE_EXPONENT_1.1);
    s.shot("2-figure-exponent-1");
    assert_eq!(exponent(&f12(&s).1), 1.0, "the figure's exponent");
    // A/B: the figure the lab compares it with, and back.
    s.click(AB_BUTTON.0, AB_BUTTON.1);
    s.shot("2b-a-b-exponent-55");
    assert_eq!(exponent(&f12(&s).1), 55.0, "A/B shows exponent 55");
    s.click(AB_BUTTON_UNDER_TWO_LINES.0, AB_BUTTON_UNDER_TWO_LINES.1);
    s.shot("2c-a-b-back");
    assert_eq!(exponent(&f12(&s).1), 1.0, "A/B again comes back");
    s.click(FIGURE_COMBO.0, FIGURE_COMBO.1);
    s.click(FIGURE_NONE.0, FIGURE_NONE.1);
    s.shot("3-back-to-none");
    assert_eq!(
        exponent(&f12(&s).1),
        10.0,
        "none gives the student's own back"
    );

    // Undo and redo of the edit, with the keys.
    s.click(700, 700); // the 3D view: away from the panel's fields
    s.key("ctrl+z");
    s.shot("4-undone");
    assert_eq!(exponent(&f12(&s).1), 55.0, "Ctrl+Z undoes the edit");
    s.key("ctrl+shift+z");
    assert_eq!(exponent(&f12(&s).1), 10.0, "Ctrl+Shift+Z redoes it");
    // Reset material puts the step's back; Undo brings the student's back again.
    s.click(RESET_MATERIAL.0, RESET_MATERIAL.1);
    s.shot("4b-reset-material");
    assert_eq!(exponent(&f12(&s).1), 55.0, "Reset material");
    s.click(700, 700);
    s.key("ctrl+z");
    assert_eq!(exponent(&f12(&s).1), 10.0, "Ctrl+Z undoes the reset");

    // Esc with the colour picker open closes the picker, not the window.
    s.click(DIFFUSE_BUTTON.0, DIFFUSE_BUTTON.1);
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
    s.click(SAVE_AND_QUIT.0, SAVE_AND_QUIT.1);
    assert!(s.exits_within(Duration::from_secs(30)), "it quits");
    let saved = s.dir.join("saved/step06_normalized.toml");
    let saved = common::settings_file::read(&saved).expect("the settings were saved");
    assert_eq!(exponent(&saved), 10.0);
}

/// §8: "a low grey value ('33' for all components in the UI)": the fields take 0–255 of
/// the linear value, as the original's editor does, so 33 is 33/255.
#[test]
fn typing_the_labs_33_gives_the_labs_grey() {
    if let Some(n) = std::env::var_os(CHILD) {
        return child_window(&n.to_string_lossy());
    }
    let Some((_display, mut s)) = start("typing_the_labs_33_gives_the_labs_grey", "6") else {
        return;
    };
    for field in DIFFUSE_FIELDS {
        type_into(&s, field, "33");
    }
    s.shot("diffuse-33");
    let (_, settings) = f12(&s);
    let diffuse = main_sphere(&settings)["diffuse"].as_array().unwrap();
    for c in diffuse {
        let c = c.as_float().unwrap();
        assert!((c - 33.0 / 255.0).abs() < 1e-6, "33 gives {c}, not 0.129");
    }
    // Esc while typing leaves the field (egui applies what was typed as it is typed), not
    // the window.
    s.click(EXPONENT_FIELD.0, EXPONENT_FIELD.1);
    s.key("ctrl+a");
    s.type_text("77");
    s.key("Escape");
    s.shot("esc-in-a-field");
    assert!(s.child.try_wait().unwrap().is_none(), "Esc in a field quit");
    assert_eq!(exponent(&f12(&s).1), 77.0, "the value typed before Esc");
}

/// Save settings and F12 write under saved/ with a readable time, and say the full path.
#[test]
fn saves_go_to_the_ignored_folder_and_say_where() {
    if let Some(n) = std::env::var_os(CHILD) {
        return child_window(&n.to_string_lossy());
    }
    let test = "saves_go_to_the_ignored_folder_and_say_where";
    let Some((_display, mut s)) = start(test, "5") else {
        return;
    };
    let (png, _) = f12(&s);
    let folder = s.dir.join("saved").canonicalize().unwrap();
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
    s.shot("1-before-save");
    s.click(SAVE_SETTINGS.0, SAVE_SETTINGS.1);
    s.shot("2-saved");
    let line = s.output_line(|l| l.starts_with("saved "));
    let saved = folder.join("step05_specular.toml");
    assert_eq!(Path::new(&line["saved ".len()..]), saved, "{line}");
    assert!(saved.is_file());
    s.key("Escape");
    assert!(
        s.exits_within(Duration::from_secs(30)),
        "nothing unsaved: Esc quits"
    );
}

/// §2's shader reads no diffuse colour, ambient light or cube map: their controls are
/// dimmed and marked "not read" (step 5 reads the diffuse colour: the same field there
/// is drawn as usual).
#[test]
fn a_control_the_shader_does_not_read_is_dimmed() {
    if let Some(n) = std::env::var_os(CHILD) {
        return child_window(&n.to_string_lossy());
    }
    let test = "a_control_the_shader_does_not_read_is_dimmed";
    let field = |step_number: &str| {
        let (_display, s) = start(test, step_number)?;
        let screen = s.shot("panel");
        // The diffuse colour's first number field, just inside its left edge.
        let (x, y) = DIFFUSE_FIELDS[0];
        Some(screen.get_pixel(x as u32 - 20, y as u32).0)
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

/// An exponent of 0 or "abc" does not become 1.00 without a word: the panel says what
/// it did with it under the field.
#[test]
fn a_clamped_value_is_said() {
    if let Some(n) = std::env::var_os(CHILD) {
        return child_window(&n.to_string_lossy());
    }
    let Some((_display, s)) = start("a_clamped_value_is_said", "6") else {
        return;
    };
    let below = (EXPONENT_FIELD.1 + 10) as u32;
    assert_eq!(yellow_pixels(&s.shot("1-start"), below, below + 16), 0);
    type_into(&s, EXPONENT_FIELD, "0");
    let clamped = s.shot("2-typed-0");
    assert_eq!(exponent(&f12(&s).1), 1.0, "0 is clamped to 1");
    assert!(
        yellow_pixels(&clamped, below, below + 16) > 50,
        "a note under the exponent says it was clamped"
    );
    type_into(&s, EXPONENT_FIELD, "abc");
    s.shot("3-typed-abc");
    assert_eq!(exponent(&f12(&s).1), 1.0, "abc leaves it as it was");
}
