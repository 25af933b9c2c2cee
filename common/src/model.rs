//! A loaded OBJ on the GPU: one vertex buffer, one index buffer, a chunk per material,
//! and each material's textures (or the defaults, with a warning, when one fails).

use std::path::Path;

use anyhow::{anyhow, Result};
use glam::{Mat3, Mat4, Vec3};
use glow::HasContext;

use crate::obj::{self, Material, ObjData, Vertex};
use crate::settings::MaterialSettings;
use crate::shader::Program;
use crate::texture::{self, ColourSpace};

/// Texture units, as in the lab.
pub const TU_DIFFUSE: u32 = 0;
pub const TU_OPACITY: u32 = 1;
pub const TU_SPECULAR: u32 = 2;
pub const TU_NORMAL: u32 = 3;
pub const TU_ENV_MAP: u32 = 4;

struct MaterialTextures {
    diffuse: glow::Texture,
    opacity: glow::Texture,
    specular: glow::Texture,
    normal: glow::Texture,
}

pub struct Model {
    pub data: ObjData,
    pub(crate) vertex_array: glow::VertexArray,
    buffers: [glow::Buffer; 2],
    textures: Vec<MaterialTextures>,
    owned_textures: Vec<glow::Texture>,
}

impl Model {
    /// Loads an OBJ and uploads it. Texture failures become warnings in `data.warnings`.
    pub fn load(gl: &glow::Context, path: &Path) -> Result<Model> {
        let data = obj::load_obj(path)?;
        Model::upload(gl, data)
    }

    pub fn upload(gl: &glow::Context, mut data: ObjData) -> Result<Model> {
        let white = texture::white_colour_map(gl);
        let flat_normal = texture::solid_texture(gl, [128, 128, 128, 255], ColourSpace::Linear);
        let mut owned_textures = vec![white, flat_normal];
        let mut textures = Vec::new();
        for material in &data.materials {
            let mut load = |path: &Option<std::path::PathBuf>, space, default| match path {
                None => default,
                Some(path) => match texture::load_texture(gl, path, space) {
                    Ok(texture) => {
                        owned_textures.push(texture);
                        texture
                    }
                    Err(e) => {
                        data.warnings.push(format!(
                            "warning: material `{}`: {e:#}; using the default texture",
                            material.name
                        ));
                        default
                    }
                },
            };
            textures.push(MaterialTextures {
                diffuse: load(&material.diffuse_texture, ColourSpace::Srgb, white),
                specular: load(&material.specular_texture, ColourSpace::Srgb, white),
                opacity: load(&material.opacity_texture, ColourSpace::Linear, white),
                normal: load(&material.normal_texture, ColourSpace::Linear, flat_normal),
            });
        }
        let (vertex_array, buffers) = upload_mesh(gl, &data.vertices, &data.indices)?;
        Ok(Model {
            data,
            vertex_array,
            buffers,
            textures,
            owned_textures,
        })
    }

    /// A material's texture maps (the defaults where it has none), for thumbnails.
    pub fn textures_of(&self, material: usize) -> [(&'static str, glow::Texture); 4] {
        let t = &self.textures[material];
        [
            ("diffuse", t.diffuse),
            ("specular", t.specular),
            ("opacity", t.opacity),
            ("normal", t.normal),
        ]
    }

    pub fn materials(&self) -> &[Material] {
        &self.data.materials
    }

    /// Draws the opaque chunks, then the transparent and alpha-tested ones blended.
    /// `materials` holds the current (possibly edited) values by material name.
    pub fn draw(
        &self,
        gl: &glow::Context,
        program: &mut Program,
        materials: &std::collections::BTreeMap<String, MaterialSettings>,
        view_to_clip: Mat4,
        world_to_view: Mat4,
    ) {
        let model_to_view = world_to_view; // the model sits at the world origin
        let normal_transform = Mat3::from_mat4(model_to_view).inverse().transpose();
        program.set_uniform(gl, "modelToClipTransform", view_to_clip * model_to_view);
        program.set_uniform(gl, "modelToViewTransform", model_to_view);
        program.set_uniform(gl, "modelToViewNormalTransform", normal_transform);
        let samplers = [
            ("diffuse_texture", TU_DIFFUSE),
            ("opacity_texture", TU_OPACITY),
            ("specular_texture", TU_SPECULAR),
            ("normal_texture", TU_NORMAL),
        ];
        for (name, unit) in samplers {
            program.set_uniform(gl, name, unit as i32);
        }
        let current = |index: usize| {
            let material = &self.data.materials[index];
            materials
                .get(&material.name)
                .cloned()
                .unwrap_or_else(|| MaterialSettings::from(material))
        };
        unsafe {
            gl.bind_vertex_array(Some(self.vertex_array));
            for transparent in [false, true] {
                if transparent {
                    gl.enable(glow::BLEND);
                    gl.blend_func(glow::SRC_ALPHA, glow::ONE_MINUS_SRC_ALPHA);
                }
                for chunk in &self.data.chunks {
                    let settings = current(chunk.material);
                    let material = &self.data.materials[chunk.material];
                    if material.is_transparent_at(settings.alpha) != transparent {
                        continue;
                    }
                    self.bind_material(gl, program, chunk.material, &settings);
                    gl.draw_elements(
                        glow::TRIANGLES,
                        chunk.index_count as i32,
                        glow::UNSIGNED_INT,
                        (chunk.first_index * 4) as i32,
                    );
                }
            }
            gl.disable(glow::BLEND);
            gl.bind_vertex_array(None);
        }
    }

    fn bind_material(
        &self,
        gl: &glow::Context,
        program: &mut Program,
        index: usize,
        m: &MaterialSettings,
    ) {
        program.set_uniform(gl, "material_diffuse_color", m.diffuse);
        program.set_uniform(gl, "material_specular_color", m.specular);
        program.set_uniform(gl, "material_emissive_color", m.emissive);
        program.set_uniform(gl, "material_specular_exponent", m.specular_exponent);
        program.set_uniform(gl, "material_alpha", m.alpha);
        let textures = &self.textures[index];
        let units = [
            (TU_DIFFUSE, textures.diffuse),
            (TU_OPACITY, textures.opacity),
            (TU_SPECULAR, textures.specular),
            (TU_NORMAL, textures.normal),
        ];
        for (unit, texture) in units {
            bind_texture(gl, unit, glow::TEXTURE_2D, texture);
        }
    }

    pub fn delete(&self, gl: &glow::Context) {
        unsafe {
            gl.delete_vertex_array(self.vertex_array);
            for buffer in self.buffers {
                gl.delete_buffer(buffer);
            }
            for &texture in &self.owned_textures {
                gl.delete_texture(texture);
            }
        }
    }

    /// Half the bounding-box diagonal (see [`crate::obj::bounding_radius`]).
    pub fn radius(&self) -> f32 {
        self.data.radius()
    }

    pub fn centre(&self) -> Vec3 {
        self.data.centre()
    }
}

/// Binds a texture to a unit, as the lab's `bindTexture`.
pub fn bind_texture(gl: &glow::Context, unit: u32, target: u32, texture: glow::Texture) {
    unsafe {
        gl.active_texture(glow::TEXTURE0 + unit);
        gl.bind_texture(target, Some(texture));
    }
}

/// Uploads triangles to a vertex array with one vertex and one index buffer.
pub fn upload_mesh(
    gl: &glow::Context,
    vertices: &[Vertex],
    indices: &[u32],
) -> Result<(glow::VertexArray, [glow::Buffer; 2])> {
    unsafe {
        let vertex_array = gl.create_vertex_array().map_err(|e| anyhow!(e))?;
        gl.bind_vertex_array(Some(vertex_array));
        let vertex_buffer = gl.create_buffer().map_err(|e| anyhow!(e))?;
        gl.bind_buffer(glow::ARRAY_BUFFER, Some(vertex_buffer));
        gl.buffer_data_u8_slice(
            glow::ARRAY_BUFFER,
            vertex_bytes(vertices),
            glow::STATIC_DRAW,
        );
        let index_buffer = gl.create_buffer().map_err(|e| anyhow!(e))?;
        gl.bind_buffer(glow::ELEMENT_ARRAY_BUFFER, Some(index_buffer));
        let index_bytes: &[u8] =
            std::slice::from_raw_parts(indices.as_ptr().cast(), std::mem::size_of_val(indices));
        gl.buffer_data_u8_slice(glow::ELEMENT_ARRAY_BUFFER, index_bytes, glow::STATIC_DRAW);
        set_vertex_layout(gl);
        gl.bind_vertex_array(None);
        Ok((vertex_array, [vertex_buffer, index_buffer]))
    }
}

/// Attribute 0 position, 1 normal, 2 texture coordinate, interleaved as `Vertex`.
fn set_vertex_layout(gl: &glow::Context) {
    let stride = std::mem::size_of::<Vertex>() as i32;
    unsafe {
        for (location, size, offset) in [(0, 3, 0), (1, 3, 12), (2, 2, 24)] {
            gl.enable_vertex_attrib_array(location);
            gl.vertex_attrib_pointer_f32(location, size, glow::FLOAT, false, stride, offset);
        }
    }
}

/// The vertices as bytes for upload; `Vertex` is `repr(C)` of f32s.
fn vertex_bytes(vertices: &[Vertex]) -> &[u8] {
    unsafe { std::slice::from_raw_parts(vertices.as_ptr().cast(), std::mem::size_of_val(vertices)) }
}
