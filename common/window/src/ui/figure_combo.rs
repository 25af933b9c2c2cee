//! The Figure combo, its caption, and the A/B toggle between a figure and the one the
//! lab shows beside it.

use egui::{ComboBox, RichText, Ui};

use lab_render::figures::Figure;

/// The Figure combo: the lab's figures for this step, or none (the student's own
/// settings), with the chosen figure's caption under it, and a button to its partner
/// (`came_from`: the figure its A/B button was pressed on, to go back to). Returns a new
/// choice.
pub(super) fn figure_combo(
    ui: &mut Ui,
    figures: &[Figure],
    current: Option<&str>,
    came_from: &mut Option<String>,
) -> Option<Option<Figure>> {
    if figures.is_empty() {
        return None;
    }
    let shown = figures.iter().find(|f| Some(f.name.as_str()) == current);
    let mut choice = None;
    ComboBox::from_label("Figure")
        .width(260.0)
        .selected_text(shown.map_or("none: your own settings", |f| f.title.as_str()))
        .show_ui(ui, |ui| {
            if ui
                .selectable_label(current.is_none(), "none: your own settings")
                .clicked()
            {
                choice = Some(None);
                *came_from = None;
            }
            for figure in figures {
                let selected = current == Some(figure.name.as_str());
                if ui.selectable_label(selected, &figure.title).clicked() {
                    choice = Some(Some(figure.clone()));
                    *came_from = None;
                }
            }
        });
    if let Some(figure) = shown {
        // Above the caption, whose length varies, and as wide as the panel whatever the
        // partner's title: a second click at the same place presses it again.
        let back = (came_from.as_ref()).and_then(|name| figures.iter().find(|f| &f.name == name));
        if let Some(other) = back.or_else(|| partner(figures, figure)) {
            let size = egui::vec2(ui.available_width(), ui.spacing().interact_size.y);
            let button = egui::Button::new(format!("A/B: {}", other.title)).truncate();
            if ui
                .add_sized(size, button)
                .on_hover_text(format!(
                    "Show {}, the figure the lab compares this one with; press again to go back",
                    other.title
                ))
                .clicked()
            {
                choice = Some(Some(other.clone()));
                *came_from = if back.is_some() {
                    None
                } else {
                    Some(figure.name.clone())
                };
            }
        }
        ui.label(RichText::new(&figure.caption).small());
    }
    choice.filter(|new| new.as_ref().map(|f| f.name.as_str()) != current)
}

/// The figure shown beside `figure`: the one it names, or else one that names it.
fn partner<'a>(figures: &'a [Figure], figure: &Figure) -> Option<&'a Figure> {
    let named = (figure.beside.as_ref()).and_then(|name| figures.iter().find(|f| &f.name == name));
    named.or_else(|| (figures.iter()).find(|f| f.beside.as_deref() == Some(figure.name.as_str())))
}
