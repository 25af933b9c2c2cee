//! The cube-map loader as it was before the performance work (commit 1822a72), kept
//! here so that every run measures what the changes bought, side by side: faces
//! decoded one after the other by `image::open` and `to_rgba8`, uploaded level 0 only
//! with `glTexImage2D`, mipmaps by `glGenerateMipmap`. (The previous OBJ loader is
//! still in `common`: `obj::load_obj_with_tobj`.)

use std::path::Path;

use anyhow::{anyhow, Result};
use common::glow::{self, HasContext};
use lab_render::texture::{cube_face_path, CUBE_FACES};

pub fn load_cube_map(gl: &glow::Context, folder: &Path) -> Result<glow::Texture> {
    let mut faces = Vec::new();
    for face in CUBE_FACES {
        faces.push(image::open(cube_face_path(folder, face)?)?.to_rgba8());
    }
    // SAFETY: a new texture on the current context; each face's pixels are RGBA8 of
    // the width and height passed with them.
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
        let filter = glow::LINEAR_MIPMAP_LINEAR as i32;
        gl.tex_parameter_i32(glow::TEXTURE_CUBE_MAP, glow::TEXTURE_MIN_FILTER, filter);
        gl.bind_texture(glow::TEXTURE_CUBE_MAP, None);
        Ok(texture)
    }
}
