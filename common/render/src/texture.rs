//! Textures and cube maps: colour maps are sRGB, data maps linear, all mipmapped.
//!
//! Loading is tuned for big cube maps (six 2048² JPEGs is 100 MB of texels): the faces
//! are decoded on worker threads straight into RGBA buffers, their mipmaps made there
//! too (by the `kernels` crate, optimised even in debug builds), and each texture's
//! storage is allocated once.

mod cache;
mod cube;
mod decode;
mod limits;

use std::path::Path;
use std::sync::Arc;

use anyhow::{bail, Result};
use glow::HasContext;

use crate::gl_name::GlName;

pub use cache::TextureCache;
pub use cube::read_cube_faces;
pub use cube::{
    check_cube_map_folder, cube_face_path, load_cube_map, CubeMapDecode, CubeMapUpload, Uploading,
    CUBE_FACES,
};
use decode::read_rgba_within;
pub use decode::{read_rgba, MAX_IMAGE_SIDE};
pub use limits::gl_limit;
use limits::{check_texture_fits, check_upload, clear_gl_errors};
/// `level0` followed by its mip levels down to 1×1, each texel the mean of a 2×2 block
/// of the level above: in linear light for an sRGB texture's colour channels, as stored
/// for alpha and data.
pub fn with_mip_levels(level0: image::RgbaImage, space: ColourSpace) -> Vec<image::RgbaImage> {
    kernels::mipmap::with_mip_levels(level0, space == ColourSpace::Srgb)
}

/// How the texels are to be read: colours are stored sRGB-encoded, data is not.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ColourSpace {
    Srgb,
    Linear,
}

/// Uploads a 2D texture, mipmapped, LINEAR_MIPMAP_LINEAR and REPEAT, as the lab's ObjModel.
pub fn load_texture(
    gl: &Arc<glow::Context>,
    path: &Path,
    space: ColourSpace,
) -> Result<GlName<glow::Texture>> {
    load_texture_from(gl, path, space, None)
}

/// [`load_texture`], with its levels if [`decode_early`] made them.
pub fn load_texture_from(
    gl: &Arc<glow::Context>,
    path: &Path,
    space: ColourSpace,
    early: Option<Vec<image::RgbaImage>>,
) -> Result<GlName<glow::Texture>> {
    let max_side = gl_limit(gl, glow::MAX_TEXTURE_SIZE);
    check_texture_fits(gl, path, max_side)?;
    let fits =
        |levels: &Vec<image::RgbaImage>| levels[0].width().max(levels[0].height()) <= max_side;
    let levels = match early.filter(fits) {
        Some(levels) => levels,
        None => decode_levels(path, space, max_side)?,
    };
    let (width, height) = levels[0].dimensions();
    clear_gl_errors(gl);
    let texture = upload_2d(gl, &levels, space)?;
    if let Err(e) = check_upload(gl) {
        bail!(
            "texture {} ({width}×{height}) could not be uploaded: {e}",
            path.display()
        );
    }
    Ok(texture)
}

/// A texture file's levels, rows flipped for GL.
fn decode_levels(path: &Path, space: ColourSpace, max_side: u32) -> Result<Vec<image::RgbaImage>> {
    let mut image = read_rgba_within(path, max_side)?;
    // OBJ texture coordinates have v = 0 at the bottom, images store the top row first.
    let width = image.width();
    kernels::texels::flip_rows(&mut image, width as usize * 4);
    Ok(with_mip_levels(image, space))
}

/// A texture's levels decoded before there is a GL context, if its file declares a size
/// every driver takes; `None` otherwise, or if it cannot be read (its upload then reads
/// it again and says why).
pub fn decode_early(path: &Path, space: ColourSpace) -> Option<Vec<image::RgbaImage>> {
    const EARLY_SIDE: u32 = 4096;
    let (width, height) = limits::declared_size(path)?;
    (width.max(height) <= EARLY_SIDE)
        .then(|| decode_levels(path, space, EARLY_SIDE).ok())
        .flatten()
}

/// A 1×1 texture of one colour, for maps a material does not have.
pub fn solid_texture(
    gl: &Arc<glow::Context>,
    rgba: [u8; 4],
    space: ColourSpace,
) -> Result<GlName<glow::Texture>> {
    let image = image::RgbaImage::from_raw(1, 1, rgba.to_vec()).expect("one texel");
    upload_2d(gl, &[image], space)
}

/// White as a colour map: 1 wherever it is sampled, like [`solid_texture`], but sRGB and
/// mipmapped (2×2 and 1×1) like the colour maps it stands in for. llvmpipe compiles a
/// program once per combination of texture kinds it is drawn with, so a model whose
/// materials mix a real map and this default then costs one compile, not two: half the
/// wait after a shader edit, and at start-up.
pub fn white_colour_map(gl: &Arc<glow::Context>) -> Result<GlName<glow::Texture>> {
    let image = image::RgbaImage::from_pixel(2, 2, image::Rgba([255; 4]));
    upload_2d(
        gl,
        &with_mip_levels(image, ColourSpace::Srgb),
        ColourSpace::Srgb,
    )
}

/// Uploads every level given, level 0 first.
fn upload_2d(
    gl: &Arc<glow::Context>,
    levels: &[image::RgbaImage],
    space: ColourSpace,
) -> Result<GlName<glow::Texture>> {
    let texture = GlName::create(gl)?;
    // SAFETY: the texture is this context's, which is current on this thread.
    unsafe { gl.bind_texture(glow::TEXTURE_2D, Some(*texture)) };
    let storage = allocate(gl, glow::TEXTURE_2D, levels, space);
    for (level, image) in levels.iter().enumerate() {
        upload_level(gl, glow::TEXTURE_2D, level, image, space, storage);
    }
    let parameters = [
        (glow::TEXTURE_MIN_FILTER, glow::LINEAR_MIPMAP_LINEAR),
        (glow::TEXTURE_MAG_FILTER, glow::LINEAR),
        (glow::TEXTURE_WRAP_S, glow::REPEAT),
        (glow::TEXTURE_WRAP_T, glow::REPEAT),
    ];
    for (name, value) in parameters {
        // SAFETY: the context is current, with the texture bound.
        unsafe { gl.tex_parameter_i32(glow::TEXTURE_2D, name, value as i32) };
    }
    // SAFETY: unbinding needs no name.
    unsafe { gl.bind_texture(glow::TEXTURE_2D, None) };
    Ok(texture)
}

/// Allocates all levels at once where the context can (GL 4.2 or ARB_texture_storage):
/// Mesa otherwise allocates per image, then again when the texture is first drawn and
/// copies it all (for a big cube map, much more memory touched). `false` when it
/// cannot, and each level is then specified with `glTexImage2D`.
fn allocate(
    gl: &glow::Context,
    target: u32,
    levels: &[image::RgbaImage],
    space: ColourSpace,
) -> bool {
    let version = gl.version();
    let has_storage = (version.major, version.minor) >= (4, 2)
        || gl.supported_extensions().contains("GL_ARB_texture_storage");
    if has_storage {
        let (width, height) = levels[0].dimensions();
        let count = levels.len() as i32;
        let format = internal_format(space);
        // SAFETY: storage for the texture bound at `target` on the current context.
        unsafe { gl.tex_storage_2d(target, count, format, width as i32, height as i32) };
    }
    has_storage
}

fn upload_level(
    gl: &glow::Context,
    target: u32,
    level: usize,
    image: &image::RgbaImage,
    space: ColourSpace,
    allocated: bool,
) {
    let (width, height) = (image.width() as i32, image.height() as i32);
    let texels = glow::PixelUnpackData::Slice(Some(image.as_raw()));
    let (format, kind) = (glow::RGBA, glow::UNSIGNED_BYTE);
    if allocated {
        let (x, y) = (0, 0);
        // SAFETY: the bound texture's level, allocated above at this size; the slice
        // holds width × height RGBA texels.
        unsafe {
            gl.tex_sub_image_2d(
                target,
                level as i32,
                x,
                y,
                width,
                height,
                format,
                kind,
                texels,
            )
        };
    } else {
        let internal = internal_format(space) as i32;
        // SAFETY: the bound texture's level; the slice holds width × height RGBA texels.
        unsafe {
            gl.tex_image_2d(
                target,
                level as i32,
                internal,
                width,
                height,
                0,
                format,
                kind,
                texels,
            )
        };
    }
}

fn internal_format(space: ColourSpace) -> u32 {
    match space {
        ColourSpace::Srgb => glow::SRGB8_ALPHA8,
        ColourSpace::Linear => glow::RGBA8,
    }
}
