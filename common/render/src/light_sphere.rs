//! The light, drawn as a small unlit yellow sphere, as in the original program.

use std::sync::Arc;

use anyhow::Result;
use glam::{Mat4, Vec2, Vec3, Vec4};
use glow::HasContext;

use crate::model::{upload_mesh, Mesh};
use crate::shader::{build_program, Program};
use lab_scene::obj::Vertex;

pub const VERTEX_SHADER: &str = "#version 330
in vec3 positionAttribute;
uniform mat4 modelToClipTransform;
void main() { gl_Position = modelToClipTransform * vec4(positionAttribute, 1.0); }
";

pub const FRAGMENT_SHADER: &str = "#version 330
uniform vec4 colour;
out vec4 fragmentColor;
void main() { fragmentColor = colour; }
";

pub struct LightSphere {
    program: Program,
    mesh: Mesh,
    index_count: i32,
}

impl LightSphere {
    pub fn new(gl: &Arc<glow::Context>) -> Result<LightSphere> {
        let program = build_program(
            gl,
            ("light_sphere.vert".as_ref(), VERTEX_SHADER),
            ("light_sphere.frag".as_ref(), FRAGMENT_SHADER),
        )?;
        let (vertices, indices) = unit_sphere(16, 8);
        let mesh = upload_mesh(gl, &vertices, &indices)?;
        Ok(LightSphere {
            program,
            mesh,
            index_count: indices.len() as i32,
        })
    }

    pub fn draw(&mut self, gl: &glow::Context, world_to_clip: Mat4, position: Vec3, radius: f32) {
        let model_to_world =
            Mat4::from_translation(position) * Mat4::from_scale(Vec3::splat(radius));
        // SAFETY: the program is this context's, which is current on this thread.
        unsafe { gl.use_program(Some(*self.program.program)) };
        self.program
            .set_uniform(gl, "modelToClipTransform", world_to_clip * model_to_world);
        self.program
            .set_uniform(gl, "colour", Vec4::new(1.0, 1.0, 0.0, 1.0));
        // SAFETY: the vertex array is this context's too.
        unsafe { gl.bind_vertex_array(Some(*self.mesh.vertex_array)) };
        // SAFETY: the bound vertex array's index buffer holds `index_count` indices.
        unsafe { gl.draw_elements(glow::TRIANGLES, self.index_count, glow::UNSIGNED_INT, 0) };
        // SAFETY: unbinding needs no name.
        unsafe { gl.bind_vertex_array(None) };
    }
}

/// A latitude/longitude sphere of radius 1, counter-clockwise seen from outside.
pub fn unit_sphere(segments: u32, rings: u32) -> (Vec<Vertex>, Vec<u32>) {
    let mut vertices = Vec::new();
    for ring in 0..=rings {
        let polar = std::f32::consts::PI * ring as f32 / rings as f32;
        for segment in 0..=segments {
            let azimuth = std::f32::consts::TAU * segment as f32 / segments as f32;
            let normal = Vec3::new(
                polar.sin() * azimuth.sin(),
                polar.cos(),
                polar.sin() * azimuth.cos(),
            );
            let tex_coord = Vec2::new(
                segment as f32 / segments as f32,
                1.0 - ring as f32 / rings as f32,
            );
            vertices.push(Vertex {
                position: normal,
                normal,
                tex_coord,
            });
        }
    }
    let mut indices = Vec::new();
    let row = segments + 1;
    for ring in 0..rings {
        for segment in 0..segments {
            let top = ring * row + segment;
            let bottom = top + row;
            indices.extend([top, bottom, top + 1, top + 1, bottom, bottom + 1]);
        }
    }
    (vertices, indices)
}
