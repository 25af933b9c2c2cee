//! Textures and cube maps: colour maps are sRGB, data maps linear, all mipmapped.

use std::path::{Path, PathBuf};

use anyhow::{anyhow, bail, Context as _, Result};
use glow::HasContext;

/// How the texels are to be read: colours are stored sRGB-encoded, data is not.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ColourSpace {
    Srgb,
    Linear,
}

/// The six faces in GL's order (`TEXTURE_CUBE_MAP_POSITIVE_X + i`).
pub const CUBE_FACES: [&str; 6] = ["posx", "negx", "posy", "negy", "posz", "negz"];

/// Decodes an image file to RGBA8; the error names the file.
pub fn read_rgba(path: &Path) -> Result<image::RgbaImage> {
    let image = image::open(path)
        .with_context(|| format!("cannot load image {}: is it a PNG or JPEG?", path.display()))?;
    Ok(image.to_rgba8())
}

/// Uploads a 2D texture, mipmapped, LINEAR_MIPMAP_LINEAR and REPEAT, as the lab's ObjModel.
pub fn load_texture(gl: &glow::Context, path: &Path, space: ColourSpace) -> Result<glow::Texture> {
    let mut image = read_rgba(path)?;
    // OBJ texture coordinates have v = 0 at the bottom, images store the top row first.
    image::imageops::flip_vertical_in_place(&mut image);
    Ok(upload_2d(gl, image.width(), image.height(), &image, space))
}

/// A 1×1 texture of one colour, for maps a material does not have.
pub fn solid_texture(gl: &glow::Context, rgba: [u8; 4], space: ColourSpace) -> glow::Texture {
    upload_2d(gl, 1, 1, &rgba, space)
}

fn upload_2d(
    gl: &glow::Context,
    width: u32,
    height: u32,
    rgba: &[u8],
    space: ColourSpace,
) -> glow::Texture {
    unsafe {
        let texture = gl.create_texture().expect("create texture");
        gl.bind_texture(glow::TEXTURE_2D, Some(texture));
        gl.tex_image_2d(
            glow::TEXTURE_2D,
            0,
            internal_format(space) as i32,
            width as i32,
            height as i32,
            0,
            glow::RGBA,
            glow::UNSIGNED_BYTE,
            glow::PixelUnpackData::Slice(Some(rgba)),
        );
        gl.generate_mipmap(glow::TEXTURE_2D);
        let parameters = [
            (glow::TEXTURE_MIN_FILTER, glow::LINEAR_MIPMAP_LINEAR),
            (glow::TEXTURE_MAG_FILTER, glow::LINEAR),
            (glow::TEXTURE_WRAP_S, glow::REPEAT),
            (glow::TEXTURE_WRAP_T, glow::REPEAT),
        ];
        for (name, value) in parameters {
            gl.tex_parameter_i32(glow::TEXTURE_2D, name, value as i32);
        }
        gl.bind_texture(glow::TEXTURE_2D, None);
        texture
    }
}

fn internal_format(space: ColourSpace) -> u32 {
    match space {
        ColourSpace::Srgb => glow::SRGB8_ALPHA8,
        ColourSpace::Linear => glow::RGBA8,
    }
}

/// The file of one face in a cube-map folder: `posx.png` or `posx.jpg` (or `.jpeg`).
pub fn cube_face_path(folder: &Path, face: &str) -> Result<PathBuf> {
    for extension in ["png", "jpg", "jpeg"] {
        let path = folder.join(format!("{face}.{extension}"));
        if path.is_file() {
            return Ok(path);
        }
    }
    bail!(
        "cube map face missing: {} (expected a .png or .jpg; a cube map folder needs all of {})",
        folder.join(format!("{face}.jpg")).display(),
        CUBE_FACES.join(" ")
    )
}

/// Reads the six faces of a cube-map folder, checking they are square and of one size.
pub fn read_cube_faces(folder: &Path) -> Result<Vec<image::RgbaImage>> {
    if !folder.is_dir() {
        bail!("cube map folder not found: {}", folder.display());
    }
    let mut faces: Vec<image::RgbaImage> = Vec::new();
    for face in CUBE_FACES {
        let path = cube_face_path(folder, face)?;
        let image = read_rgba(&path)?;
        if image.width() != image.height() {
            bail!(
                "cube map face {} is {}×{}: faces must be square",
                path.display(),
                image.width(),
                image.height()
            );
        }
        if let Some(first) = faces.first() {
            if first.dimensions() != image.dimensions() {
                bail!(
                    "cube map face {} is {}×{} but {} is {}×{}: all faces must be the same size",
                    path.display(),
                    image.width(),
                    image.height(),
                    CUBE_FACES[0],
                    first.width(),
                    first.height()
                );
            }
        }
        faces.push(image);
    }
    Ok(faces)
}

/// Uploads a cube map from a folder of six sRGB faces, mipmapped. Faces are used as
/// stored (top row first): that is the orientation GL's cube-map convention expects.
pub fn load_cube_map(gl: &glow::Context, folder: &Path) -> Result<glow::Texture> {
    let faces = read_cube_faces(folder)?;
    unsafe {
        let texture = gl.create_texture().map_err(|e| anyhow!(e))?;
        gl.bind_texture(glow::TEXTURE_CUBE_MAP, Some(texture));
        for (index, face) in faces.iter().enumerate() {
            gl.tex_image_2d(
                glow::TEXTURE_CUBE_MAP_POSITIVE_X + index as u32,
                0,
                glow::SRGB8_ALPHA8 as i32,
                face.width() as i32,
                face.height() as i32,
                0,
                glow::RGBA,
                glow::UNSIGNED_BYTE,
                glow::PixelUnpackData::Slice(Some(face.as_raw())),
            );
        }
        gl.generate_mipmap(glow::TEXTURE_CUBE_MAP);
        let parameters = [
            (glow::TEXTURE_MIN_FILTER, glow::LINEAR_MIPMAP_LINEAR),
            (glow::TEXTURE_MAG_FILTER, glow::LINEAR),
            (glow::TEXTURE_WRAP_S, glow::CLAMP_TO_EDGE),
            (glow::TEXTURE_WRAP_T, glow::CLAMP_TO_EDGE),
            (glow::TEXTURE_WRAP_R, glow::CLAMP_TO_EDGE),
        ];
        for (name, value) in parameters {
            gl.tex_parameter_i32(glow::TEXTURE_CUBE_MAP, name, value as i32);
        }
        gl.bind_texture(glow::TEXTURE_CUBE_MAP, None);
        Ok(texture)
    }
}
