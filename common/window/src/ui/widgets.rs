//! The panel's value widgets: colours as the original program shows them, angles, and
//! the mark on a control that the shader being drawn does not read.

use std::cell::RefCell;
use std::ops::RangeInclusive;

use egui::{Color32, DragValue, Id, Response, RichText, Slider, Ui};

use super::format::{shown, wrapped_degrees};

/// Whether the shader reads the uniform a control sets, and what to say if it does not.
pub struct Reads<'a> {
    pub program: &'a lab_render::shader::Program,
    /// The shader file's name, for the tooltip.
    pub shader: &'a str,
}

impl Reads<'_> {
    /// Draws `add` dimmed with a "not read" note when the shader reads none of `uniforms`:
    /// its value then changes no pixel. It stays editable, for the shader still to come.
    pub fn control(&self, ui: &mut Ui, uniforms: &[&str], add: impl FnOnce(&mut Ui)) {
        let Some(why) = self.unread(uniforms) else {
            return add(ui);
        };
        // Wrapped: the note goes under a row too long to take it.
        ui.horizontal_wrapped(|ui| {
            ui.scope(|ui| {
                ui.multiply_opacity(0.45);
                add(ui);
            })
            .response
            .on_hover_text(&why);
            let note = egui::Label::new(RichText::new("not read").small().weak());
            ui.add(note.wrap_mode(egui::TextWrapMode::Extend))
                .on_hover_text(&why);
        });
    }

    /// Only the "not read" line, under a control drawn as it is.
    pub fn note(&self, ui: &mut Ui, uniforms: &[&str]) {
        if let Some(why) = self.unread(uniforms) {
            ui.label(RichText::new("not read by this shader").small().weak())
                .on_hover_text(why);
        }
    }

    /// Why a control that sets `uniforms` changes nothing, if the shader reads none.
    fn unread(&self, uniforms: &[&str]) -> Option<String> {
        if uniforms.iter().any(|u| self.program.is_active(u)) {
            return None;
        }
        Some(format!(
            "{} does not read `{}`, so this changes no pixel now",
            self.shader,
            uniforms.join("` or `")
        ))
    }
}

/// A linear RGB colour as the original's editor shows it: each component 0–255, the
/// linear value × 255, so the lab's "33" is 0.129; the value itself on hover. Light
/// intensities go above 255. `range` is the linear value's (`limits.rs`).
pub fn colour(ui: &mut Ui, label: &str, value: &mut glam::Vec3, range: RangeInclusive<f32>) {
    let bytes = f64::from(*range.start()) * 255.0..=f64::from(*range.end()) * 255.0;
    ui.horizontal_wrapped(|ui| {
        let mut rgb = value.to_array();
        let mut clamped = rgb.map(|c| c.clamp(0.0, 1.0));
        if super::picker::picker(ui, &mut clamped) {
            rgb = clamped;
        }
        let mut notes = Vec::new();
        for c in &mut rgb {
            // The byte last typed, while it is still this value: the linear f32 × 255
            // is a hair off it (113.99999 for 114), and egui would write that back into
            // the text being typed, eating the point of "114.".
            let typed = ui.next_auto_id().with("typed byte");
            let mut byte = (ui.data(|d| d.get_temp::<f64>(typed)))
                .filter(|b| (b / 255.0) as f32 == *c)
                .unwrap_or(f64::from(*c) * 255.0);
            let id = ui.next_auto_id().with("clamp note");
            let response = ui
                .add(
                    DragValue::new(&mut byte)
                        .speed(1.0)
                        .range(bytes.clone())
                        .custom_formatter(|n, _| shown(n))
                        .custom_parser(parse_typed),
                )
                .on_hover_text(format!(
                    "{} of 255: the linear value {} × 255",
                    shown(f64::from(*c) * 255.0),
                    shown(f64::from(*c))
                ));
            if response.changed() {
                *c = (byte / 255.0) as f32;
                ui.data_mut(|d| d.insert_temp(typed, byte));
            }
            notes.extend(clamp_note(ui, id, &response, bytes.clone()));
        }
        // The field says its scale: a value of 0.9 is 0.9 of 255, not 90 %.
        // Whole, on the next line if the row has no room: a label wrapped in a wrapping
        // row would take the row's width, over the fields.
        let text = egui::Label::new(format!("{label} (of 255)"));
        ui.add(text.wrap_mode(egui::TextWrapMode::Extend));
        *value = glam::Vec3::from_array(rgb);
        notes
    })
    .inner
    .into_iter()
    .for_each(|note| show_note(ui, &note));
}

/// A number field with a range: a value typed outside it is clamped by egui, and said.
pub fn number(ui: &mut Ui, drag: DragValue, range: RangeInclusive<f64>) {
    let id = ui.next_auto_id().with("clamp note");
    let drag = drag.range(range.clone()).custom_formatter(|n, _| shown(n));
    let response = ui.add(drag.custom_parser(parse_typed));
    if let Some(note) = clamp_note(ui, id, &response, range) {
        show_note(ui, &note);
    }
}

/// A slider, with a value typed into its box outside its range said as [`number`] does;
/// `label`: the label it is named by (for a screen reader, and the window tests). The
/// note comes back, to show under the slider's row (within a row it would be cut off).
pub fn slider(
    ui: &mut Ui,
    slider: Slider,
    range: RangeInclusive<f64>,
    label: Id,
) -> Option<String> {
    let id = ui.next_auto_id().with("clamp note");
    let slider = slider.custom_formatter(|n, _| shown(n));
    let response = ui.add(slider.custom_parser(parse_typed)).labelled_by(label);
    clamp_note(ui, id, &response, range)
}

thread_local! {
    /// The text last typed into a number field, and its value if it is a number.
    static TYPED: RefCell<Option<(String, Option<f64>)>> = const { RefCell::new(None) };
}

/// egui's parser (a plain number), remembering what was typed for [`clamp_note`].
fn parse_typed(text: &str) -> Option<f64> {
    let text = text.trim();
    let value = text.parse::<f64>().ok().filter(|v| v.is_finite());
    TYPED.with(|typed| *typed.borrow_mut() = Some((text.to_string(), value)));
    value
}

/// What to say about the value typed into the field of `response`: kept under the field
/// (in egui's memory) until it is edited again.
/// `id` is the field's place in the panel (a slider's response is sometimes its box's).
fn clamp_note(ui: &Ui, id: Id, response: &Response, range: RangeInclusive<f64>) -> Option<String> {
    // egui says "lost focus" for a frame or two after it; the text is taken once.
    let typed = (response.lost_focus()).then(|| TYPED.with(|typed| typed.borrow_mut().take()));
    if let Some(Some((text, value))) = typed {
        ui.data_mut(|data| match note(&text, value, &range) {
            Some(note) => {
                data.insert_temp(id, note);
            }
            None => data.remove::<String>(id),
        });
    } else if response.dragged() {
        ui.data_mut(|data| data.remove::<String>(id));
    }
    ui.data(|data| data.get_temp::<String>(id))
}

fn note(text: &str, value: Option<f64>, range: &RangeInclusive<f64>) -> Option<String> {
    match value {
        None if text.is_empty() => None,
        None => Some(format!(
            "\"{text}\" is not a number: the value is unchanged"
        )),
        Some(v) if v < *range.start() => Some(format!(
            "{text} is below the lowest value, so it was clamped to {}",
            shown(*range.start())
        )),
        Some(v) if v > *range.end() => Some(format!(
            "{text} is above the highest value, so it was clamped to {}",
            shown(*range.end())
        )),
        // A fraction typed where 0–255 is meant: the colour all but vanishes.
        Some(v) if v > 0.0 && v < 1.0 && *range.end() >= 255.0 => Some(format!(
            "{text} of 255 — did you mean {}?",
            shown(rounded_whole(v * 255.0))
        )),
        Some(_) => None,
    }
}

pub fn show_note(ui: &mut Ui, note: &str) {
    ui.label(RichText::new(note).small().color(Color32::YELLOW));
}

/// Half away from zero, as the panel's numbers round.
fn rounded_whole(v: f64) -> f64 {
    v.round()
}

/// An angle field, shown within −180° to 180° (a turning light's angle wraps).
pub fn angle(ui: &mut Ui, label: &str, degrees: &mut f32) {
    ui.add(
        DragValue::new(degrees)
            .speed(0.5)
            .suffix("°")
            .prefix(format!("{label} "))
            .custom_formatter(|n, _| shown(wrapped_degrees(n)))
            .custom_parser(parse_typed),
    )
    .on_hover_text("Degrees, shown within −180° to 180°: a turn more is the same direction");
}

#[cfg(test)]
mod tests {
    #[test]
    fn a_value_out_of_range_or_not_a_number_is_said() {
        let range = 1.0..=2000.0;
        assert_eq!(
            super::note("0.5", Some(0.5), &range).as_deref(),
            Some("0.5 is below the lowest value, so it was clamped to 1")
        );
        assert_eq!(
            super::note("-5", Some(-5.0), &range).as_deref(),
            Some("-5 is below the lowest value, so it was clamped to 1")
        );
        assert_eq!(
            super::note("abc", None, &range).as_deref(),
            Some("\"abc\" is not a number: the value is unchanged")
        );
        assert_eq!(
            super::note("5000", Some(5000.0), &range).unwrap(),
            "5000 is above the highest value, so it was clamped to 2000"
        );
        assert_eq!(super::note("10", Some(10.0), &range), None);
    }

    #[test]
    fn a_fraction_in_a_0_to_255_field_gets_a_hint() {
        let bytes = 0.0..=255e15;
        assert_eq!(
            super::note("0.9", Some(0.9), &bytes).as_deref(),
            Some("0.9 of 255 — did you mean 230?")
        );
        assert_eq!(
            super::note("0.45", Some(0.45), &bytes).as_deref(),
            Some("0.45 of 255 — did you mean 115?")
        );
        assert_eq!(super::note("0", Some(0.0), &bytes), None);
        assert_eq!(super::note("33", Some(33.0), &bytes), None);
        // Alpha's 0–1 is a fraction: no hint there.
        assert_eq!(super::note("0.5", Some(0.5), &(0.0..=1.0)), None);
    }
}
