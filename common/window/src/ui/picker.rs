//! The colour picker: a swatch that opens hue, saturation and value sliders. egui's own
//! picker shows a clipboard icon that the bundled fonts lack (a box), so the panel draws
//! only what its fonts have.

use egui::ecolor::{Hsva, Rgba};
use egui::{Popup, PopupCloseBehavior, Sense, Slider, Ui};

/// A swatch of the linear colour `rgb` (each 0–1); a click opens its sliders. True when
/// they changed it.
pub fn picker(ui: &mut Ui, rgb: &mut [f32; 3]) -> bool {
    let colour = Rgba::from_rgb(rgb[0], rgb[1], rgb[2]);
    let size = egui::vec2(
        ui.spacing().interact_size.y * 1.5,
        ui.spacing().interact_size.y,
    );
    let (rect, button) = ui.allocate_exact_size(size, Sense::click());
    ui.painter().rect_filled(rect, 2.0, colour);
    let stroke = ui.visuals().widgets.inactive.bg_stroke;
    (ui.painter()).rect_stroke(rect, 2.0, stroke, egui::StrokeKind::Inside);
    let button = button.on_hover_text("Pick a colour (hue, saturation, value)");
    let mut changed = false;
    Popup::menu(&button)
        .close_behavior(PopupCloseBehavior::CloseOnClickOutside)
        .show(|ui| {
            let mut hsva = Hsva::from_rgb(*rgb);
            let mut edited = false;
            for (value, name) in [
                (&mut hsva.h, "Hue"),
                (&mut hsva.s, "Saturation"),
                (&mut hsva.v, "Value"),
            ] {
                ui.horizontal(|ui| {
                    ui.label(name);
                    edited |= ui.add(Slider::new(value, 0.0..=1.0)).changed();
                });
            }
            if edited {
                *rgb = hsva.to_rgb();
                changed = true;
            }
        });
    changed
}
