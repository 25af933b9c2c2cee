//! egui in the window, with the panel kept between frames. On a CPU rasteriser the
//! panel's many small, blended, anti-aliased triangles cost a good part of a frame, so
//! the panel is painted into a texture of its own, and only where its shapes changed (a
//! value while the camera is dragged, say); every frame copies that texture into the
//! window. What egui draws beyond the panel (a pop-up over the 3D view, the exercise
//! overlay) is painted directly each frame, after the copy.

use std::sync::Arc;

use egui::epaint::ClippedShape;
use egui::{Pos2, Rect, TexturesDelta, ViewportId};
use egui_glow::glow;
use winit::event_loop::ActiveEventLoop;
use winit::window::Window;

use super::panel_cache::{bounds, PanelCache};
use crate::observe;

/// What `egui_glow::EguiGlow` does, with the panel kept (see the module's comment).
pub struct Egui {
    pub egui_ctx: egui::Context,
    pub painter: PanelPainter,
    state: egui_winit::State,
    viewport_info: egui::ViewportInfo,
    shapes: Vec<ClippedShape>,
    pixels_per_point: f32,
    textures_delta: TexturesDelta,
    /// Whether a tool watches the widgets ([`observe`]).
    watched: bool,
}

impl Egui {
    pub fn new(
        event_loop: &ActiveEventLoop,
        gl: Arc<glow::Context>,
        pixels_per_point: f32,
    ) -> anyhow::Result<Egui> {
        let painter = PanelPainter::new(gl)?;
        let egui_ctx = egui::Context::default();
        let state = egui_winit::State::new(
            egui_ctx.clone(),
            ViewportId::ROOT,
            event_loop,
            Some(pixels_per_point),
            event_loop.system_theme(),
            Some(painter.egui.max_texture_side()),
        );
        let watched = observe::installed();
        if watched {
            egui_ctx.enable_accesskit();
        }
        Ok(Egui {
            watched,
            egui_ctx,
            painter,
            state,
            viewport_info: Default::default(),
            shapes: Vec::new(),
            pixels_per_point,
            textures_delta: Default::default(),
        })
    }

    pub fn on_window_event(
        &mut self,
        window: &Window,
        event: &winit::event::WindowEvent,
    ) -> egui_winit::EventResponse {
        self.state.on_window_event(window, event)
    }

    /// Lays out the UI; [`Egui::paint`] paints it.
    pub fn run(&mut self, window: &Window, run_ui: impl FnMut(&mut egui::Ui)) {
        let input = self.state.take_egui_input(window);
        let mut output = self.egui_ctx.run_ui(input, run_ui);
        if self.watched {
            if let Some(update) = output.platform_output.accesskit_update.take() {
                observe::tell_widgets(&update, self.egui_ctx.content_rect().size());
            }
        }
        for (_, viewport) in output.viewport_output {
            let mut ignored = Vec::new(); // a single-window app has no other viewport
            egui_winit::process_viewport_commands(
                &self.egui_ctx,
                &mut self.viewport_info,
                viewport.commands,
                window,
                &mut ignored,
            );
        }
        self.state
            .handle_platform_output(window, output.platform_output);
        self.shapes = output.shapes;
        self.pixels_per_point = output.pixels_per_point;
        self.textures_delta.append(output.textures_delta);
    }

    /// Paints the last [`Egui::run`] into the window, `size` pixels, its panel
    /// `panel_pixels` wide at the left.
    pub fn paint(&mut self, size: [u32; 2], panel_pixels: u32) {
        let frame = PanelFrame {
            shapes: std::mem::take(&mut self.shapes),
            textures_delta: std::mem::take(&mut self.textures_delta),
            pixels_per_point: self.pixels_per_point,
            size,
            panel_pixels,
        };
        self.painter.paint(&self.egui_ctx, frame, None);
    }

    pub fn destroy(&mut self) {
        self.painter.destroy();
    }
}

/// One frame of egui's output, and where it goes.
pub struct PanelFrame {
    pub shapes: Vec<ClippedShape>,
    pub textures_delta: TexturesDelta,
    pub pixels_per_point: f32,
    /// The framebuffer's size, pixels.
    pub size: [u32; 2],
    pub panel_pixels: u32,
}

/// egui's painter and the panel's texture.
pub struct PanelPainter {
    pub egui: egui_glow::Painter,
    cache: Option<PanelCache>,
    /// Frames painted; the first is painted directly (see `paint`).
    frames: u64,
}

impl PanelPainter {
    pub fn new(gl: Arc<glow::Context>) -> anyhow::Result<PanelPainter> {
        let egui = egui_glow::Painter::new(gl, "", None, true)
            .map_err(|e| anyhow::anyhow!("cannot start the panel's painter: {e}"))?;
        Ok(PanelPainter {
            egui,
            cache: None,
            frames: 0,
        })
    }

    /// Paints `frame` into `target` (`None`: the window's framebuffer). Returns the part
    /// of the panel painted again, in points (`None`: none, the texture was up to date).
    pub fn paint(
        &mut self,
        ctx: &egui::Context,
        mut frame: PanelFrame,
        target: Option<glow::Framebuffer>,
    ) -> Option<Rect> {
        let atlas_changed = !frame.textures_delta.set.is_empty();
        #[expect(clippy::iter_over_hash_type)] // order does not matter, as in EguiGlow
        for (id, image_deltas) in frame.textures_delta.set.drain() {
            for image_delta in image_deltas {
                self.egui.set_texture(id, &image_delta);
            }
        }
        let (ppp, size) = (frame.pixels_per_point, frame.size);
        let height = size[1] as f32 / ppp;
        let panel =
            Rect::from_min_size(Pos2::ZERO, [frame.panel_pixels as f32 / ppp, height].into());
        // The panel's shapes come first (egui orders shapes by layer): the kept part is the
        // longest start of the list that stays inside the panel. Its border line's outer
        // edge, over the 3D view's first column, counts as inside.
        let edge = panel.expand2([2.0 / ppp, 0.0].into());
        let inside = (frame.shapes.iter())
            .position(|shape| {
                let rect = bounds(shape, ppp);
                rect.is_positive() && !edge.contains_rect(rect) // an empty one paints nothing
            })
            .unwrap_or(frame.shapes.len());
        let direct = frame.shapes.split_off(inside);

        // The first frame is painted directly: the texture's first use makes llvmpipe
        // build more shader variants, which would delay the window's first picture (to
        // the second frame instead).
        self.frames += 1;
        let pixels = [frame.panel_pixels, size[1]];
        if self.frames == 1 {
            self.drop_cache();
        } else if (self.cache.as_ref()).is_none_or(|c| c.pixels != pixels || c.ppp != ppp) {
            self.drop_cache();
            self.cache = PanelCache::new(self.egui.gl(), pixels, ppp);
        }
        let mut damage = None;
        match &mut self.cache {
            Some(cache) => {
                damage = match atlas_changed {
                    true => Some(panel),
                    false => cache.damage(&frame.shapes, panel),
                };
                if let Some(damage) = damage {
                    cache.repaint(ctx, &mut self.egui, size, frame.shapes, damage, target);
                }
                cache.copy_to(self.egui.gl(), target);
                self.paint_directly(ctx, size, ppp, direct);
            }
            // No framebuffer object: paint it all, every frame.
            None => {
                frame.shapes.extend(direct);
                self.paint_directly(ctx, size, ppp, frame.shapes);
            }
        }
        #[expect(clippy::iter_over_hash_type)] // order does not matter, as in EguiGlow
        for id in frame.textures_delta.free.drain() {
            self.egui.free_texture(id);
        }
        damage
    }

    fn paint_directly(
        &mut self,
        ctx: &egui::Context,
        size: [u32; 2],
        ppp: f32,
        shapes: Vec<ClippedShape>,
    ) {
        if !shapes.is_empty() {
            let primitives = ctx.tessellate(shapes, ppp);
            self.egui.paint_primitives(size, ppp, &primitives);
        }
    }

    /// Paints the whole panel at the next frame, e.g. when textures it shows changed.
    pub fn forget_panel(&mut self) {
        self.drop_cache();
    }

    /// Makes a GL texture drawable in the panel.
    pub fn register_native_texture(&mut self, texture: glow::Texture) -> egui::TextureId {
        self.egui.register_native_texture(texture)
    }

    fn drop_cache(&mut self) {
        self.cache = None; // its GL objects are deleted as it drops
    }

    pub fn destroy(&mut self) {
        self.drop_cache();
        self.egui.destroy();
    }
}
