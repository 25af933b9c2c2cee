//! The panel's Environment section: the ambient light and the cube map, with what the
//! bundled cube maps stand for.

use egui::{ComboBox, Ui};

use super::widgets::{colour, Reads};
use super::{Action, Pick, UiState};
use lab_scene::settings::Settings;

const NOT_LOADED: &str = "This shader samples no cube map, so none is loaded until one does";

/// What a bundled cube map stands for, beside the lab's own names.
fn bundled_meaning(name: &str) -> Option<&'static str> {
    match name {
        "Sky" => Some(
            "a generated outdoor sky with a sun, standing in for the lab's NissiBeach2 (a \
             Humus cube map: a folder of one works too, with --envmap)",
        ),
        "Debug" => Some("each face its own colour and label (+X, -X, …), to tell directions apart"),
        "None" => Some("black: no environment"),
        _ => None,
    }
}

/// The ambient light and the cube map (`cube_map`: whether the shader samples one, and
/// whether it is still loading, drawn meanwhile with a black stand-in).
pub(super) fn environment(
    ui: &mut Ui,
    reads: &Reads,
    state: &UiState,
    settings: &mut Settings,
    (sampled, loading): (bool, bool),
    actions: &mut Vec<Action>,
) {
    reads.control(ui, &["ambientLightColourAndIntensity"], |ui| {
        colour(
            ui,
            "Ambient light",
            &mut settings.ambient_colour_and_intensity,
            lab_scene::limits::range_of("ambient_colour_and_intensity"),
        )
    });
    let current = settings.environment.clone();
    // On hover, not on a line of its own: the panel's layout stays as it is.
    let hover = match (bundled_meaning(&current), sampled) {
        (Some(meaning), true) => format!("{current}: {meaning}"),
        (Some(meaning), false) => format!("{current}: {meaning}. {NOT_LOADED}"),
        (None, true) => current.clone(),
        (None, false) => format!("{current}. {NOT_LOADED}"),
    };
    ComboBox::from_label("Environment map")
        .selected_text(current.clone())
        .show_ui(ui, |ui| {
            for name in &state.environments {
                let item = ui.selectable_label(*name == current, name);
                let item = match bundled_meaning(name) {
                    Some(meaning) => item.on_hover_text(meaning),
                    None => item,
                };
                if item.clicked() && *name != current {
                    actions.push(Action::Pick(Pick::Environment(name.clone())));
                }
            }
        })
        .response
        .on_hover_text(hover);
    if loading {
        ui.label("Environment map: loading…")
            .on_hover_text("Drawn black until its six faces are in");
    }
    reads.note(ui, &["environmentCubeTexture"]);
}
