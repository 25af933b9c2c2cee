//! One frame of the window: the panel, the 3D view beside it, and what follows the
//! swap (the pinned pixel, the trade-off timers, the count of NaN pixels).

use std::path::Path;
use std::time::{Duration, Instant};

use anyhow::{bail, Result};
use glutin::prelude::*;
use winit::dpi::PhysicalSize;

use super::panel::Egui;
use super::{pinned, Running};
use crate::ui::{self, UiState, PANEL_WIDTH};
use lab_render::headless::{non_finite_warning, read_rgb8};
use lab_render::lab::Lab;
use lab_scene::files;

impl Running {
    pub(super) fn panel_pixels(&self) -> f32 {
        (PANEL_WIDTH * self.egui.egui_ctx.pixels_per_point()).round()
    }

    /// One frame: reload shaders, the UI, the 3D view to the right of the panel.
    pub(super) fn draw(&mut self, capture: Option<&Path>) -> Result<()> {
        let now = Instant::now();
        // After a pause without frames the light goes on from where it was.
        let elapsed = (now - self.last_frame).min(Duration::from_millis(250));
        self.lab.advance(elapsed.as_secs_f32());
        self.last_frame = now;

        if self.lab.take_textures_changed() {
            register_thumbnails(&mut self.egui, &mut self.ui, &self.lab);
        }
        self.run_panel();
        self.keep_good_settings();
        let PhysicalSize { width, height } = self.window.inner_size();
        let panel = self.panel_pixels() as u32;
        let has_view = width > panel && height > 0;
        if has_view {
            self.render_view([panel, 0, width - panel, height], capture)?;
        } else if let Some(path) = capture {
            bail!(
                "cannot write {}: the window is {width}×{height}, which leaves no 3D view beside \
                 the {panel} px panel; give --size wider than {panel}, e.g. --size {}x{}",
                path.display(),
                panel + 320,
                height.max(240)
            );
        }
        self.egui.paint([width, height], panel.min(width));
        self.lab.print_messages();
        if let Err(e) = self.surface.swap_buffers(&self.context) {
            eprintln!("warning: swap buffers failed: {e}");
        }
        let loading = self.lab.environment.is_loading();
        self.marks.frame_done(!loading);
        if self.pixel.after_swap(&self.gl, &mut self.lab) {
            self.window.request_redraw();
        }
        lab_check::trade::live::after_frame(&self.gl, &mut self.lab, &mut self.ui.trade_live);
        if has_view && !loading {
            self.count_non_finite([width - panel, height]);
        } else {
            self.wait_to_count();
        }
        Ok(())
    }

    /// The panel, the exercise's overlay, the quit dialog and the pinned pixel's marker,
    /// and what the user did in them.
    fn run_panel(&mut self) {
        self.ui.pixel = self.pixel.shown(self.lab.settings.size);
        let marker = self
            .pixel
            .pinned()
            .map(|[x, y]| [x + self.panel_pixels() as u32, y]);
        if let Some(live) = self.exercise.as_mut() {
            live.poll(&mut self.lab.messages);
        }
        let (lab, ui, exercise) = (&mut self.lab, &mut self.ui, &mut self.exercise);
        let mut actions = Vec::new();
        self.egui.run(&self.window, |root| {
            egui::Panel::left("lab")
                .exact_size(PANEL_WIDTH)
                .resizable(false)
                .show(root, |panel_ui| {
                    actions = ui::panel(panel_ui, ui, lab, exercise.as_mut());
                });
            if let Some(live) = exercise.as_mut() {
                live.overlay(root);
            }
            actions.extend(ui::quit_dialog(root.ctx(), ui));
            if let Some(at) = marker {
                pinned::draw_marker(root.ctx(), at);
            }
        });
        for action in actions {
            self.act(action);
        }
    }

    /// A value typed into the panel (`inf`, say) that cannot be drawn: keep the last
    /// good settings and say why.
    fn keep_good_settings(&mut self) {
        if let Err(e) = self.lab.settings.validate() {
            self.lab.settings = self.good_settings.clone();
            self.ui.status = format!("error: {e}; the last good value is kept");
        } else if self.lab.settings != self.good_settings {
            self.good_settings = self.lab.settings.clone();
        }
    }

    /// Draws the 3D view into `view` (x, y, width, height in the window) and writes it
    /// to `capture` if asked.
    fn render_view(&mut self, view: [u32; 4], capture: Option<&Path>) -> Result<()> {
        let gl = &self.gl;
        let [x, y, width, height] = view;
        self.lab.settings.size = [width, height];
        self.pixel.before_frame(&self.lab, &self.redraw);
        self.ui
            .trade_live
            .begin_frame(gl, &self.lab.trade.selection);
        self.lab
            .render(gl, [x as i32, y as i32, width as i32, height as i32]);
        (self.ui.trade_live).end_frame(gl, [width, height], &self.lab.trade.selection);
        self.pixel.after_view(gl, view);
        if let Some(path) = capture {
            let image = read_rgb8(gl, view);
            files::save_image(&image, path)?;
        }
        Ok(())
    }

    /// Whether the current program's NaN pixels are counted already, or must wait
    /// (after a save); asks for the frame that will count them when waiting.
    fn wait_to_count(&mut self) -> bool {
        let counted = self.counted_program == Some(*self.lab.program.program);
        let wait = (self.count_not_before).map_or(Duration::ZERO, |at| {
            at.saturating_duration_since(Instant::now())
        });
        if !counted && !wait.is_zero() {
            self.redraw.request(wait); // a frame then, which counts
        }
        counted || !wait.is_zero()
    }

    /// Once per new program, after its first frame with the complete cube map is shown
    /// (so as not to delay it): its NaN and infinite pixels, which the screen shows
    /// black, counted in a float frame and said.
    fn count_non_finite(&mut self, [width, height]: [u32; 2]) {
        if self.wait_to_count() {
            return;
        }
        self.counted_program = Some(*self.lab.program.program);
        match non_finite_warning(&self.gl, &mut self.lab, width, height) {
            Ok(Some(warning)) => {
                eprintln!("{warning}");
                self.ui.status = warning;
                self.window.request_redraw();
            }
            Ok(None) => {}
            Err(e) => eprintln!("warning: cannot count NaN pixels: {e:#}"),
        }
    }
}

/// Makes the current model's textures drawable as thumbnails.
pub(super) fn register_thumbnails(egui: &mut Egui, ui: &mut UiState, lab: &Lab) {
    // GL may give a new texture a deleted one's name: paint the whole panel again.
    egui.painter.forget_panel();
    for index in 0..lab.model.materials().len() {
        for (_, texture) in lab.model.textures_of(index) {
            ui.thumbnails
                .entry(texture)
                .or_insert_with(|| egui.painter.register_native_texture(texture));
        }
    }
}
