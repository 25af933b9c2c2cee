//! The lab's scene for the reference: the same OBJ, texture files and settings values
//! as the GPU renders, turned into f64 matrices and vertices here (none of common's f32
//! matrix code is used, so a bug there shows as a difference).

use std::path::Path;

use anyhow::{bail, Result};
use common::obj::ObjData;
use common::settings::{Settings, FAR, FIELD_OF_VIEW_DEG, NEAR};
use glam::{DMat3, DMat4, DVec2, DVec3, Vec3};

use super::raster::{self, Coverage, ScreenVertex};
use super::sampling::{CubeMap, MipTexture};
use super::shading::{Light, Material, Uniforms};

/// What a triangle is made of.
#[derive(Clone, Debug)]
pub enum Surface {
    /// A model material: its uniforms and textures (indices into `Scene::textures`).
    Shaded {
        name: String,
        material: Material,
        diffuse_texture: usize,
        specular_texture: usize,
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
    /// Texture 0 is the 1×1 white default.
    pub textures: Vec<MipTexture>,
    pub light: Light,
    pub view_to_world: DMat3,
    pub environment: CubeMap,
    pub coverage: Coverage,
}

fn wide(v: Vec3) -> DVec3 {
    v.as_dvec3()
}

impl Scene {
    /// The scene `settings` describe for the model `data`, seen in a `width`×`height`
    /// view, with the normals transformed by the correct normal matrix.
    pub fn new(data: &ObjData, settings: &Settings, width: u32, height: u32) -> Result<Scene> {
        Scene::with_normal_transform(data, settings, width, height, None)
    }

    /// As [`Scene::new`], optionally with another normal matrix (to show a wrong one fails).
    pub fn with_normal_transform(
        data: &ObjData,
        settings: &Settings,
        width: u32,
        height: u32,
        normal_transform: Option<DMat3>,
    ) -> Result<Scene> {
        let (aabb_min, aabb_max) = (wide(data.aabb_min), wide(data.aabb_max));
        let centre = (aabb_min + aabb_max) * 0.5;
        let camera = &settings.camera;
        let eye = raster::orbit_offset(
            camera.yaw_deg as f64,
            camera.pitch_deg as f64,
            camera.distance as f64,
        );
        let world_to_view = raster::look_at(eye, centre, DVec3::Y);
        let aspect = width as f64 / height as f64;
        let view_to_clip =
            raster::perspective(FIELD_OF_VIEW_DEG as f64, aspect, NEAR as f64, FAR as f64);
        let normal_transform =
            normal_transform.unwrap_or_else(|| raster::normal_matrix(world_to_view));
        let l = &settings.light;
        let light_position =
            centre + raster::orbit_offset(l.yaw_deg as f64, l.pitch_deg as f64, l.distance as f64);
        let light = Light {
            view_space_position: world_to_view.transform_point3(light_position),
            colour_and_intensity: wide(l.colour_and_intensity),
            ambient_colour_and_intensity: wide(settings.ambient_colour_and_intensity),
        };

        let mut textures = vec![MipTexture::white()];
        let mut surfaces = Vec::new();
        for m in &data.materials {
            let current = settings.materials.get(&m.name);
            let value = |f: fn(&common::settings::MaterialSettings) -> Vec3, default: Vec3| {
                wide(current.map(f).unwrap_or(default))
            };
            let material = Material {
                diffuse: value(|s| s.diffuse, m.diffuse),
                specular: value(|s| s.specular, m.specular),
                emissive: value(|s| s.emissive, m.emissive),
                specular_exponent: current.map_or(m.specular_exponent, |s| s.specular_exponent)
                    as f64,
                alpha: current.map_or(m.alpha, |s| s.alpha) as f64,
            };
            if material.alpha < 1.0 || m.opacity_texture.is_some() {
                bail!(
                    "reference: material {} is transparent; only opaque ones are supported",
                    m.name
                );
            }
            let mut texture = |path: &Option<std::path::PathBuf>| -> Result<usize> {
                let Some(path) = path else { return Ok(0) };
                textures.push(MipTexture::load_colour_map(path)?);
                Ok(textures.len() - 1)
            };
            surfaces.push(Surface::Shaded {
                name: m.name.clone(),
                material,
                diffuse_texture: texture(&m.diffuse_texture)?,
                specular_texture: texture(&m.specular_texture)?,
            });
        }

        let model_to_clip = view_to_clip * world_to_view;
        let transform = |position: DVec3, normal: DVec3, tex_coord: DVec2| SceneVertex {
            view_space_position: world_to_view.transform_point3(position),
            view_space_normal: (normal_transform * normal).normalize(),
            tex_coord,
            screen: ScreenVertex::from_clip(model_to_clip * position.extend(1.0), width, height),
        };
        let mut vertices: Vec<SceneVertex> = data
            .vertices
            .iter()
            .map(|v| transform(wide(v.position), wide(v.normal), v.tex_coord.as_dvec2()))
            .collect();
        let (mut triangles, mut triangle_surfaces) = (Vec::new(), Vec::new());
        // The GPU draws chunk after chunk; equal depths resolve in that order.
        for chunk in &data.chunks {
            let indices = &data.indices[chunk.first_index..chunk.first_index + chunk.index_count];
            for t in indices.chunks_exact(3) {
                triangles.push([t[0] as usize, t[1] as usize, t[2] as usize]);
                triangle_surfaces.push(chunk.material);
            }
        }
        // Then the light's yellow marker: a 16×8 sphere of 3% of the model's radius.
        let radius = 0.03 * (aabb_max - aabb_min).length() * 0.5;
        let (sphere_vertices, sphere_indices) = common::light_sphere::unit_sphere(16, 8);
        let base = vertices.len();
        for v in &sphere_vertices {
            let p = light_position + wide(v.position) * radius;
            vertices.push(transform(p, DVec3::Y, DVec2::ZERO));
        }
        surfaces.push(Surface::Unlit {
            colour: DVec3::new(1.0, 1.0, 0.0),
        });
        for t in sphere_indices.chunks_exact(3) {
            triangles.push([0, 1, 2].map(|k| base + t[k] as usize));
            triangle_surfaces.push(surfaces.len() - 1);
        }

        let screen: Vec<ScreenVertex> = vertices.iter().map(|v| v.screen).collect();
        let coverage = raster::rasterize(&screen, &triangles, width, height);
        let environment = CubeMap::load(&common::lab::environment_folder(&settings.environment))?;
        Ok(Scene {
            width,
            height,
            world_to_view,
            view_to_clip,
            normal_transform,
            vertices,
            triangles,
            triangle_surfaces,
            surfaces,
            textures,
            light,
            view_to_world: DMat3::from_mat4(world_to_view).inverse(),
            environment,
            coverage,
        })
    }

    /// The model of `data` loaded from a file, with the same settings as the GPU's.
    pub fn load(model: &Path, settings: &Settings, width: u32, height: u32) -> Result<Scene> {
        Scene::new(&common::obj::load_obj(model)?, settings, width, height)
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
