//! What the driver can hold: its size limits, the errors an upload leaves, and a proxy
//! check of a cube map before its faces are decoded.

use std::path::Path;

use anyhow::{bail, Result};
use glow::HasContext;

use super::{cube_face_path, internal_format, ColourSpace, CUBE_FACES, MAX_IMAGE_SIDE};

/// A GL size limit such as `MAX_TEXTURE_SIZE`, at most [`MAX_IMAGE_SIDE`].
pub fn gl_limit(gl: &glow::Context, name: u32) -> u32 {
    let value = unsafe { gl.get_parameter_i32(name) };
    (value.max(1) as u32).min(MAX_IMAGE_SIDE)
}

pub(super) fn clear_gl_errors(gl: &glow::Context) {
    for _ in 0..16 {
        if unsafe { gl.get_error() } == glow::NO_ERROR {
            break;
        }
    }
}

/// The GL error an upload left, in words: a texture the driver cannot hold is otherwise
/// black with no message.
pub(super) fn check_upload(gl: &glow::Context) -> Result<()> {
    match unsafe { gl.get_error() } {
        glow::NO_ERROR => Ok(()),
        glow::OUT_OF_MEMORY => bail!("the driver is out of memory for it (GL_OUT_OF_MEMORY)"),
        glow::INVALID_VALUE => bail!("the driver refused its size (GL_INVALID_VALUE)"),
        other => bail!("the driver reported GL error {other:#x}"),
    }
}

/// Asks the driver, before anything is decoded, whether it can hold a mipmapped cube
/// map of the first face's size (a proxy texture: its width reads 0 when it cannot).
/// The check after the upload stays, for drivers whose proxies say yes too easily.
pub(super) fn check_cube_map_fits(gl: &glow::Context, folder: &Path, max_side: u32) -> Result<()> {
    let Ok(first) = cube_face_path(folder, CUBE_FACES[0]) else {
        return Ok(()); // the decoding reports the missing face in order
    };
    let Ok((width, height)) = image::image_dimensions(&first) else {
        return Ok(()); // and what is wrong with it
    };
    if width != height || width == 0 || width > max_side {
        return Ok(());
    }
    let fits = unsafe {
        clear_gl_errors(gl);
        let levels = 32 - width.leading_zeros();
        let mut fits = true;
        for level in 0..levels {
            let side = (width >> level).max(1) as i32;
            let format = internal_format(ColourSpace::Srgb) as i32;
            let (pixels, kind) = (glow::PixelUnpackData::Slice(None), glow::UNSIGNED_BYTE);
            let proxy = glow::PROXY_TEXTURE_CUBE_MAP;
            gl.tex_image_2d(
                proxy,
                level as i32,
                format,
                side,
                side,
                0,
                glow::RGBA,
                kind,
                pixels,
            );
            fits &= gl.get_tex_level_parameter_i32(proxy, level as i32, glow::TEXTURE_WIDTH) != 0;
        }
        clear_gl_errors(gl);
        fits
    };
    if !fits {
        bail!(
            "cube map {}: the driver cannot hold {width}×{width} faces (it refuses that size, \
             for its memory, though its limit is {max_side}×{max_side}); try smaller faces",
            folder.display()
        );
    }
    Ok(())
}
