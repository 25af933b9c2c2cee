//! The window's live check in exercise mode: after each good save, the shader being
//! drawn is rendered on the check views into offscreen targets in the window's own
//! context and judged; the panel shows match or differs per view, the mean and max
//! differences, the worst view, and can lay that view's heat map over the 3D view.

use anyhow::Result;
use egui::{Color32, RichText, Ui};
use glow::HasContext;

use super::check::{self, References, Verdict};
use super::{heatmap, pixel, summary};
use crate::lab::Lab;

pub struct LiveCheck {
    references: References,
    verdict: Option<Verdict>,
    frames: Vec<image::RgbImage>,
    /// Why the last check could not run, if it could not.
    error: Option<String>,
    show_heat_map: bool,
    heat_map: Option<egui::TextureHandle>,
    /// What the verdict is of: the file, and when it was checked.
    checked: Option<String>,
    /// Why the verdict no longer holds (a broken save, another shader drawn), if it does not.
    out_of_date: Option<String>,
}

impl LiveCheck {
    /// Renders the step's shader and the mistakes once, then checks the lab's shader.
    pub fn new(gl: &glow::Context, lab: &mut Lab) -> Result<LiveCheck> {
        let references = References::new(gl, lab)?;
        unsafe { gl.bind_framebuffer(glow::FRAMEBUFFER, None) };
        let mut live = LiveCheck {
            references,
            verdict: None,
            frames: Vec::new(),
            error: None,
            show_heat_map: false,
            heat_map: None,
            checked: None,
            out_of_date: None,
        };
        live.recheck(gl, lab);
        Ok(live)
    }

    /// Checks the program the lab draws with now (after a good save).
    pub fn recheck(&mut self, gl: &glow::Context, lab: &mut Lab) {
        let views = &self.references.views;
        let result = check::render_keeping_linear(gl, lab, views, &mut [None]);
        unsafe { gl.bind_framebuffer(glow::FRAMEBUFFER, None) };
        self.heat_map = None;
        match result {
            Ok(mut rendered) => {
                self.frames = rendered.frames.remove(0);
                let mut verdict =
                    (self.references).judge_counted(&self.frames, &rendered.non_finite[0]);
                pixel::add_linear(&mut verdict, &rendered.linear[0]);
                super::explain(&mut verdict, &self.references, lab);
                // In the terminal too, a line per check.
                let mut words = summary(&verdict).trim_end().replace('\n', " ");
                if let Some(worst) = &verdict.worst_pixel {
                    let view = self
                        .references
                        .views
                        .get(worst.view)
                        .map_or("", |v| &v.name);
                    words = format!("{words} {}", pixel::headline(worst, view));
                }
                lab.messages.push(format!("check: {words}"));
                self.verdict = Some(verdict);
                self.error = None;
                let file = lab.fragment_shader().file_name().unwrap_or_default();
                let at = crate::ui::LocalTime::now().time_of_day();
                self.checked = Some(format!("{} as saved at {at}", file.to_string_lossy()));
                self.out_of_date = None;
            }
            Err(error) => self.error = Some(format!("{error:#}")),
        }
    }

    /// The verdict no longer holds, and why: it stays shown, marked out of date, until
    /// the next check.
    pub fn out_of_date(&mut self, why: String) {
        if self.verdict.is_some() {
            lab_message(&why);
            self.out_of_date = Some(why);
        }
    }

    /// The check's part of the panel.
    pub fn panel(&mut self, ui: &mut Ui) {
        egui::CollapsingHeader::new("Exercise check")
            .default_open(true)
            .show(ui, |ui| self.contents(ui));
    }

    fn contents(&mut self, ui: &mut Ui) {
        if let Some(error) = &self.error {
            ui.colored_label(Color32::LIGHT_RED, format!("cannot check: {error}"));
        }
        let Some(verdict) = &self.verdict else {
            return;
        };
        if let Some(checked) = &self.checked {
            ui.small(format!("checked: {checked}"));
        }
        if let Some(why) = &self.out_of_date {
            ui.colored_label(
                Color32::YELLOW,
                format!("OUT OF DATE: {why}. The verdict below was for the last good save."),
            );
        }
        // An out-of-date verdict is shown dimmed, not in the colours of a current one.
        let stale = self.out_of_date.is_some();
        if stale {
            ui.multiply_opacity(0.5);
        }
        let worst = verdict.worst();
        egui::Grid::new("exercise views")
            .striped(true)
            .show(ui, |ui| {
                ui.strong("view");
                ui.strong("");
                ui.strong("mean");
                ui.strong("max");
                ui.end_row();
                for (i, view) in verdict.views.iter().enumerate() {
                    let d = view.difference;
                    let name = if Some(i) == worst && !view.passes() {
                        format!("{} (worst)", view.name)
                    } else {
                        view.name.clone()
                    };
                    ui.small(name);
                    if view.passes() {
                        ui.colored_label(Color32::LIGHT_GREEN, "match");
                    } else {
                        ui.colored_label(Color32::LIGHT_RED, "differs");
                    }
                    ui.small(format!("{:.3}", d.mean));
                    ui.small(d.max.to_string());
                    ui.end_row();
                }
            });
        let colour = if verdict.pass {
            Color32::LIGHT_GREEN
        } else {
            Color32::LIGHT_RED
        };
        ui.label(RichText::new(summary(verdict).trim_end()).color(colour));
        ui.small(format!("codes of 255; {}", super::tolerance()));
        if !verdict.pass && !stale {
            ui.checkbox(&mut self.show_heat_map, "Show the worst view's heat map")
                .on_hover_text(heatmap::scale());
        }
        if let Some(worst) = &verdict.worst_pixel {
            worst_pixel(ui, worst, &self.references);
        }
    }

    /// Over the 3D view when the toggle is on: the worst view's heat map.
    /// Not over a pass (all black: it would show nothing) or an out-of-date verdict.
    pub fn overlay(&mut self, root: &mut Ui) {
        let differs = self.verdict.as_ref().is_some_and(|v| !v.pass);
        if !self.show_heat_map || !differs || self.out_of_date.is_some() {
            return;
        }
        let Some(worst) = self.verdict.as_ref().and_then(Verdict::worst) else {
            return;
        };
        let (references, frames) = (&self.references, &self.frames);
        let texture = self.heat_map.get_or_insert_with(|| {
            let map = references.heat_map(worst, &frames[worst]);
            let size = [map.width() as usize, map.height() as usize];
            let image = egui::ColorImage::from_rgb(size, map.as_raw());
            root.ctx()
                .load_texture("exercise heat map", image, egui::TextureOptions::NEAREST)
        });
        let name = self.references.views[worst].name.clone();
        egui::CentralPanel::no_frame().show(root, |ui| {
            let size = ui.available_size();
            let aspect = check::CHECK_SIZE[0] as f32 / check::CHECK_SIZE[1] as f32;
            let fitted = egui::vec2(
                size.x.min(size.y * aspect),
                size.x.min(size.y * aspect) / aspect,
            );
            ui.vertical_centered(|ui| {
                ui.label(RichText::new(format!("heat map: {name}")).color(Color32::WHITE));
                ui.image((texture.id(), fitted));
                legend(ui);
            });
        });
    }
}

/// The worst pixel in a line, and a few of the answer's terms there; all of them on hover.
fn worst_pixel(ui: &mut Ui, worst: &super::verdict::WorstPixel, references: &References) {
    let view = references.views.get(worst.view).map_or("", |v| &v.name);
    let mut all = pixel::linear_line(worst).map_or(String::new(), |l| l + "\n\n");
    if worst.terms.is_empty() {
        all += worst.terms_error.as_deref().unwrap_or_default();
    } else {
        all += &format!("The answer's quantities there:\n{}", worst.terms.join("\n"));
    }
    ui.label(pixel::headline(worst, view)).on_hover_text(&all);
    let key = pixel::key_lines(worst);
    if !key.is_empty() {
        ui.small(format!("the answer there: {}", key.join("; ")))
            .on_hover_text(all);
    }
}

/// The heat map's colour scale: black (no change) → red → yellow → white, with codes.
fn legend(ui: &mut Ui) {
    let (width, height) = (240.0, 12.0);
    let (rect, _) = ui.allocate_exact_size(egui::vec2(width, height), egui::Sense::hover());
    let full = heatmap::FULL_SCALE_CODES as f32;
    let steps = 48;
    for i in 0..steps {
        let codes = full * (i as f32 + 0.5) / steps as f32;
        let t = ((codes * heatmap::GAIN as f32).min(255.0) * 3.0) as u32;
        let ramp = |start: u32| t.saturating_sub(start).min(255) as u8;
        let x0 = rect.left() + width * i as f32 / steps as f32;
        let cell = egui::Rect::from_min_max(
            egui::pos2(x0, rect.top()),
            egui::pos2(x0 + width / steps as f32 + 0.5, rect.bottom()),
        );
        let colour = Color32::from_rgb(ramp(0), ramp(255), ramp(510));
        ui.painter().rect_filled(cell, 0.0, colour);
    }
    ui.label(
        RichText::new(format!(
            "0 (same)   {:.0}   {:.0}   {} or more codes of 255",
            full / 3.0,
            full * 2.0 / 3.0,
            heatmap::FULL_SCALE_CODES
        ))
        .color(Color32::WHITE)
        .small(),
    );
}

fn lab_message(why: &str) {
    eprintln!("check: out of date: {why}");
}
