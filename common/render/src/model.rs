//! A loaded OBJ on the GPU: one vertex buffer, one index buffer, a chunk per material,
//! and each material's textures (or the defaults, with a warning, when one fails). A
//! texture is loaded only when a shader samples it and a face uses its material.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use anyhow::Result;
use glam::{Mat3, Mat4, Vec3};
use glow::HasContext;

use crate::gl_name::GlName;
use crate::shader::Program;
use crate::texture::{self, ColourSpace, TextureCache};
use lab_scene::obj::{self, Material, ObjData, Vertex};
use lab_scene::settings::MaterialSettings;

/// Texture units, as in the lab.
pub const TU_DIFFUSE: u32 = 0;
pub const TU_OPACITY: u32 = 1;
pub const TU_SPECULAR: u32 = 2;
pub const TU_NORMAL: u32 = 3;
pub const TU_ENV_MAP: u32 = 4;

/// The sampler each of a material's maps is bound to, in the order of [`Model::textures_of`].
const MAPS: [(&str, &str, u32, ColourSpace); 4] = [
    ("diffuse", "diffuse_texture", TU_DIFFUSE, ColourSpace::Srgb),
    (
        "specular",
        "specular_texture",
        TU_SPECULAR,
        ColourSpace::Srgb,
    ),
    (
        "opacity",
        "opacity_texture",
        TU_OPACITY,
        ColourSpace::Linear,
    ),
    ("normal", "normal_texture", TU_NORMAL, ColourSpace::Linear),
];

/// One of a material's maps: the default texture until the file is needed and loaded.
/// The texture is owned by the model's defaults or its cache.
struct Map {
    file: Option<PathBuf>,
    texture: glow::Texture,
    /// The file was loaded, or tried and found bad (then a warning was given).
    tried: bool,
}

pub struct Model {
    pub data: ObjData,
    pub mesh: Mesh,
    /// Per material, its maps in the order of [`MAPS`].
    maps: Vec<[Map; 4]>,
    /// Whether a face uses the material: the maps of one no face uses are never loaded.
    used: Vec<bool>,
    /// The stand-ins for maps a material does not have: owned here, named by `maps`.
    _defaults: [GlName<glow::Texture>; 2],
    cache: TextureCache,
}

impl Model {
    /// Loads an OBJ and uploads it with every map its faces' materials name. Texture
    /// failures become warnings in `data.warnings`.
    pub fn load(gl: &Arc<glow::Context>, path: &Path) -> Result<Model> {
        let data = obj::load_obj(path)?;
        Model::upload(gl, data)
    }

    pub fn upload(gl: &Arc<glow::Context>, data: ObjData) -> Result<Model> {
        let mut model = Model::upload_without_maps(gl, data)?;
        let warnings = model.load_maps(gl, |_| true).1;
        model.data.warnings.extend(warnings);
        Ok(model)
    }

    /// Uploads the mesh only; [`Self::load_maps`] loads the maps a shader samples.
    pub fn upload_without_maps(gl: &Arc<glow::Context>, data: ObjData) -> Result<Model> {
        let white = texture::white_colour_map(gl)?;
        let flat_normal = texture::solid_texture(gl, [128, 128, 128, 255], ColourSpace::Linear)?;
        let maps = (data.materials.iter())
            .map(|material| {
                let files = [
                    &material.diffuse_texture,
                    &material.specular_texture,
                    &material.opacity_texture,
                    &material.normal_texture,
                ];
                [0, 1, 2, 3].map(|i| Map {
                    file: files[i].clone(),
                    texture: if i == 3 { *flat_normal } else { *white },
                    tried: false,
                })
            })
            .collect();
        let mut used = vec![false; data.materials.len()];
        for chunk in &data.chunks {
            used[chunk.material] = true;
        }
        let mesh = upload_mesh(gl, &data.vertices, &data.indices)?;
        Ok(Model {
            data,
            mesh,
            maps,
            used,
            _defaults: [white, flat_normal],
            cache: TextureCache::default(),
        })
    }

    /// Loads the maps of the materials that faces use, for each sampler that `samples`
    /// says a shader reads, each file once. Returns whether any texture changed, and a
    /// warning for each file that could not be loaded (its materials keep the default).
    pub fn load_maps(
        &mut self,
        gl: &Arc<glow::Context>,
        samples: impl Fn(&str) -> bool,
    ) -> (bool, Vec<String>) {
        let mut changed = false;
        // A bad file is named once, with every material that names it.
        let mut failures: Vec<(PathBuf, String, Vec<String>)> = Vec::new();
        for (index, maps) in self.maps.iter_mut().enumerate() {
            if !self.used[index] {
                continue;
            }
            for (map, (_, sampler, _, space)) in maps.iter_mut().zip(MAPS) {
                let Some(file) = map.file.as_ref().filter(|_| !map.tried && samples(sampler))
                else {
                    continue;
                };
                map.tried = true;
                match self.cache.get(gl, file, space) {
                    Ok(texture) => {
                        map.texture = texture;
                        changed = true;
                    }
                    Err(e) => {
                        let name = self.data.materials[index].name.clone();
                        match failures.iter_mut().find(|(f, _, _)| f == file) {
                            Some((_, _, names)) => names.push(name),
                            None => failures.push((file.clone(), format!("{e:#}"), vec![name])),
                        }
                    }
                }
            }
        }
        let warnings = failures.into_iter().map(|(_, error, names)| {
            let named = match names.as_slice() {
                [one] => format!("material `{one}`"),
                [first, rest @ ..] => format!("material `{first}` and {} more", rest.len()),
                [] => unreachable!("a failure has a material"),
            };
            format!("warning: {named}: {error}; using the default texture")
        });
        self.cache.forget_early();
        (changed, warnings.collect())
    }

    /// The map files that a shader whose text is `source` may sample, of the materials
    /// faces use, each once: what can be decoded before there is a GL context.
    pub fn maps_to_decode_early(data: &ObjData, source: &str) -> Vec<(PathBuf, ColourSpace)> {
        let mut used = vec![false; data.materials.len()];
        for chunk in &data.chunks {
            used[chunk.material] = true;
        }
        let mut files: Vec<(PathBuf, ColourSpace)> = Vec::new();
        for (material, _) in data.materials.iter().zip(used).filter(|(_, u)| *u) {
            let named = [
                &material.diffuse_texture,
                &material.specular_texture,
                &material.opacity_texture,
                &material.normal_texture,
            ];
            for (file, (_, sampler, _, space)) in named.into_iter().zip(MAPS) {
                if let Some(file) = file.as_ref().filter(|_| source.contains(sampler)) {
                    if !files.iter().any(|(f, s)| f == file && *s == space) {
                        files.push((file.clone(), space));
                    }
                }
            }
        }
        files
    }

    /// Levels decoded before there was a GL context, for [`Self::load_maps`] to upload.
    pub fn add_early_maps(&mut self, maps: Vec<(PathBuf, ColourSpace, Vec<image::RgbaImage>)>) {
        for (path, space, levels) in maps {
            self.cache.add_early(&path, space, levels);
        }
    }

    /// Takes over the texture files `old` loaded, before its maps load, so that what
    /// the two models share is not loaded again; `old` is to be deleted next.
    pub fn take_textures_from(&mut self, old: &mut Model) {
        self.cache = std::mem::take(&mut old.cache);
        self.cache.start_use();
    }

    /// Deletes the taken-over textures that this model did not ask for.
    pub fn forget_unused_textures(&mut self) {
        self.cache.drop_unused();
    }

    /// How many texture files were loaded (or tried) for this model.
    pub fn loaded_files(&self) -> usize {
        self.cache.len()
    }

    /// A material's texture maps (the defaults where it has none, or where no shader
    /// sampled them yet), for thumbnails.
    pub fn textures_of(&self, material: usize) -> [(&'static str, glow::Texture); 4] {
        let maps = &self.maps[material];
        [0, 1, 2, 3].map(|i| (MAPS[i].0, maps[i].texture))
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
        for (_, sampler, unit, _) in MAPS {
            program.set_uniform(gl, sampler, unit as i32);
        }
        let current = |index: usize| {
            let material = &self.data.materials[index];
            materials
                .get(&material.name)
                .cloned()
                .unwrap_or_else(|| MaterialSettings::from(material))
        };
        // SAFETY: the vertex array is this context's, which is current on this thread.
        unsafe { gl.bind_vertex_array(Some(*self.mesh.vertex_array)) };
        for transparent in [false, true] {
            if transparent {
                // SAFETY: state calls that take no names.
                unsafe {
                    gl.enable(glow::BLEND);
                    gl.blend_func(glow::SRC_ALPHA, glow::ONE_MINUS_SRC_ALPHA);
                }
            }
            for chunk in &self.data.chunks {
                let settings = current(chunk.material);
                let material = &self.data.materials[chunk.material];
                if material.is_transparent_at(settings.alpha) != transparent {
                    continue;
                }
                self.bind_material(gl, program, chunk.material, &settings);
                let (count, offset) = (chunk.index_count as i32, (chunk.first_index * 4) as i32);
                // SAFETY: the chunk's range lies in the bound vertex array's index buffer
                // (the OBJ reader made both).
                unsafe { gl.draw_elements(glow::TRIANGLES, count, glow::UNSIGNED_INT, offset) };
            }
        }
        // SAFETY: state calls that take no names.
        unsafe {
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
        for (map, (_, _, unit, _)) in self.maps[index].iter().zip(MAPS) {
            bind_texture(gl, unit, glow::TEXTURE_2D, map.texture);
        }
    }

    /// Half the bounding-box diagonal (see `obj::bounding_radius`).
    pub fn radius(&self) -> f32 {
        self.data.radius()
    }

    pub fn centre(&self) -> Vec3 {
        self.data.centre()
    }
}

/// Binds a texture to a unit, as the lab's `bindTexture`.
pub fn bind_texture(gl: &glow::Context, unit: u32, target: u32, texture: glow::Texture) {
    // SAFETY: the caller's texture, of the context current on this thread, and one of
    // the few units every GL 3.3 context has.
    unsafe {
        gl.active_texture(glow::TEXTURE0 + unit);
        gl.bind_texture(target, Some(texture));
    }
}

/// Triangles on the GPU: a vertex array with one vertex and one index buffer, deleted
/// with this.
pub struct Mesh {
    pub vertex_array: GlName<glow::VertexArray>,
    _buffers: [GlName<glow::Buffer>; 2],
}

/// Uploads triangles to a vertex array with one vertex and one index buffer.
pub fn upload_mesh(gl: &Arc<glow::Context>, vertices: &[Vertex], indices: &[u32]) -> Result<Mesh> {
    let vertex_array = GlName::create(gl)?;
    let vertex_buffer = GlName::create(gl)?;
    let index_buffer = GlName::create(gl)?;
    // SAFETY: the names are this context's, which is current on this thread.
    unsafe { gl.bind_vertex_array(Some(*vertex_array)) };
    // SAFETY: as above.
    unsafe { gl.bind_buffer(glow::ARRAY_BUFFER, Some(*vertex_buffer)) };
    let vertex_bytes = bytemuck::cast_slice(vertices);
    // SAFETY: as above; glow passes the slice's own length.
    unsafe { gl.buffer_data_u8_slice(glow::ARRAY_BUFFER, vertex_bytes, glow::STATIC_DRAW) };
    // SAFETY: as above.
    unsafe { gl.bind_buffer(glow::ELEMENT_ARRAY_BUFFER, Some(*index_buffer)) };
    let index_bytes = bytemuck::cast_slice(indices);
    // SAFETY: as above.
    unsafe { gl.buffer_data_u8_slice(glow::ELEMENT_ARRAY_BUFFER, index_bytes, glow::STATIC_DRAW) };
    set_vertex_layout(gl);
    // SAFETY: unbinding needs no name.
    unsafe { gl.bind_vertex_array(None) };
    Ok(Mesh {
        vertex_array,
        _buffers: [vertex_buffer, index_buffer],
    })
}

/// Attribute 0 position, 1 normal, 2 texture coordinate, interleaved as `Vertex`.
fn set_vertex_layout(gl: &glow::Context) {
    let stride = std::mem::size_of::<Vertex>() as i32;
    let attributes = [
        (0, 3, std::mem::offset_of!(Vertex, position)),
        (1, 3, std::mem::offset_of!(Vertex, normal)),
        (2, 2, std::mem::offset_of!(Vertex, tex_coord)),
    ];
    for (location, size, offset) in attributes {
        // SAFETY: attributes of the bound vertex array, read from the bound buffer of
        // `Vertex`es at the field's offset.
        unsafe {
            gl.enable_vertex_attrib_array(location);
            gl.vertex_attrib_pointer_f32(location, size, glow::FLOAT, false, stride, offset as i32);
        }
    }
}
