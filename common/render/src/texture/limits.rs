//! What the driver can hold: its size limits, the errors an upload leaves, and a proxy
//! check of a cube map before its faces are decoded.

use std::path::Path;

use anyhow::{bail, Result};
use glow::HasContext;

use super::{cube_face_path, internal_format, ColourSpace, CUBE_FACES, MAX_IMAGE_SIDE};
use lab_scene::files::{self, Kind};

/// A GL size limit such as `MAX_TEXTURE_SIZE`, at most [`MAX_IMAGE_SIDE`].
pub fn gl_limit(gl: &glow::Context, name: u32) -> u32 {
    // SAFETY: a query of the context current on this thread.
    let value = unsafe { gl.get_parameter_i32(name) };
    (value.max(1) as u32).min(MAX_IMAGE_SIDE)
}

pub(super) fn clear_gl_errors(gl: &glow::Context) {
    for _ in 0..16 {
        // SAFETY: as above.
        if unsafe { gl.get_error() } == glow::NO_ERROR {
            break;
        }
    }
}

/// The GL error an upload left, in words: a texture the driver cannot hold is otherwise
/// black with no message.
pub(super) fn check_upload(gl: &glow::Context) -> Result<()> {
    // SAFETY: as above.
    match unsafe { gl.get_error() } {
        glow::NO_ERROR => Ok(()),
        glow::OUT_OF_MEMORY => bail!("the driver is out of memory for it (GL_OUT_OF_MEMORY)"),
        glow::INVALID_VALUE => bail!("the driver refused its size (GL_INVALID_VALUE)"),
        other => bail!("the driver reported GL error {other:#x}"),
    }
}

/// Asks the driver, before anything is decoded, whether it can hold a mipmapped cube
/// map of the first face's size. The check after the upload stays, for drivers whose
/// proxies say yes too easily.
pub(super) fn check_cube_map_fits(gl: &glow::Context, folder: &Path, max_side: u32) -> Result<()> {
    let Ok(first) = cube_face_path(folder, CUBE_FACES[0]) else {
        return Ok(()); // the decoding reports the missing face in order
    };
    let Some((width, height)) = declared_size(&first) else {
        return Ok(()); // and what is wrong with it
    };
    if width != height || width > max_side {
        return Ok(());
    }
    if !fits(gl, glow::PROXY_TEXTURE_CUBE_MAP, width, height) {
        bail!(
            "cube map {}: the driver cannot hold {width}×{width} faces (it refuses that size, \
             for its memory, though its limit is {max_side}×{max_side}); try smaller faces",
            folder.display()
        );
    }
    Ok(())
}

/// The same for a 2D texture: a size the driver cannot hold is refused before the
/// image is decoded (which for a big one takes seconds and gigabytes).
pub(super) fn check_texture_fits(gl: &glow::Context, path: &Path, max_side: u32) -> Result<()> {
    let Some((width, height)) = declared_size(path) else {
        return Ok(()); // the decoding says what is wrong
    };
    if width <= max_side && height <= max_side && !fits(gl, glow::PROXY_TEXTURE_2D, width, height) {
        bail!(
            "texture {} is {width}×{height}: the driver cannot hold a texture that large \
             (it refuses that size, for its memory, though its limit is {max_side}×{max_side})",
            path.display()
        );
    }
    Ok(())
}

/// The size a regular image file's header declares, if it can be read.
pub(super) fn declared_size(path: &Path) -> Option<(u32, u32)> {
    let (file, _) = files::open(path, Kind::Image).ok()?;
    let reader = image::ImageReader::new(std::io::BufReader::new(file));
    let size = reader.with_guessed_format().ok()?.into_dimensions().ok()?;
    (size.0 > 0 && size.1 > 0).then_some(size)
}

/// Whether a mipmapped sRGB texture of this size fits, asked of a proxy texture (its
/// width reads 0 at a level the driver cannot hold).
fn fits(gl: &glow::Context, proxy: u32, width: u32, height: u32) -> bool {
    clear_gl_errors(gl);
    let levels = 32 - width.max(height).leading_zeros();
    let format = internal_format(ColourSpace::Srgb) as i32;
    let mut fits = true;
    for level in 0..levels as i32 {
        let w = (width >> level).max(1) as i32;
        let h = (height >> level).max(1) as i32;
        let (pixels, kind) = (glow::PixelUnpackData::Slice(None), glow::UNSIGNED_BYTE);
        // SAFETY: a proxy texture takes no texels (`pixels` is none) and holds nothing.
        unsafe { gl.tex_image_2d(proxy, level, format, w, h, 0, glow::RGBA, kind, pixels) };
        // SAFETY: a query of that proxy level.
        let width_held =
            unsafe { gl.get_tex_level_parameter_i32(proxy, level, glow::TEXTURE_WIDTH) };
        fits &= width_held != 0;
    }
    clear_gl_errors(gl);
    fits
}
