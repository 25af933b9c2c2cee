//! Rendering without a window: a GL context drawing into a framebuffer object, read
//! back to an image. The context comes from the first of three ways that works here.

use std::sync::Arc;

use anyhow::{bail, Result};
use glow::HasContext;

use crate::gl_name::GlName;
use crate::lab::Lab;

mod context;
#[cfg(not(target_vendor = "apple"))]
mod egl_device;
mod hidden_window;
#[cfg(all(unix, not(target_vendor = "apple")))]
mod surfaceless;

pub use context::{HeadlessContext, HeadlessWay};

/// What the colour buffer stores: sRGB-encoded bytes (a PNG) or exact linear floats.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TargetFormat {
    Srgb8,
    Float32,
}

/// An offscreen framebuffer with a colour and a depth buffer, deleted with this.
pub struct RenderTarget {
    pub framebuffer: GlName<glow::Framebuffer>,
    _renderbuffers: [GlName<glow::Renderbuffer>; 2],
    pub width: u32,
    pub height: u32,
    pub format: TargetFormat,
}

impl RenderTarget {
    pub fn new(
        gl: &Arc<glow::Context>,
        width: u32,
        height: u32,
        format: TargetFormat,
    ) -> Result<RenderTarget> {
        let colour_format = match format {
            TargetFormat::Srgb8 => glow::SRGB8_ALPHA8,
            TargetFormat::Float32 => glow::RGBA32F,
        };
        // SAFETY: a query of the context, which is current on this thread.
        let largest = unsafe { gl.get_parameter_i32(glow::MAX_RENDERBUFFER_SIZE) }.max(1) as u32;
        if width > largest || height > largest {
            bail!(
                "size {width}x{height} is too large to render here: this driver's largest \
                 render target is {largest}x{largest}; give a smaller --size"
            );
        }
        let framebuffer = GlName::create(gl)?;
        let colour = GlName::create(gl)?;
        let depth = GlName::create(gl)?;
        let attachments = [
            (&colour, colour_format, glow::COLOR_ATTACHMENT0),
            (&depth, glow::DEPTH_COMPONENT24, glow::DEPTH_ATTACHMENT),
        ];
        // SAFETY: the names are this context's, which is current on this thread.
        unsafe { gl.bind_framebuffer(glow::FRAMEBUFFER, Some(*framebuffer)) };
        for (renderbuffer, storage, attachment) in attachments {
            let (w, h) = (width as i32, height as i32);
            // SAFETY: as above.
            unsafe { gl.bind_renderbuffer(glow::RENDERBUFFER, Some(**renderbuffer)) };
            // SAFETY: storage for the bound renderbuffer, of a size checked above.
            unsafe { gl.renderbuffer_storage(glow::RENDERBUFFER, storage, w, h) };
            let (target, kind) = (glow::FRAMEBUFFER, glow::RENDERBUFFER);
            // SAFETY: as above, to the bound framebuffer.
            unsafe { gl.framebuffer_renderbuffer(target, attachment, kind, Some(**renderbuffer)) };
        }
        // SAFETY: a query of the bound framebuffer.
        let status = unsafe { gl.check_framebuffer_status(glow::FRAMEBUFFER) };
        if status != glow::FRAMEBUFFER_COMPLETE {
            // (The names made are deleted as they drop here.)
            // Incomplete attachments, when the size is allowed, mean the driver
            // could not allocate them: the size is too large for its memory.
            bail!(
                "cannot render at {width}x{height}: the size is too large for the driver's \
                 memory (framebuffer status {status:#x}); give a smaller --size"
            );
        }
        Ok(RenderTarget {
            framebuffer,
            _renderbuffers: [colour, depth],
            width,
            height,
            format,
        })
    }

    pub fn bind(&self, gl: &glow::Context) {
        // SAFETY: the framebuffer is this context's, which is current on this thread.
        unsafe { gl.bind_framebuffer(glow::FRAMEBUFFER, Some(*self.framebuffer)) };
    }

    pub fn viewport(&self) -> [i32; 4] {
        [0, 0, self.width as i32, self.height as i32]
    }

    /// The sRGB-encoded colours, top row first.
    pub fn read_rgb8(&self, gl: &glow::Context) -> image::RgbImage {
        self.bind(gl);
        read_rgb8(gl, [0, 0, self.width, self.height])
    }

    /// Linear RGBA floats, top row first: exact values, NaN and Inf included.
    pub fn read_rgba32f(&self, gl: &glow::Context) -> Vec<[f32; 4]> {
        self.bind(gl);
        read_rgba32f(gl, [0, 0, self.width, self.height])
    }
}

/// Reads a rectangle (x, y, width, height) of the bound framebuffer as RGB bytes,
/// top row first (GL reads bottom-up).
pub fn read_rgb8(gl: &glow::Context, [x, y, width, height]: [u32; 4]) -> image::RgbImage {
    let row = width as usize * 3;
    let mut pixels = vec![0u8; row * height as usize];
    let data = glow::PixelPackData::Slice(Some(&mut pixels));
    // SAFETY: with rows packed byte by byte, GL writes width × height RGB bytes: the
    // slice's length. The context is current on this thread (as for every `gl` here).
    unsafe {
        gl.pixel_store_i32(glow::PACK_ALIGNMENT, 1);
        gl.read_pixels(
            x as i32,
            y as i32,
            width as i32,
            height as i32,
            glow::RGB,
            glow::UNSIGNED_BYTE,
            data,
        );
    }
    kernels::texels::flip_rows(&mut pixels, row);
    image::RgbImage::from_raw(width, height, pixels).expect("buffer size")
}

/// Reads a rectangle (x, y, width, height) of the bound framebuffer as linear RGBA
/// floats, top row first: exact values, NaN and Inf included.
pub fn read_rgba32f(gl: &glow::Context, [x, y, width, height]: [u32; 4]) -> Vec<[f32; 4]> {
    let (w, h) = (width as usize, height as usize);
    let mut pixels = vec![[0f32; 4]; w * h];
    let data = glow::PixelPackData::Slice(Some(bytemuck::cast_slice_mut(&mut pixels)));
    // SAFETY: GL writes width × height RGBA floats (16-byte rows need no padding under
    // any pack alignment): the slice's length.
    unsafe {
        gl.read_pixels(
            x as i32,
            y as i32,
            width as i32,
            height as i32,
            glow::RGBA,
            glow::FLOAT,
            data,
        );
    }
    pixels.chunks_exact(w).rev().flatten().copied().collect()
}

/// Renders one frame of a loaded lab into a new target of the given format.
pub fn render_frame(
    gl: &Arc<glow::Context>,
    lab: &mut Lab,
    width: u32,
    height: u32,
    format: TargetFormat,
) -> Result<RenderTarget> {
    let target = RenderTarget::new(gl, width, height, format)?;
    target.bind(gl);
    lab.render(gl, target.viewport());
    // SAFETY: glFinish takes no arguments.
    unsafe { gl.finish() };
    Ok(target)
}

/// One frame as sRGB bytes, what a PNG holds; the default framebuffer is bound after.
pub fn render_srgb(
    gl: &Arc<glow::Context>,
    lab: &mut Lab,
    width: u32,
    height: u32,
) -> Result<image::RgbImage> {
    let target = render_frame(gl, lab, width, height, TargetFormat::Srgb8)?;
    let image = target.read_rgb8(gl);
    drop(target);
    // SAFETY: binding the default framebuffer needs no name.
    unsafe { gl.bind_framebuffer(glow::FRAMEBUFFER, None) };
    Ok(image)
}

/// A warning when the lab's frame at this size has NaN or infinite pixels (which an
/// 8-bit image or the screen shows black), from a float frame; the default framebuffer
/// is bound after.
pub fn non_finite_warning(
    gl: &Arc<glow::Context>,
    lab: &mut Lab,
    width: u32,
    height: u32,
) -> Result<Option<String>> {
    let target = render_frame(gl, lab, width, height, TargetFormat::Float32)?;
    let pixels = target.read_rgba32f(gl);
    drop(target);
    // SAFETY: as above.
    unsafe { gl.bind_framebuffer(glow::FRAMEBUFFER, None) };
    Ok(FrameStats::of(&pixels).non_finite_warning(pixels.len()))
}

/// Min, max and mean of a linear frame's colour channels, and its NaN/Inf pixels.
#[derive(Clone, Debug, PartialEq)]
pub struct FrameStats {
    pub min: [f32; 3],
    pub max: [f32; 3],
    pub mean: [f64; 3],
    pub non_finite_pixels: usize,
}

impl FrameStats {
    /// A warning when some of `total` pixels are NaN or infinite, which an 8-bit image
    /// shows black.
    pub fn non_finite_warning(&self, total: usize) -> Option<String> {
        (self.non_finite_pixels > 0).then(|| {
            format!(
                "warning: {} of {total} pixels are NaN or infinite (a division by zero, or \
                 a pow, sqrt or log of a negative number, in the shader?); they are black in \
                 the image",
                self.non_finite_pixels
            )
        })
    }

    pub fn of(pixels: &[[f32; 4]]) -> FrameStats {
        let mut stats = FrameStats {
            min: [f32::INFINITY; 3],
            max: [f32::NEG_INFINITY; 3],
            mean: [0.0; 3],
            non_finite_pixels: 0,
        };
        let mut finite = 0usize;
        for pixel in pixels {
            if pixel[..3].iter().any(|c| !c.is_finite()) {
                stats.non_finite_pixels += 1;
                continue;
            }
            finite += 1;
            for (c, &value) in pixel[..3].iter().enumerate() {
                stats.min[c] = stats.min[c].min(value);
                stats.max[c] = stats.max[c].max(value);
                stats.mean[c] += value as f64;
            }
        }
        for mean in &mut stats.mean {
            *mean /= finite.max(1) as f64;
        }
        stats
    }
}

impl std::fmt::Display for FrameStats {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        let rgb = |v: [f64; 3]| format!("({:.6}, {:.6}, {:.6})", v[0], v[1], v[2]);
        let wide = |v: [f32; 3]| v.map(f64::from);
        writeln!(f, "linear RGB min:  {}", rgb(wide(self.min)))?;
        writeln!(f, "linear RGB max:  {}", rgb(wide(self.max)))?;
        writeln!(f, "linear RGB mean: {}", rgb(self.mean))?;
        write!(f, "non-finite pixels: {}", self.non_finite_pixels)
    }
}
