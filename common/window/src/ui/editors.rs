//! The panel's sections of values: the light, the environment, the camera, the materials.

use std::ops::RangeInclusive;

use egui::{ComboBox, DragValue, Slider, Ui};

use super::widgets::{angle, colour, number, show_note, slider, Reads};
use super::UiState;
use lab_scene::limits::range_of;
use lab_scene::settings::{MaterialSettings, Settings};

/// Every range comes from [`Settings::range`] (`limits.rs`), the one rule: egui clamps
/// a field's value to its range each frame, so a range of its own would change a value
/// that a flag or a settings file gave.
pub(super) fn light(ui: &mut Ui, reads: &Reads, settings: &mut Settings) {
    let range = |key| settings.range(key);
    let (yaw_speed, pitch_speed) = (range("light.yaw_speed"), range("light.pitch_speed"));
    let distance = f64_range(range("light.distance"));
    let colour_range = settings.range("light.colour_and_intensity");
    let light = &mut settings.light;
    reads.control(ui, &["viewSpaceLightPosition"], |ui| {
        ui.vertical(|ui| {
            angle(ui, "Yaw", &mut light.yaw_deg);
            labelled_slider(ui, "Yaw speed (°/s)", &mut light.yaw_speed, yaw_speed);
            angle(ui, "Pitch", &mut light.pitch_deg);
            labelled_slider(ui, "Pitch speed (°/s)", &mut light.pitch_speed, pitch_speed);
            let field = DragValue::new(&mut light.distance).speed(0.01);
            number(ui, field.prefix("Distance "), distance);
        });
    });
    reads.control(ui, &["lightColourAndIntensity"], |ui| {
        colour(
            ui,
            "Colour and intensity",
            &mut light.colour_and_intensity,
            colour_range,
        )
    });
}

/// A slider with its label before it, on its own row: the label says what this slider
/// sets, never the row above's.
fn labelled_slider(ui: &mut Ui, label: &str, value: &mut f32, range: RangeInclusive<f32>) {
    let note = ui.horizontal(|ui| {
        let label = ui.label(label);
        let bar = Slider::new(value, range.clone());
        slider(ui, bar, f64_range(range), label.id)
    });
    if let Some(note) = note.inner {
        show_note(ui, &note);
    }
}

fn f64_range(range: RangeInclusive<f32>) -> RangeInclusive<f64> {
    f64::from(*range.start())..=f64::from(*range.end())
}

/// The distance's range is this model's ([`Settings::range`]).
pub(super) fn camera(ui: &mut Ui, settings: &mut Settings) {
    let range = settings.range("camera.distance");
    let pitch = settings.range("camera.pitch_deg");
    let camera = &mut settings.camera;
    angle(ui, "Yaw", &mut camera.yaw_deg);
    labelled_slider(ui, "Pitch (°)", &mut camera.pitch_deg, pitch);
    // A hundredth of the nearest distance a pixel: 0.01 for the lab's models, and as
    // fine a step for a model in millimetres.
    let speed = 0.01 * f64::from(*range.start());
    let distance = DragValue::new(&mut camera.distance).speed(speed);
    number(ui, distance.prefix("Distance "), f64_range(range));
}

/// Pick a material, edit it, and see its texture maps; true when its reset is clicked.
pub(super) fn materials(
    ui: &mut Ui,
    reads: &Reads,
    state: &mut UiState,
    settings: &mut Settings,
    model: &lab_render::model::Model,
) -> bool {
    let materials = &mut settings.materials;
    ComboBox::from_label("Material")
        .selected_text(state.selected_material.clone())
        .show_ui(ui, |ui| {
            for name in materials.keys() {
                ui.selectable_value(&mut state.selected_material, name.clone(), name);
            }
        });
    if let Some(material) = materials.get_mut(&state.selected_material) {
        material_editor(ui, reads, material);
    }
    let reset = ui.button("Reset material").clicked();
    let Some(index) = (model.materials().iter()).position(|m| m.name == state.selected_material)
    else {
        return reset;
    };
    ui.horizontal_wrapped(|ui| {
        for (label, texture) in model.textures_of(index) {
            let Some(&id) = state.thumbnails.get(&texture) else {
                continue;
            };
            ui.vertical(|ui| {
                ui.image((id, egui::vec2(64.0, 64.0)));
                ui.small(label);
            });
        }
    });
    reset
}

fn material_editor(ui: &mut Ui, reads: &Reads, material: &mut MaterialSettings) {
    // A material's name does not change its ranges.
    let range = |field: &str| range_of(&format!("materials.m.{field}"));
    reads.control(ui, &["material_diffuse_color"], |ui| {
        colour(ui, "Diffuse", &mut material.diffuse, range("diffuse"))
    });
    reads.control(ui, &["material_specular_color"], |ui| {
        colour(ui, "Specular", &mut material.specular, range("specular"))
    });
    reads.control(ui, &["material_emissive_color"], |ui| {
        colour(ui, "Emissive", &mut material.emissive, range("emissive"))
    });
    reads.control(ui, &["material_alpha"], |ui| {
        labelled_slider(ui, "Alpha", &mut material.alpha, range("alpha"));
    });
    reads.control(ui, &["material_specular_exponent"], |ui| {
        let exponent = range("specular_exponent");
        let note = ui.horizontal(|ui| {
            let label = ui.label("Specular exponent");
            let bar = Slider::new(&mut material.specular_exponent, exponent.clone());
            slider(ui, bar.logarithmic(true), f64_range(exponent), label.id)
        });
        if let Some(note) = note.inner {
            show_note(ui, &note);
        }
    });
}
