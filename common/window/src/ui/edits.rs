//! The panel's undo keys, reset buttons and the question on quitting with edits not saved.

use std::path::PathBuf;

use egui::{Key, KeyboardShortcut, Modifiers, Ui};

use super::{Action, Pick, UiState};
use lab_render::lab::Lab;

/// Ctrl+Z and Ctrl+Shift+Z (Ctrl+Y too), unless a text field takes them for its own text.
pub(super) fn undo_keys(
    ui: &mut Ui,
    state: &mut UiState,
    lab: &mut Lab,
    actions: &mut Vec<Action>,
) {
    if ui.ctx().egui_wants_keyboard_input() {
        return;
    }
    let redo = [
        KeyboardShortcut::new(Modifiers::COMMAND | Modifiers::SHIFT, Key::Z),
        KeyboardShortcut::new(Modifiers::COMMAND, Key::Y),
    ];
    let undo = KeyboardShortcut::new(Modifiers::COMMAND, Key::Z);
    // The longer shortcut first: Ctrl+Z would match Ctrl+Shift+Z too.
    let keys = ui.input_mut(|i| {
        if redo.iter().any(|s| i.consume_shortcut(s)) {
            Some(false)
        } else {
            i.consume_shortcut(&undo).then_some(true)
        }
    });
    let replay = match keys {
        Some(true) => state.history.undo(&mut lab.settings),
        Some(false) => state.history.redo(&mut lab.settings),
        None => None,
    };
    actions.extend(replay.map(Action::Replay));
}

pub(super) enum Part {
    Light,
    Material,
    All,
}

/// Puts `part` back to the view's own values: the step's defaults, with the figure's
/// settings over them while a figure is shown. The model and shader stay.
pub(super) fn reset(state: &UiState, lab: &mut Lab, part: Part, actions: &mut Vec<Action>) {
    let mut base = lab.defaults();
    let figure = (state.figures.iter()).find(|f| Some(&f.name) == lab.figure.as_ref());
    if let Some(figure) = figure {
        match figure.apply(&base) {
            Ok(settings) => base = settings,
            Err(error) => eprintln!("warning: {error:#}"),
        }
    }
    let settings = &mut lab.settings;
    match part {
        Part::Light => settings.light = base.light,
        Part::Material => {
            let name = &state.selected_material;
            if let (Some(own), Some(base)) =
                (settings.materials.get_mut(name), base.materials.get(name))
            {
                *own = base.clone();
            }
        }
        Part::All => {
            settings.light = base.light;
            settings.camera = base.camera;
            settings.ambient_colour_and_intensity = base.ambient_colour_and_intensity;
            settings.materials = base.materials;
            if base.environment != settings.environment {
                actions.push(Action::Pick(Pick::Environment(base.environment)));
            }
        }
    }
}

/// Asked when the student quits with panel edits not saved.
pub fn quit_dialog(ctx: &egui::Context, state: &mut UiState) -> Option<Action> {
    if !state.asking_to_quit {
        return None;
    }
    let mut action = None;
    let modal = egui::Modal::new(egui::Id::unique("quit")).show(ctx, |ui| {
        ui.heading("Quit with unsaved edits?");
        ui.label(format!(
            "Your panel edits are not saved. Save settings writes them to {}, \
             and --settings FILE opens them again.",
            state.settings_path
        ));
        ui.horizontal(|ui| {
            if ui.button("Save settings and quit").clicked() {
                action = Some(Action::Quit {
                    save: Some(PathBuf::from(&state.settings_path)),
                });
            }
            if ui.button("Quit without saving").clicked() {
                action = Some(Action::Quit { save: None });
            }
            if ui.button("Keep working").clicked() {
                state.asking_to_quit = false;
            }
        });
    });
    if modal.should_close() {
        state.asking_to_quit = false; // Esc again, or a click beside it: keep working
    }
    action
}
