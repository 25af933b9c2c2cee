//! The panel's sections of values: the light, the environment, the camera, the materials.

use egui::{ComboBox, DragValue, Slider, Ui};

use super::widgets::{angle, colour, number, slider, Reads};
use super::UiState;
use crate::settings::{LightSettings, MaterialSettings, Settings};

pub(super) fn light(ui: &mut Ui, reads: &Reads, light: &mut LightSettings) {
    reads.control(ui, &["viewSpaceLightPosition"], |ui| {
        ui.vertical(|ui| {
            angle(ui, "Yaw", &mut light.yaw_deg);
            let speed = Slider::new(&mut light.yaw_speed, -360.0..=360.0);
            slider(ui, speed.text("Yaw speed (°/s)"), -360.0..=360.0);
            angle(ui, "Pitch", &mut light.pitch_deg);
            let speed = Slider::new(&mut light.pitch_speed, -360.0..=360.0);
            slider(ui, speed.text("Pitch speed (°/s)"), -360.0..=360.0);
            let distance = DragValue::new(&mut light.distance).speed(0.01);
            number(ui, distance.prefix("Distance "), 0.0..=f64::from(f32::MAX));
        });
    });
    reads.control(ui, &["lightColourAndIntensity"], |ui| {
        colour(ui, "Colour and intensity", &mut light.colour_and_intensity)
    });
}

/// The distance's range is this model's ([`Settings::range`]): egui clamps a field's
/// value to its range each frame, so any other range would move the camera.
pub(super) fn camera(ui: &mut Ui, settings: &mut Settings) {
    let range = settings.range("camera.distance");
    let camera = &mut settings.camera;
    angle(ui, "Yaw", &mut camera.yaw_deg);
    let pitch = Slider::new(&mut camera.pitch_deg, -89.0..=89.0);
    slider(ui, pitch.text("Pitch"), -89.0..=89.0);
    // A hundredth of the nearest distance a pixel: 0.01 for the lab's models, and as
    // fine a step for a model in millimetres.
    let speed = 0.01 * f64::from(*range.start());
    let distance = DragValue::new(&mut camera.distance).speed(speed);
    let range = f64::from(*range.start())..=f64::from(*range.end());
    number(ui, distance.prefix("Distance "), range);
}

/// Pick a material, edit it, and see its texture maps; true when its reset is clicked.
pub(super) fn materials(
    ui: &mut Ui,
    reads: &Reads,
    state: &mut UiState,
    settings: &mut Settings,
    model: &crate::model::Model,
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
    reads.control(ui, &["material_diffuse_color"], |ui| {
        colour(ui, "Diffuse", &mut material.diffuse)
    });
    reads.control(ui, &["material_specular_color"], |ui| {
        colour(ui, "Specular", &mut material.specular)
    });
    reads.control(ui, &["material_emissive_color"], |ui| {
        colour(ui, "Emissive", &mut material.emissive)
    });
    reads.control(ui, &["material_alpha"], |ui| {
        slider(
            ui,
            Slider::new(&mut material.alpha, 0.0..=1.0).text("Alpha"),
            0.0..=1.0,
        );
    });
    reads.control(ui, &["material_specular_exponent"], |ui| {
        let exponent = Slider::new(&mut material.specular_exponent, 1.0..=2000.0);
        let exponent = exponent.logarithmic(true).text("Specular exponent");
        slider(ui, exponent, 1.0..=2000.0);
    });
}
