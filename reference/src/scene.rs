//! The lab's scene for the reference: the same vertices, texture files and settings
//! values as the GPU renders, turned into f64 matrices and vertices here (none of the
//! lab's f32 matrix code is used, so a bug there shows as a difference).
//!
//! A scene's geometry is cheap to build; its textures are loaded only for the surfaces
//! asked for ([`Scene::load_surface`]), through a [`TextureCache`] that keeps each file's
//! decoded mip chain for the next scene. [`Scene::new`] loads all of them.

use std::collections::hash_map::Entry;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::{Arc, OnceLock};
use std::time::SystemTime;

use anyhow::{bail, Result};
use glam::{DMat3, DMat4, DVec2, DVec3, Vec3};

use super::input::{Model, View, FIELD_OF_VIEW_DEG};
use super::raster::{self, Candidates, Coverage, Hit, ScreenVertex};
use super::sampling::{CubeMap, MipTexture};
use super::shading::{Light, Material, Uniforms};

/// What a triangle is made of.
#[derive(Clone, Debug)]
pub enum Surface {
    /// A model material: its uniforms and texture files (none: the 1×1 white default).
    Shaded {
        name: String,
        material: Material,
        diffuse_texture: Option<PathBuf>,
        specular_texture: Option<PathBuf>,
        transparent: bool,
    },
    /// The light's marker sphere, drawn in one colour.
    Unlit { colour: DVec3 },
}

/// A vertex after the lab's vertex shader.
#[derive(Clone, Copy, Debug)]
pub struct SceneVertex {
    pub view_space_position: DVec3,
    /// `normalize(modelToViewNormalTransform * normalAttribute)`
    pub view_space_normal: DVec3,
    pub tex_coord: DVec2,
    pub screen: ScreenVertex,
}

/// Decoded textures and cube maps by file, kept while the file is unchanged.
#[derive(Default)]
pub struct TextureCache {
    maps: HashMap<PathBuf, (FileStamp, Arc<MipTexture>)>,
    cubes: HashMap<PathBuf, (Vec<FileStamp>, Arc<CubeMap>)>,
}

type FileStamp = Option<(SystemTime, u64)>;

fn stamp(path: &Path) -> FileStamp {
    let meta = std::fs::metadata(path).ok()?;
    Some((meta.modified().ok()?, meta.len()))
}

impl TextureCache {
    fn map(&mut self, path: &Path) -> Result<Arc<MipTexture>> {
        let now = stamp(path);
        if let Some((was, texture)) = self.maps.get(path) {
            if *was == now {
                return Ok(texture.clone());
            }
        }
        let texture = Arc::new(MipTexture::load_colour_map(path)?);
        self.maps.insert(path.to_path_buf(), (now, texture.clone()));
        Ok(texture)
    }

    fn cube(&mut self, folder: &Path) -> Result<Arc<CubeMap>> {
        let now = CubeMap::face_paths(folder)
            .iter()
            .map(|p| stamp(p))
            .collect();
        if let Some((was, cube)) = self.cubes.get(folder) {
            if *was == now {
                return Ok(cube.clone());
            }
        }
        let cube = Arc::new(CubeMap::load(folder)?);
        self.cubes.insert(folder.to_path_buf(), (now, cube.clone()));
        Ok(cube)
    }
}

pub struct Scene {
    pub width: u32,
    pub height: u32,
    pub world_to_view: DMat4,
    pub view_to_clip: DMat4,
    /// How normals are transformed; [`raster::normal_matrix`] of `world_to_view` unless
    /// a test puts a wrong one here to see the comparison fail.
    pub normal_transform: DMat3,
    pub vertices: Vec<SceneVertex>,
    pub triangles: Vec<[usize; 3]>,
    /// The surface of each triangle, an index into `surfaces`.
    pub triangle_surfaces: Vec<usize>,
    pub surfaces: Vec<Surface>,
    pub light: Light,
    pub view_to_world: DMat3,
    /// The texture files loaded so far.
    textures: HashMap<PathBuf, Arc<MipTexture>>,
    white: MipTexture,
    environment_folder: PathBuf,
    environment: Option<Arc<CubeMap>>,
    coverage: OnceLock<Coverage>,
}

fn wide(v: Vec3) -> DVec3 {
    v.as_dvec3()
}

/// A shaded surface per material of the view, in the model's material order.
fn shaded_surfaces(view: &View) -> Vec<Surface> {
    view.materials
        .iter()
        .map(|m| Surface::Shaded {
            name: m.name.clone(),
            material: Material {
                diffuse: wide(m.diffuse),
                specular: wide(m.specular),
                emissive: wide(m.emissive),
                specular_exponent: m.specular_exponent as f64,
                alpha: m.alpha as f64,
            },
            diffuse_texture: m.diffuse_texture.clone(),
            specular_texture: m.specular_texture.clone(),
            transparent: m.is_transparent(),
        })
        .collect()
}

/// The model's triangles and each one's surface (its chunk's material).
fn model_triangles(model: &Model) -> (Vec<[usize; 3]>, Vec<usize>) {
    let (mut triangles, mut triangle_surfaces) = (Vec::new(), Vec::new());
    // The GPU draws chunk after chunk; equal depths resolve in that order.
    for chunk in model.chunks {
        let indices = &model.indices[chunk.first_index..chunk.first_index + chunk.index_count];
        for t in indices.chunks_exact(3) {
            triangles.push([t[0] as usize, t[1] as usize, t[2] as usize]);
            triangle_surfaces.push(chunk.material);
        }
    }
    (triangles, triangle_surfaces)
}

impl Scene {
    /// The scene `view` describes for `model`, seen in a `width`×`height` view, with
    /// every texture and the cube map loaded. Only opaque materials are supported.
    pub fn new(model: &Model, view: &View, width: u32, height: u32) -> Result<Scene> {
        Scene::with_normal_transform(model, view, width, height, None)
    }

    /// As [`Scene::new`], optionally with another normal matrix (to show a wrong one fails).
    pub fn with_normal_transform(
        model: &Model,
        view: &View,
        width: u32,
        height: u32,
        normal_transform: Option<DMat3>,
    ) -> Result<Scene> {
        if let Some(m) = view.materials.iter().find(|m| m.is_transparent()) {
            bail!(
                "reference: material {} is transparent; only opaque ones are supported",
                m.name
            );
        }
        let mut scene = Scene::geometry(model, view, width, height, normal_transform);
        let mut cache = TextureCache::default();
        for surface in 0..scene.surfaces.len() {
            scene.load_surface(surface, &mut cache)?;
        }
        scene.load_environment(&mut cache)?;
        Ok(scene)
    }

    /// The scene's geometry, camera and light, with no texture loaded yet.
    pub fn geometry(
        model: &Model,
        view: &View,
        width: u32,
        height: u32,
        normal_transform: Option<DMat3>,
    ) -> Scene {
        let (aabb_min, aabb_max) = (wide(model.aabb_min), wide(model.aabb_max));
        let centre = (aabb_min + aabb_max) * 0.5;
        let camera = &view.camera;
        let eye = raster::orbit_offset(
            camera.yaw_deg as f64,
            camera.pitch_deg as f64,
            camera.distance as f64,
        );
        let world_to_view = raster::look_at(eye, centre, DVec3::Y);
        let aspect = width as f64 / height as f64;
        let (near, far) = (view.planes.0 as f64, view.planes.1 as f64);
        let view_to_clip = raster::perspective(FIELD_OF_VIEW_DEG, aspect, near, far);
        let normal_transform =
            normal_transform.unwrap_or_else(|| raster::normal_matrix(world_to_view));
        let l = &view.light;
        let light_position =
            centre + raster::orbit_offset(l.yaw_deg as f64, l.pitch_deg as f64, l.distance as f64);
        let light = Light {
            view_space_position: world_to_view.transform_point3(light_position),
            colour_and_intensity: wide(view.light_colour_and_intensity),
            ambient_colour_and_intensity: wide(view.ambient_colour_and_intensity),
        };

        let mut surfaces = shaded_surfaces(view);

        let model_to_clip = view_to_clip * world_to_view;
        let transform = |position: DVec3, normal: DVec3, tex_coord: DVec2| SceneVertex {
            view_space_position: world_to_view.transform_point3(position),
            view_space_normal: (normal_transform * normal).normalize(),
            tex_coord,
            screen: ScreenVertex::from_clip(model_to_clip * position.extend(1.0), width, height),
        };
        let mut vertices: Vec<SceneVertex> = model
            .vertices
            .iter()
            .map(|v| transform(wide(v.position), wide(v.normal), v.tex_coord.as_dvec2()))
            .collect();
        let (mut triangles, mut triangle_surfaces) = model_triangles(model);
        // Then the light's yellow marker: the unit sphere at 3% of the model's radius.
        let radius = 0.03 * (aabb_max - aabb_min).length() * 0.5;
        let (sphere_positions, sphere_indices) = &view.marker;
        let base = vertices.len();
        for p in sphere_positions {
            vertices.push(transform(
                light_position + wide(*p) * radius,
                DVec3::Y,
                DVec2::ZERO,
            ));
        }
        surfaces.push(Surface::Unlit {
            colour: DVec3::new(1.0, 1.0, 0.0),
        });
        for t in sphere_indices.chunks_exact(3) {
            triangles.push([0, 1, 2].map(|k| base + t[k] as usize));
            triangle_surfaces.push(surfaces.len() - 1);
        }

        Scene {
            width,
            height,
            world_to_view,
            view_to_clip,
            normal_transform,
            vertices,
            triangles,
            triangle_surfaces,
            surfaces,
            light,
            view_to_world: DMat3::from_mat4(world_to_view).inverse(),
            textures: HashMap::new(),
            white: MipTexture::white(),
            environment_folder: view.environment.clone(),
            environment: None,
            coverage: OnceLock::new(),
        }
    }

    /// Loads the texture files of surface `surface` (an index into `surfaces`).
    pub fn load_surface(&mut self, surface: usize, cache: &mut TextureCache) -> Result<()> {
        let mut first_error = None;
        self.load_files(surface, cache, |error| {
            first_error.get_or_insert(error);
        });
        first_error.map_or(Ok(()), Err)
    }

    /// As [`Scene::load_surface`], but a file that cannot be loaded is the 1×1 white
    /// default, as the lab draws it; the errors are returned.
    pub fn load_surface_or_default(
        &mut self,
        surface: usize,
        cache: &mut TextureCache,
    ) -> Vec<String> {
        let mut errors = Vec::new();
        self.load_files(surface, cache, |error| errors.push(format!("{error:#}")));
        errors
    }

    /// Loads the surface's files not loaded yet; a file that fails is the white default,
    /// and its error goes to `failed`.
    fn load_files(
        &mut self,
        surface: usize,
        cache: &mut TextureCache,
        mut failed: impl FnMut(anyhow::Error),
    ) {
        for path in self.files_of(surface) {
            if let Entry::Vacant(slot) = self.textures.entry(path) {
                let texture = cache.map(slot.key()).unwrap_or_else(|error| {
                    failed(error);
                    Arc::new(MipTexture::white())
                });
                slot.insert(texture);
            }
        }
    }

    fn files_of(&self, surface: usize) -> Vec<PathBuf> {
        match &self.surfaces[surface] {
            Surface::Shaded {
                diffuse_texture,
                specular_texture,
                ..
            } => [diffuse_texture, specular_texture]
                .into_iter()
                .flatten()
                .cloned()
                .collect(),
            Surface::Unlit { .. } => Vec::new(),
        }
    }

    /// Loads the cube map (only steps 8 and 9 read it).
    pub fn load_environment(&mut self, cache: &mut TextureCache) -> Result<()> {
        if self.environment.is_none() {
            self.environment = Some(cache.cube(&self.environment_folder)?);
        }
        Ok(())
    }

    /// A surface's texture: the file's, once loaded, or the 1×1 white default.
    pub fn texture(&self, path: &Option<PathBuf>) -> &MipTexture {
        let loaded = path.as_ref().and_then(|p| self.textures.get(p));
        debug_assert!(path.is_none() || loaded.is_some(), "texture not loaded");
        loaded.map_or(&self.white, |t| t)
    }

    /// The cube map step `step` samples: steps 1 to 7 never do, so for them it need not
    /// be loaded (a pixel's probe loads it only for 8 and 9).
    pub fn environment_for(&self, step: usize) -> &CubeMap {
        static BLACK: OnceLock<CubeMap> = OnceLock::new();
        debug_assert!(
            step < 8 || self.environment.is_some(),
            "cube map not loaded"
        );
        self.environment
            .as_deref()
            .unwrap_or_else(|| BLACK.get_or_init(CubeMap::black))
    }

    /// Which triangle each pixel centre sees (rasterized on first use).
    pub fn coverage(&self) -> &Coverage {
        self.coverage.get_or_init(|| {
            let screen: Vec<ScreenVertex> = self.vertices.iter().map(|v| v.screen).collect();
            raster::rasterize(&screen, &self.triangles, self.width, self.height)
        })
    }

    /// The visible triangle at one pixel centre, without rasterizing the frame.
    pub fn hit_at(&self, x: u32, y: u32) -> Option<Hit> {
        if let Some(coverage) = self.coverage.get() {
            return coverage.at(x as i64, y as i64);
        }
        let screen = |i: usize| &self.vertices[i].screen;
        raster::hit_at(
            self.triangles.iter().map(|t| t.map(screen)),
            DVec2::new(x as f64 + 0.5, y as f64 + 0.5),
        )
    }

    /// What one pixel centre sees, and what else the GPU may show there (the centre is
    /// near an edge that decides it).
    pub fn candidates_at(&self, x: u32, y: u32) -> Candidates {
        let screen = |i: usize| &self.vertices[i].screen;
        raster::candidates_at(
            self.triangles.iter().map(|t| t.map(screen)),
            DVec2::new(x as f64 + 0.5, y as f64 + 0.5),
        )
    }

    /// The uniforms a shaded surface's draw call sets.
    pub fn uniforms(&self, material: &Material) -> Uniforms {
        Uniforms {
            material: *material,
            light: self.light,
            view_to_world: self.view_to_world,
        }
    }

    pub fn surface_of(&self, triangle: usize) -> &Surface {
        &self.surfaces[self.triangle_surfaces[triangle]]
    }
}
