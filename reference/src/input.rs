//! What the reference is given: the model and the scene's numbers as the lab holds them,
//! in plain types, so that the lab can use the reference while the reference uses none
//! of the lab's code. The lab's fixed conventions are written here again from
//! docs/conventions.md; a test checks that both sides agree.

use std::path::PathBuf;

use glam::Vec3;
pub use kernels::obj::Vertex;

/// The lab's vertical field of view, in degrees.
pub const FIELD_OF_VIEW_DEG: f64 = 45.0;
/// The original program's near and far planes, which the lab uses for models of its
/// size; [`View::planes`] holds the ones a view is drawn with.
pub const NEAR: f64 = 0.1;
pub const FAR: f64 = 1500.0;
/// The colour of a pixel no surface covers.
pub const CLEAR_COLOUR: Vec3 = Vec3::new(0.05, 0.1, 0.05);

/// A run of triangles of one material, drawn in order.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Chunk {
    pub material: usize,
    /// Offset into [`Model::indices`], in indices.
    pub first_index: usize,
    pub index_count: usize,
}

/// The model as uploaded.
#[derive(Clone, Copy, Debug)]
pub struct Model<'a> {
    pub vertices: &'a [Vertex],
    pub indices: &'a [u32],
    pub chunks: &'a [Chunk],
    pub aabb_min: Vec3,
    pub aabb_max: Vec3,
}

/// A material's uniform values in effect (the settings' over the MTL file's) and its maps.
#[derive(Clone, Debug, PartialEq)]
pub struct MaterialInput {
    pub name: String,
    pub diffuse: Vec3,
    pub specular: Vec3,
    pub emissive: Vec3,
    pub specular_exponent: f32,
    pub alpha: f32,
    pub diffuse_texture: Option<PathBuf>,
    pub specular_texture: Option<PathBuf>,
    /// A `map_d` makes the material transparent whatever its alpha.
    pub has_opacity_texture: bool,
}

impl MaterialInput {
    pub fn is_transparent(&self) -> bool {
        self.alpha < 1.0 || self.has_opacity_texture
    }
}

/// An orbit as the settings give it: angles in degrees and a distance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Orbit {
    pub yaw_deg: f32,
    pub pitch_deg: f32,
    pub distance: f32,
}

/// Everything but the model: camera, light, materials, environment, the light's marker.
#[derive(Clone, Debug)]
pub struct View {
    /// The camera's orbit around the world origin; it looks at the model's centre.
    pub camera: Orbit,
    /// The light's orbit around the model's centre.
    pub light: Orbit,
    pub light_colour_and_intensity: Vec3,
    pub ambient_colour_and_intensity: Vec3,
    /// One per model material, in the model's order.
    pub materials: Vec<MaterialInput>,
    /// The cube map's folder (posx … negz).
    pub environment: PathBuf,
    /// The unit sphere drawn, scaled, at the light: positions and triangles.
    pub marker: (Vec<Vec3>, Vec<u32>),
    /// The near and far planes the lab draws this view with: the original's, or planes
    /// scaled to a model far smaller or larger than the lab's.
    pub planes: (f32, f32),
}
