//! The panel's texture: the panel's pixels, kept between frames, painted again only
//! where its shapes changed.

use std::sync::Arc;

use egui::epaint::ClippedShape;
use egui::Rect;
use egui_glow::glow::{self, HasContext};
use lab_render::gl_name::GlName;

/// Where a shape may paint, in points: its bounds within its clip, with a margin for
/// egui's feathering, out to whole pixels.
pub fn bounds(shape: &ClippedShape, ppp: f32) -> Rect {
    let drawn = shape.transform_after_tessellation * shape.shape.visual_bounding_rect();
    let rect = drawn.expand(2.0 / ppp).intersect(shape.clip_rect);
    Rect::from_min_max(
        (rect.min.to_vec2() * ppp).floor().to_pos2() / ppp,
        (rect.max.to_vec2() * ppp).ceil().to_pos2() / ppp,
    )
}

/// The panel's pixels, the shapes they show, and the framebuffer object they live in
/// (deleted with this).
pub struct PanelCache {
    /// The framebuffer's colour, the panel's pixels.
    _texture: GlName<glow::Texture>,
    framebuffer: GlName<glow::Framebuffer>,
    pub pixels: [u32; 2],
    pub ppp: f32,
    /// The shapes painted so far; `None` until the first paint.
    shown: Option<Vec<ClippedShape>>,
}

impl PanelCache {
    pub fn new(gl: &Arc<glow::Context>, [width, height]: [u32; 2], ppp: f32) -> Option<PanelCache> {
        if width == 0 || height == 0 {
            return None;
        }
        let texture = GlName::create(gl).ok()?;
        let framebuffer = GlName::create(gl).ok()?;
        // SAFETY: both objects are this context's, current on this thread; they are
        // deleted as they drop, and the default framebuffer is bound again before
        // returning.
        unsafe {
            gl.bind_texture(glow::TEXTURE_2D, Some(*texture));
            gl.tex_storage_2d(
                glow::TEXTURE_2D,
                1,
                glow::RGBA8,
                width as i32,
                height as i32,
            );
            gl.bind_texture(glow::TEXTURE_2D, None);
            gl.bind_framebuffer(glow::FRAMEBUFFER, Some(*framebuffer));
            gl.framebuffer_texture_2d(
                glow::FRAMEBUFFER,
                glow::COLOR_ATTACHMENT0,
                glow::TEXTURE_2D,
                Some(*texture),
                0,
            );
            let complete =
                gl.check_framebuffer_status(glow::FRAMEBUFFER) == glow::FRAMEBUFFER_COMPLETE;
            gl.bind_framebuffer(glow::FRAMEBUFFER, None);
            complete.then_some(PanelCache {
                _texture: texture,
                framebuffer,
                pixels: [width, height],
                ppp,
                shown: None,
            })
        }
    }

    /// The part of the panel (in points) where `shapes` differ from those shown: `None`
    /// when nothing changed, the whole panel before the first paint.
    pub fn damage(&self, shapes: &[ClippedShape], panel: Rect) -> Option<Rect> {
        let Some(shown) = &self.shown else {
            return Some(panel);
        };
        let mut damage = Rect::NOTHING;
        for index in 0..shown.len().max(shapes.len()) {
            let (old, new) = (shown.get(index), shapes.get(index));
            if old != new {
                for shape in [old, new].into_iter().flatten() {
                    damage = damage.union(bounds(shape, self.ppp));
                }
            }
        }
        damage.is_positive().then_some(damage)
    }

    /// Paints `shapes` where they fall inside `damage`, over a cleared `damage`; binds
    /// `target` again after.
    pub fn repaint(
        &mut self,
        ctx: &egui::Context,
        painter: &mut egui_glow::Painter,
        size: [u32; 2],
        shapes: Vec<ClippedShape>,
        damage: Rect,
        target: Option<glow::Framebuffer>,
    ) {
        let clipped: Vec<ClippedShape> = shapes
            .iter()
            .filter_map(|shape| {
                let clip_rect = shape.clip_rect.intersect(damage);
                clip_rect.is_positive().then(|| ClippedShape {
                    clip_rect,
                    ..shape.clone()
                })
            })
            .collect();
        let primitives = ctx.tessellate(clipped, self.ppp);
        let gl = painter.gl().clone();
        let height = self.pixels[1] as f32;
        let to_pixels = |v: f32| (v * self.ppp).round() as i32;
        let (x, top) = (to_pixels(damage.min.x), to_pixels(damage.min.y));
        let (right, bottom) = (to_pixels(damage.max.x), to_pixels(damage.max.y));
        // SAFETY: binds this cache's own framebuffer and clears inside the damage; `target`
        // is bound again after egui has painted.
        unsafe {
            gl.bind_framebuffer(glow::FRAMEBUFFER, Some(*self.framebuffer));
            gl.disable(glow::FRAMEBUFFER_SRGB);
            gl.enable(glow::SCISSOR_TEST);
            gl.scissor(x, height as i32 - bottom, right - x, bottom - top);
            gl.clear_color(0.0, 0.0, 0.0, 0.0);
            gl.clear(glow::COLOR_BUFFER_BIT);
            gl.disable(glow::SCISSOR_TEST);
        }
        // The viewport is the window's, so egui's coordinates are the window's too; the
        // texture is the panel's width, and what lies beyond it is clipped.
        painter.paint_primitives(size, self.ppp, &primitives);
        // SAFETY: `target` is the caller's live framebuffer (or `None`, the window's).
        unsafe { gl.bind_framebuffer(glow::FRAMEBUFFER, target) };
        self.shown = Some(shapes);
    }

    /// Copies the panel into `target` (`None`: the window's framebuffer) as it is: no
    /// sRGB encoding, as egui's colours are encoded already.
    pub fn copy_to(&self, gl: &glow::Context, target: Option<glow::Framebuffer>) {
        let [width, height] = self.pixels.map(|p| p as i32);
        // SAFETY: reads this cache's framebuffer into `target`, then binds `target` alone.
        unsafe {
            gl.disable(glow::FRAMEBUFFER_SRGB);
            gl.disable(glow::SCISSOR_TEST);
            gl.bind_framebuffer(glow::READ_FRAMEBUFFER, Some(*self.framebuffer));
            gl.bind_framebuffer(glow::DRAW_FRAMEBUFFER, target);
            gl.blit_framebuffer(
                0,
                0,
                width,
                height,
                0,
                0,
                width,
                height,
                glow::COLOR_BUFFER_BIT,
                glow::NEAREST,
            );
            gl.bind_framebuffer(glow::FRAMEBUFFER, target);
        }
    }
}

#[cfg(test)]
mod tests {
    use egui::{Context, Pos2, RawInput, Rect, Slider};

    use crate::window::panel::{PanelFrame, PanelPainter};
    use lab_render::headless::{HeadlessContext, RenderTarget, TargetFormat};

    const SIZE: [u32; 2] = [500, 300];
    const PANEL: u32 = 260;

    /// A panel with a value and a slider, laid out by egui at 1 point per pixel.
    fn frame(ctx: &Context, value: f32) -> PanelFrame {
        let input = RawInput {
            screen_rect: Some(Rect::from_min_size(Pos2::ZERO, [500.0, 300.0].into())),
            ..Default::default()
        };
        let mut value = value;
        let output = ctx.run_ui(input, |root| {
            egui::Panel::left("panel")
                .exact_size(PANEL as f32)
                .resizable(false)
                .show(root, |ui| {
                    ui.heading("Light");
                    ui.add(Slider::new(&mut value, 0.0..=100.0).text("Yaw"));
                    for line in 0..8 {
                        ui.label(format!("line {line}: 0123456789.°"));
                    }
                });
        });
        PanelFrame {
            shapes: output.shapes,
            textures_delta: output.textures_delta,
            pixels_per_point: 1.0,
            size: SIZE,
            panel_pixels: PANEL,
        }
    }

    /// After a change of one value, the panel painted again only where it changed is the
    /// panel painted whole: the same pixels, and fewer of them painted. And the panel
    /// copied from its texture is the panel painted directly.
    #[test]
    fn a_panel_painted_again_in_part_is_the_panel_painted_whole() {
        let context = HeadlessContext::new().unwrap();
        let gl = context.shared_gl();
        let target = RenderTarget::new(&gl, SIZE[0], SIZE[1], TargetFormat::Srgb8).unwrap();
        let ctx = Context::default();
        let mut painter = PanelPainter::new(gl.clone()).unwrap();
        target.bind(&gl);
        let first = painter.paint(&ctx, frame(&ctx, 10.0), Some(*target.framebuffer));
        assert_eq!(first, None, "the first frame is painted directly");
        let second = painter.paint(&ctx, frame(&ctx, 10.0), Some(*target.framebuffer));
        let panel = Rect::from_min_size(Pos2::ZERO, [PANEL as f32, 300.0].into());
        assert_eq!(
            second,
            Some(panel),
            "the second paints the whole panel into its texture"
        );
        // Warm up the atlas with the second value's glyphs, then change the value.
        painter.paint(&ctx, frame(&ctx, 55.0), Some(*target.framebuffer));
        assert_eq!(
            painter.paint(&ctx, frame(&ctx, 55.0), Some(*target.framebuffer)),
            None,
            "an unchanged panel is not painted again"
        );
        painter.paint(&ctx, frame(&ctx, 10.0), Some(*target.framebuffer));
        let damage = painter.paint(&ctx, frame(&ctx, 55.0), Some(*target.framebuffer));
        let damage = damage.expect("a changed value is painted again");
        assert!(
            damage.area() < panel.area() / 4.0,
            "only the slider's row is painted again, not {damage:?}"
        );
        let partly = target.read_rgb8(&gl);

        // The same frame painted whole, by a new egui and painter.
        let (ctx, mut fresh) = (Context::default(), PanelPainter::new(gl.clone()).unwrap());
        let whole_target = RenderTarget::new(&gl, SIZE[0], SIZE[1], TargetFormat::Srgb8).unwrap();
        fresh.paint(&ctx, frame(&ctx, 55.0), Some(*whole_target.framebuffer)); // directly
        let whole = whole_target.read_rgb8(&gl);
        fresh.paint(&ctx, frame(&ctx, 55.0), Some(*whole_target.framebuffer)); // its texture
        let whole_again = whole_target.read_rgb8(&gl);
        let crop = |image: &image::RgbImage| {
            image::imageops::crop_imm(image, 0, 0, PANEL, SIZE[1]).to_image()
        };
        assert!(
            crop(&whole) == crop(&whole_again),
            "its texture differs from painting"
        );
        assert!(
            crop(&partly) == crop(&whole),
            "the part painted again differs"
        );
        painter.destroy();
        fresh.destroy();
    }
}
