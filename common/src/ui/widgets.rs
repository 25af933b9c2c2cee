//! The panel's value widgets: colours as the original program shows them, angles, and
//! the mark on a control that the shader being drawn does not read.

use egui::{DragValue, RichText, Ui};

/// Whether the shader reads the uniform a control sets, and what to say if it does not.
pub struct Reads<'a> {
    pub program: &'a crate::shader::Program,
    /// The shader file's name, for the tooltip.
    pub shader: &'a str,
}

impl Reads<'_> {
    /// Draws `add` dimmed with a "not read" note when the shader reads none of `uniforms`:
    /// its value then changes no pixel. It stays editable, for the shader still to come.
    pub fn control(&self, ui: &mut Ui, uniforms: &[&str], add: impl FnOnce(&mut Ui)) {
        if uniforms.iter().any(|u| self.program.is_active(u)) {
            return add(ui);
        }
        let why = format!(
            "{} does not read `{}`, so this changes no pixel now",
            self.shader,
            uniforms.join("` or `")
        );
        ui.horizontal(|ui| {
            ui.scope(|ui| {
                ui.multiply_opacity(0.45);
                add(ui);
            })
            .response
            .on_hover_text(&why);
            ui.label(RichText::new("not read").small().weak())
                .on_hover_text(&why);
        });
    }
}

/// A linear RGB colour as the original's editor shows it: each component 0–255, the
/// linear value × 255, so the lab's "33" is 0.129; the value itself on hover. Light
/// intensities go above 255. The picker shows the same linear values, as fractions.
pub fn colour(ui: &mut Ui, label: &str, value: &mut glam::Vec3) {
    ui.horizontal(|ui| {
        let mut rgb = value.to_array();
        let mut clamped = rgb.map(|c| c.clamp(0.0, 1.0));
        if ui.color_edit_button_rgb(&mut clamped).changed() {
            rgb = clamped;
        }
        for c in &mut rgb {
            let mut byte = *c * 255.0;
            let response = ui
                .add(
                    DragValue::new(&mut byte)
                        .speed(1.0)
                        .range(0.0..=f32::MAX)
                        .custom_formatter(|n, _| byte_text(n)),
                )
                .on_hover_text(format!("{:.4} (linear: the 0–255 value ÷ 255)", *c));
            if response.changed() {
                *c = byte / 255.0;
            }
        }
        ui.label(label);
        *value = glam::Vec3::from_array(rgb);
    });
}

/// `33` for a whole number, `229.5` otherwise.
fn byte_text(n: f64) -> String {
    if (n - n.round()).abs() < 0.05 {
        format!("{:.0}", n.round())
    } else {
        format!("{n:.1}")
    }
}

pub fn angle(ui: &mut Ui, label: &str, degrees: &mut f32) {
    ui.add(
        DragValue::new(degrees)
            .speed(0.5)
            .suffix("°")
            .prefix(format!("{label} ")),
    );
}

#[cfg(test)]
mod tests {
    #[test]
    fn a_byte_is_shown_whole_when_it_is_whole() {
        assert_eq!(super::byte_text(33.0), "33");
        assert_eq!(super::byte_text(0.9 * 255.0), "229.5");
        assert_eq!(super::byte_text(25.500_001), "25.5");
    }
}
