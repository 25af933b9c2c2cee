//! Offscreen framebuffers in the formats the trades need, which the headless
//! `RenderTarget` does not make: an 8-bit UNORM colour buffer (what a shader that
//! encodes by itself writes to) and multisampled buffers for MSAA.

use anyhow::{anyhow, bail, Result};
use glow::HasContext;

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

pub struct Target {
    framebuffer: glow::Framebuffer,
    renderbuffers: [glow::Renderbuffer; 2],
    pub width: u32,
    pub height: u32,
    /// The sample count GL allocated (0 for a plain single-sample buffer).
    pub samples: i32,
}

impl Target {
    /// A framebuffer with a colour and a depth buffer; `samples` 0 is single-sampled.
    /// Fails when GL cannot make it (e.g. more samples than `GL_MAX_SAMPLES`).
    pub fn new(
        gl: &glow::Context,
        width: u32,
        height: u32,
        format: ColourFormat,
        samples: i32,
    ) -> Result<Target> {
        // SAFETY: reading GL's error flags and making a framebuffer need only the
        // current context.
        let framebuffer = unsafe {
            while gl.get_error() != glow::NO_ERROR {}
            gl.create_framebuffer()
        }
        .map_err(|e| anyhow!(e))?;
        // SAFETY: `framebuffer` was made just above.
        unsafe { gl.bind_framebuffer(glow::FRAMEBUFFER, Some(framebuffer)) };
        let size = [width, height];
        let colour = attach(
            gl,
            size,
            samples,
            format.internal_format(),
            glow::COLOR_ATTACHMENT0,
        )?;
        // SAFETY: reads a parameter of the renderbuffer `attach` left bound.
        let allocated = unsafe {
            gl.get_renderbuffer_parameter_i32(glow::RENDERBUFFER, glow::RENDERBUFFER_SAMPLES)
        };
        let depth = attach(
            gl,
            size,
            samples,
            glow::DEPTH_COMPONENT24,
            glow::DEPTH_ATTACHMENT,
        )?;
        let target = Target {
            framebuffer,
            renderbuffers: [colour, depth],
            width,
            height,
            samples: allocated,
        };
        // SAFETY: queries of GL's state and of the framebuffer bound above.
        let (error, status) = unsafe {
            (
                gl.get_error(),
                gl.check_framebuffer_status(glow::FRAMEBUFFER),
            )
        };
        if error != glow::NO_ERROR || status != glow::FRAMEBUFFER_COMPLETE {
            target.delete(gl);
            bail!(
                "{format:?} {width}x{height} with {samples} samples: GL error {error:#x}, \
                 framebuffer status {status:#x}"
            );
        }
        Ok(target)
    }

    pub fn bind(&self, gl: &glow::Context) {
        // SAFETY: the framebuffer is this target's, alive until `delete`.
        unsafe { gl.bind_framebuffer(glow::FRAMEBUFFER, Some(self.framebuffer)) };
    }

    pub fn framebuffer(&self) -> glow::Framebuffer {
        self.framebuffer
    }

    pub fn viewport(&self) -> [i32; 4] {
        [0, 0, self.width as i32, self.height as i32]
    }

    /// Resolves (averages the samples of) a multisampled target into a single-sampled
    /// one of the same size, or copies a single-sampled one.
    pub fn resolve_into(&self, gl: &glow::Context, destination: &Target) {
        let (w, h) = (self.width as i32, self.height as i32);
        // SAFETY: both framebuffers are live targets'; the blit is checked by GL.
        unsafe {
            gl.bind_framebuffer(glow::READ_FRAMEBUFFER, Some(self.framebuffer));
            gl.bind_framebuffer(glow::DRAW_FRAMEBUFFER, Some(destination.framebuffer));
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

    pub fn delete(&self, gl: &glow::Context) {
        // SAFETY: the objects are this target's, and no longer used once deleted.
        unsafe {
            gl.delete_framebuffer(self.framebuffer);
            for buffer in self.renderbuffers {
                gl.delete_renderbuffer(buffer);
            }
        }
    }
}

/// A renderbuffer of `internal_format` (`samples` 0: single-sampled), attached to the
/// bound framebuffer at `attachment`.
fn attach(
    gl: &glow::Context,
    [width, height]: [u32; 2],
    samples: i32,
    internal_format: u32,
    attachment: u32,
) -> Result<glow::Renderbuffer> {
    let (w, h) = (width as i32, height as i32);
    // SAFETY: making a renderbuffer needs only the current context.
    let buffer = unsafe { gl.create_renderbuffer() }.map_err(|e| anyhow!(e))?;
    // SAFETY: `buffer` was made just above and `Target::new` bound a framebuffer; a size
    // or sample count GL cannot take sets a GL error, which `Target::new` checks.
    unsafe {
        gl.bind_renderbuffer(glow::RENDERBUFFER, Some(buffer));
        if samples > 0 {
            gl.renderbuffer_storage_multisample(glow::RENDERBUFFER, samples, internal_format, w, h);
        } else {
            gl.renderbuffer_storage(glow::RENDERBUFFER, internal_format, w, h);
        }
        gl.framebuffer_renderbuffer(
            glow::FRAMEBUFFER,
            attachment,
            glow::RENDERBUFFER,
            Some(buffer),
        );
    }
    Ok(buffer)
}

/// The largest sample count and renderbuffer side this GL allows.
pub fn limits(gl: &glow::Context) -> (i32, i32) {
    // SAFETY: reading two limits needs only the current context.
    unsafe {
        (
            gl.get_parameter_i32(glow::MAX_SAMPLES),
            gl.get_parameter_i32(glow::MAX_RENDERBUFFER_SIZE),
        )
    }
}
