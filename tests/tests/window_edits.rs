//! Every pick an edit, controls that stay put, numbers that read back as typed: the
//! panel as a student uses it, found by the test hook (`SHADING_LAB_DUMP_WIDGETS`, on
//! `lab_step`) rather than at fixed coordinates. Screenshots go to
//! target/test-scratch/<test>/.

use std::path::Path;
use std::process::Command;
use std::time::Duration;

use tests::display::{has_xdotool, Display, Session};
use tests::scratch_dir;
use tests::widgets::{Hook, Widget};

fn open(step: u32, args: &[&str], display: &Display, dir: &Path) -> (Session, Hook) {
    let mut command = Command::new(env!("CARGO_BIN_EXE_lab_step"));
    command
        .env("SHADING_LAB_TEST_STEP", step.to_string())
        .env("DISPLAY", &display.name)
        .env("WINIT_X11_SCALE_FACTOR", "1")
        .args(args);
    let hook = Hook::on(&mut command, dir, 1.0);
    (Session::start(command, display, dir), hook)
}

fn start(test: &str) -> Option<(Display, std::path::PathBuf)> {
    if !has_xdotool() {
        return None;
    }
    let Some(display) = Display::xvfb() else {
        Display::skip_without();
        return None;
    };
    Some((display, scratch_dir(test)))
}

fn pick(s: &Session, hook: &Hook, combo: &str, choice: &str) {
    hook.pick(s, combo, choice)
}

fn undo_enabled(s: &Session, hook: &Hook) -> bool {
    hook.scroll_to(s, "Button", "Undo").enabled
}

/// The status line under Save settings: what the last pick did.
fn status(s: &Session, hook: &Hook, text: &str) -> bool {
    hook.scroll_to(s, "Button", "Save settings");
    hook.says(s, text)
}

#[test]
fn every_pick_is_an_edit_undone_and_asked_about_on_quitting() {
    let Some((display, dir)) = start("every_pick_is_an_edit_undone_and_asked_about_on_quitting")
    else {
        return;
    };
    let (mut s, hook) = open(8, &["--size", "960x640"], &display, &dir);
    assert!(!undo_enabled(&s, &hook), "nothing to undo at the start");
    pick(&s, &hook, "Environment map", "Debug");
    s.shot("1-debug");
    assert!(status(&s, &hook, "environment Debug"));
    assert!(undo_enabled(&s, &hook), "the pick is an edit");
    hook.press(&s, "Button", "Undo");
    s.shot("2-undone");
    assert!(
        status(&s, &hook, "environment Sky"),
        "Undo loads the one before"
    );
    assert!(hook.scroll_to(&s, "Button", "Redo").enabled);
    hook.press(&s, "Button", "Redo");
    assert!(
        status(&s, &hook, "environment Debug"),
        "Redo loads it again"
    );

    // The shader, and a figure: each undone in turn, the last first.
    pick(&s, &hook, "Fragment Shader", "step04_ambient");
    assert!(status(&s, &hook, "step04_ambient"));
    pick(&s, &hook, "Figure", "Low grey, constant");
    assert!(status(&s, &hook, "figure low-grey-constant"));
    s.shot("3-figure");
    hook.press(&s, "Button", "Undo");
    assert!(
        status(&s, &hook, "your own settings"),
        "Undo leaves the figure"
    );
    hook.press(&s, "Button", "Undo");
    assert!(
        status(&s, &hook, "step08_envmap/shaders/fragment.glsl"),
        "then the shader"
    );

    // Esc with only picks made: they are unsaved, so the window asks.
    s.key("Escape");
    s.shot("4-asks");
    assert!(hook.says(&s, "Quit with unsaved edits?"), "it asks");
    assert!(s.child.try_wait().unwrap().is_none());
    hook.click(&s, &hook.find(&s, "Button", "Quit without saving"));
    assert!(s.exits_within(Duration::from_secs(30)), "it quits");
}

#[test]
fn the_ab_button_keeps_its_place_and_width_whatever_its_caption() {
    let Some((display, dir)) = start("the_ab_button_keeps_its_place_and_width") else {
        return;
    };
    let (s, hook) = open(6, &["--size", "760x760"], &display, &dir);
    pick(&s, &hook, "Figure", "xponent 1");
    let first = hook.find(&s, "Button", "A/B: ");
    s.shot("1-figure");
    hook.click(&s, &first);
    let second = hook.find(&s, "Button", "A/B: ");
    s.shot("2-a-b");
    assert_ne!(
        first.name, second.name,
        "the caption names the other figure"
    );
    assert_eq!(first.rect, second.rect, "the same place and width");
    // A second click at the same place goes back.
    hook.click(&s, &first);
    assert_eq!(hook.find(&s, "Button", "A/B: ").name, first.name);
}

/// A field's text as the panel shows it: its hover, "114.75 of 255: …".
fn shown(field: &Widget) -> &str {
    field.name.split(" of 255").next().unwrap_or_default()
}

/// Types a number into a field key by key, a frame each, as a student types: the point
/// of "114." stays while the rest comes.
fn type_into(s: &Session, hook: &Hook, field: &Widget, number: &str) {
    hook.click(s, field);
    s.key("ctrl+a");
    for c in number.chars() {
        match c {
            '.' => s.key("period"),
            '-' => s.key("minus"),
            digit => s.key(&digit.to_string()),
        }
    }
    s.key("Return");
}

#[test]
fn a_value_reads_back_as_typed_and_a_fraction_of_255_gets_a_hint() {
    let Some((display, dir)) = start("a_value_reads_back_as_typed_and_a_fraction_gets_a_hint")
    else {
        return;
    };
    // An exponent of 0 is in the rule's range: it stays 0 (egui clamped it to 1).
    let args = [
        "--size",
        "760x760",
        "--set",
        "materials.main_sphere.specular_exponent=0",
    ];
    let (s, hook) = open(9, &args, &display, &dir);
    let exponent = hook.scroll_to(&s, "Slider", "Specular exponent");
    assert_eq!(exponent.value, "0", "{exponent:?}");
    // Each slider is named by the label on its own row.
    let speed = hook.scroll_to(&s, "Slider", "Yaw speed");
    let label = hook.find(&s, "Label", "Yaw speed (°/s)");
    assert!(
        label.rect[2] <= speed.rect[0] && label.rect[1] < speed.rect[3],
        "the label is on the slider's row, before it: {label:?} {speed:?}"
    );

    let diffuse = hook.row(&s, "Diffuse (of 255)", "SpinButton");
    type_into(&s, &hook, &diffuse[0], "114.75");
    let diffuse = hook.row(&s, "Diffuse (of 255)", "SpinButton");
    assert_eq!(shown(&diffuse[0]), "114.75", "typed, read back");
    let emissive = hook.row(&s, "Emissive (of 255)", "SpinButton");
    type_into(&s, &hook, &emissive[0], "0.9");
    s.shot("1-emissive-0.9");
    assert!(
        hook.says(&s, "0.9 of 255 — did you mean 230?"),
        "a fraction in a 0–255 field is questioned"
    );
    hook.press(&s, "Button", "Save settings");
    let saved = dir.join("saved/step09_emissive.toml");
    s.output_line(|l| l.starts_with("saved "));
    let saved = lab_scene::settings_file::read(&saved).expect("saved");
    let sphere = saved["materials"]["main_sphere"].as_table().unwrap();
    assert_eq!(sphere["specular_exponent"].as_float(), Some(0.0));
    let red = sphere["diffuse"][0].as_float().unwrap();
    assert!((red * 255.0 - 114.75).abs() < 1e-4, "{red}");
}
