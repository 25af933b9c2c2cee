//! Offscreen framebuffers in the formats the trades need, which the headless
//! `RenderTarget` does not make: an 8-bit UNORM colour buffer (what a shader that
//! encodes by itself writes to) and multisampled buffers for MSAA.

use std::sync::Arc;

use anyhow::{bail, Result};
use glow::HasContext;
use lab_render::gl_name::GlName;

/// What the colour buffer stores.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ColourFormat {
    /// SRGB8_ALPHA8: the lab's window. With `FRAMEBUFFER_SRGB` on (Lab::render turns it
    /// on), GL encodes the linear shader output with the exact sRGB curve.
    Srgb8,
    /// RGBA8: stores the shader's output as it is; `FRAMEBUFFER_SRGB` does nothing here.
    Unorm8,
    /// RGBA32F: the shader's exact output, unclamped.
    Float32,
}

impl ColourFormat {
    fn internal_format(self) -> u32 {
        match self {
            ColourFormat::Srgb8 => glow::SRGB8_ALPHA8,
            ColourFormat::Unorm8 => glow::RGBA8,
            ColourFormat::Float32 => glow::RGBA32F,
        }
    }
}

/// Deleted with this.
pub struct Target {
    framebuffer: GlName<glow::Framebuffer>,
    _renderbuffers: [GlName<glow::Renderbuffer>; 2],
    pub width: u32,
    pub height: u32,
    /// The sample count GL allocated (0 for a plain single-sample buffer).
    pub samples: i32,
}

impl Target {
    /// A framebuffer with a colour and a depth buffer; `samples` 0 is single-sampled.
    /// Fails when GL cannot make it (e.g. more samples than `GL_MAX_SAMPLES`).
    pub fn new(
        gl: &Arc<glow::Context>,
        width: u32,
        height: u32,
        format: ColourFormat,
        samples: i32,
    ) -> Result<Target> {
        // SAFETY: GL calls on the current context, on names made here and owned by the
        // target; each renderbuffer gets its storage before it is attached.
        unsafe {
            while gl.get_error() != glow::NO_ERROR {}
            let framebuffer = GlName::create(gl)?;
            gl.bind_framebuffer(glow::FRAMEBUFFER, Some(*framebuffer));
            let renderbuffer = |internal_format: u32, attachment: u32| {
                let buffer = GlName::create(gl)?;
                gl.bind_renderbuffer(glow::RENDERBUFFER, Some(*buffer));
                let (w, h) = (width as i32, height as i32);
                if samples > 0 {
                    gl.renderbuffer_storage_multisample(
                        glow::RENDERBUFFER,
                        samples,
                        internal_format,
                        w,
                        h,
                    );
                } else {
                    gl.renderbuffer_storage(glow::RENDERBUFFER, internal_format, w, h);
                }
                gl.framebuffer_renderbuffer(
                    glow::FRAMEBUFFER,
                    attachment,
                    glow::RENDERBUFFER,
                    Some(*buffer),
                );
                Ok::<_, anyhow::Error>(buffer)
            };
            let colour = renderbuffer(format.internal_format(), glow::COLOR_ATTACHMENT0)?;
            let allocated =
                gl.get_renderbuffer_parameter_i32(glow::RENDERBUFFER, glow::RENDERBUFFER_SAMPLES);
            let depth = renderbuffer(glow::DEPTH_COMPONENT24, glow::DEPTH_ATTACHMENT)?;
            let target = Target {
                framebuffer,
                _renderbuffers: [colour, depth],
                width,
                height,
                samples: allocated,
            };
            let error = gl.get_error();
            let status = gl.check_framebuffer_status(glow::FRAMEBUFFER);
            if error != glow::NO_ERROR || status != glow::FRAMEBUFFER_COMPLETE {
                // The names are deleted as `target` drops here.
                bail!(
                    "{format:?} {width}x{height} with {samples} samples: GL error {error:#x}, \
                     framebuffer status {status:#x}"
                );
            }
            Ok(target)
        }
    }

    pub fn bind(&self, gl: &glow::Context) {
        // SAFETY: the framebuffer is this target's, alive as long as it is.
        unsafe { gl.bind_framebuffer(glow::FRAMEBUFFER, Some(*self.framebuffer)) };
    }

    pub fn framebuffer(&self) -> glow::Framebuffer {
        *self.framebuffer
    }

    pub fn viewport(&self) -> [i32; 4] {
        [0, 0, self.width as i32, self.height as i32]
    }

    /// Resolves (averages the samples of) a multisampled target into a single-sampled
    /// one of the same size, or copies a single-sampled one.
    pub fn resolve_into(&self, gl: &glow::Context, destination: &Target) {
        let (w, h) = (self.width as i32, self.height as i32);
        // SAFETY: both framebuffers are targets' own, alive while borrowed; the blit
        // stays within their sizes.
        unsafe {
            gl.bind_framebuffer(glow::READ_FRAMEBUFFER, Some(*self.framebuffer));
            gl.bind_framebuffer(glow::DRAW_FRAMEBUFFER, Some(*destination.framebuffer));
            gl.blit_framebuffer(
                0,
                0,
                w,
                h,
                0,
                0,
                w,
                h,
                glow::COLOR_BUFFER_BIT,
                glow::NEAREST,
            );
            gl.bind_framebuffer(glow::FRAMEBUFFER, None);
        }
    }

    /// The 8-bit codes of an `Srgb8` or `Unorm8` target, top row first.
    pub fn read_codes(&self, gl: &glow::Context) -> Vec<[u8; 3]> {
        self.bind(gl);
        let image = lab_render::headless::read_rgb8(gl, [0, 0, self.width, self.height]);
        image.pixels().map(|p| p.0).collect()
    }

    /// The linear floats of a `Float32` target, top row first.
    pub fn read_linear(&self, gl: &glow::Context) -> Vec<[f32; 3]> {
        self.bind(gl);
        let pixels = lab_render::headless::read_rgba32f(gl, [0, 0, self.width, self.height]);
        pixels.into_iter().map(|[r, g, b, _]| [r, g, b]).collect()
    }
}

/// The largest sample count and renderbuffer side this GL allows.
pub fn limits(gl: &glow::Context) -> (i32, i32) {
    // SAFETY: reads two integer limits of the current context.
    unsafe {
        (
            gl.get_parameter_i32(glow::MAX_SAMPLES),
            gl.get_parameter_i32(glow::MAX_RENDERBUFFER_SIZE),
        )
    }
}
