//! The cube-map loader as it was before the performance work (commit 1822a72), kept
//! here so that every run measures what the changes bought, side by side: faces
//! decoded one after the other by `image::open` and `to_rgba8`, uploaded level 0 only
//! with `glTexImage2D`, mipmaps by `glGenerateMipmap`. And the OBJ loader before the
//! lab had its own reader: tobj alone, triangulating, one index per vertex.

use std::path::Path;
use std::sync::Arc;

use anyhow::Result;
use common::glow::{self, HasContext};
use glam::{Vec2, Vec3};
use lab_render::gl_name::GlName;
use lab_render::texture::{cube_face_path, CUBE_FACES};

pub fn load_cube_map(gl: &Arc<glow::Context>, folder: &Path) -> Result<GlName<glow::Texture>> {
    let mut faces = Vec::new();
    for face in CUBE_FACES {
        faces.push(image::open(cube_face_path(folder, face)?)?.to_rgba8());
    }
    let texture = GlName::create(gl)?;
    // SAFETY: `texture` was made just above; each face's slice holds width × height
    // RGBA pixels, as the upload says.
    unsafe {
        gl.bind_texture(glow::TEXTURE_CUBE_MAP, Some(*texture));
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
    }
    Ok(texture)
}

/// The previous OBJ loader, as far as the bench counts it: tobj's meshes made into the
/// vertices and indices the lab uploads. Returns triangles, vertices and their bytes.
pub fn load_obj(path: &Path) -> Result<(usize, usize, usize)> {
    let options = tobj::LoadOptions {
        single_index: true,
        triangulate: true,
        ignore_points: true,
        ignore_lines: true,
    };
    let (models, _) = tobj::load_obj(path, &options)?;
    let (mut vertices, mut indices) = (Vec::new(), Vec::new());
    for model in &models {
        let mesh = &model.mesh;
        let base = vertices.len() as u32;
        indices.extend(mesh.indices.iter().map(|i| base + i));
        vertices.extend((0..mesh.positions.len() / 3).map(|i| {
            let at = |data: &[f32], n: usize| data.get(n * i..n * i + n).map(|v| v.to_vec());
            let vector = |data: &[f32], n: usize| at(data, n).unwrap_or(vec![0.0; n]);
            lab_scene::obj::Vertex {
                position: Vec3::from_slice(&mesh.positions[3 * i..3 * i + 3]),
                normal: Vec3::from_slice(&vector(&mesh.normals, 3)),
                tex_coord: Vec2::from_slice(&vector(&mesh.texcoords, 2)),
            }
        }));
    }
    let bytes =
        std::mem::size_of_val(vertices.as_slice()) + std::mem::size_of_val(indices.as_slice());
    Ok((indices.len() / 3, vertices.len(), bytes))
}
