//! The panel's file rows: the Model and Fragment Shader combos, and Save settings and
//! Screenshot at its foot.

use std::path::{Path, PathBuf};

use egui::{ComboBox, Ui};

use super::{Action, Pick, UiState, SAVED_FOLDER};
use lab_render::lab::Lab;

/// The Model and Fragment Shader combos.
pub(super) fn files(ui: &mut Ui, state: &mut UiState, lab: &Lab, actions: &mut Vec<Action>) {
    let current_model = lab.model.data.path.clone();
    ui.horizontal(|ui| {
        if let Some(path) = path_combo(ui, "Model", &state.models, &current_model) {
            actions.push(Action::Pick(Pick::Model(path)));
        }
        if ui
            .button("Open…")
            .on_hover_text("Load another .obj file by its path")
            .clicked()
        {
            state.model_to_open.get_or_insert_with(String::new);
        }
    });
    if let Some(path) = &mut state.model_to_open {
        ui.horizontal(|ui| {
            let field = ui.add(
                egui::TextEdit::singleline(path)
                    .hint_text("path/to/model.obj (Blender: File > Export > Wavefront)"),
            );
            let entered = field.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter));
            if (ui.button("Open").clicked() || entered) && !path.trim().is_empty() {
                actions.push(Action::Pick(Pick::Model(PathBuf::from(path.trim()))));
            }
        });
    }
    let current_shader = lab.fragment_shader().to_path_buf();
    if let Some(path) = path_combo(
        ui,
        "Fragment Shader",
        &state.fragment_shaders,
        &current_shader,
    ) {
        actions.push(Action::Pick(Pick::Shader(path)));
    }
    let error = lab.reloader.error.as_deref();
    (state.shader_status).show(ui, error, lab.fragment_shader());
}

/// The last thing done, then the buttons: the panel at the bottom grows upwards, so the
/// buttons stay where they are whatever the message's length.
pub(super) fn save_and_screenshot(ui: &mut Ui, state: &mut UiState, actions: &mut Vec<Action>) {
    if !state.status.is_empty() {
        ui.small(&state.status);
    }
    ui.horizontal(|ui| {
        ui.text_edit_singleline(&mut state.settings_path)
            .on_hover_text("relative to the folder the lab was started in");
        if ui.button("Save settings").clicked() {
            actions.push(Action::SaveSettings(PathBuf::from(&state.settings_path)));
        }
    });
    if ui
        .button("Screenshot")
        .on_hover_text(format!(
            "Writes the 3D view as a PNG (F12) and its settings beside it, in {SAVED_FOLDER}/"
        ))
        .clicked()
    {
        actions.push(Action::Screenshot);
    }
}

/// A combo of files shown by name; returns the one picked if it differs. A long name is
/// cut short with "…" (the label keeps its room), the full path on hover.
fn path_combo(ui: &mut Ui, label: &str, choices: &[PathBuf], current: &Path) -> Option<PathBuf> {
    let current = current.canonicalize().unwrap_or(current.to_path_buf());
    let current = current.as_path();
    let mut picked = None;
    ComboBox::from_label(label)
        .selected_text(cut_short(&short_name(current), 30))
        .width(240.0)
        .show_ui(ui, |ui| {
            for path in choices {
                if ui
                    .selectable_label(path == current, short_name(path))
                    .on_hover_text(path.display().to_string())
                    .clicked()
                    && path != current
                {
                    picked = Some(path.clone());
                }
            }
        })
        .response
        .on_hover_text(current.display().to_string());
    picked
}

/// `step05_specular/shaders/fragment.glsl` rather than a long absolute path.
pub fn short_name(path: &Path) -> String {
    let parts: Vec<_> = path.components().rev().take(3).collect();
    let tail: PathBuf = parts.into_iter().rev().collect();
    tail.display().to_string()
}

/// At most `chars` characters of `text`, its end kept: a long name gives its start a
/// "…" so that the combo's label keeps its room.
fn cut_short(text: &str, chars: usize) -> String {
    let count = text.chars().count();
    if count <= chars {
        return text.to_string();
    }
    let tail: String = text.chars().skip(count + 1 - chars).collect();
    format!("…{tail}")
}
