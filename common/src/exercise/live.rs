//! The window's live check in exercise mode: after each good save, the shader being
//! drawn is rendered on the check views into offscreen targets in the window's own
//! context and judged; the panel shows match or differs per view, the mean and max
//! differences, the worst view, and can lay that view's heat map over the 3D view.

use anyhow::Result;
use egui::{Color32, RichText, Ui};
use glow::HasContext;

use super::check::{self, References, Verdict};
use super::{heatmap, summary};
use crate::lab::Lab;

pub struct LiveCheck {
    references: References,
    verdict: Option<Verdict>,
    frames: Vec<image::RgbImage>,
    /// Why the last check could not run, if it could not.
    error: Option<String>,
    show_heat_map: bool,
    heat_map: Option<egui::TextureHandle>,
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
        };
        live.recheck(gl, lab);
        Ok(live)
    }

    /// Checks the program the lab draws with now (after a good save).
    pub fn recheck(&mut self, gl: &glow::Context, lab: &mut Lab) {
        let views = &self.references.views;
        let result = check::render_all(gl, lab, views, &mut [None], true);
        unsafe { gl.bind_framebuffer(glow::FRAMEBUFFER, None) };
        self.heat_map = None;
        match result {
            Ok(mut rendered) => {
                self.frames = rendered.frames.remove(0);
                let verdict =
                    (self.references).judge_counted(&self.frames, &rendered.non_finite[0]);
                // In the terminal too, a line per check.
                let words = summary(&verdict).trim_end().replace('\n', " ");
                lab.messages.push(format!("check: {words}"));
                self.verdict = Some(verdict);
                self.error = None;
            }
            Err(error) => self.error = Some(format!("{error:#}")),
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
        ui.checkbox(&mut self.show_heat_map, "Show the worst view's heat map")
            .on_hover_text(heatmap::scale());
    }

    /// Over the 3D view when the toggle is on: the worst view's heat map.
    pub fn overlay(&mut self, root: &mut Ui) {
        if !self.show_heat_map {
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
            });
        });
    }
}
