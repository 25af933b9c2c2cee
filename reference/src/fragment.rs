//! One fragment's reference value, for the probe cases: the inputs and uniforms in the
//! f32 the GPU receives, shaded in f64 with texture lookups at level 0 (a probe's point
//! has zero derivatives), and the probe's tolerance.

use glam::{DMat3, DVec2, DVec3, Mat3, Vec2, Vec3};

use super::image::{FilteredTextures, Lookup};
use super::sampling::{CubeMap, MipTexture};
use super::shading::{self, Formulas, FragmentInput, Light, Material, Uniforms};

/// One fragment's inputs and uniforms, in the f32 the GPU receives.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FragmentCase {
    pub view_space_position: Vec3,
    pub view_space_normal: Vec3,
    pub tex_coord: Vec2,
    pub view_space_light_position: Vec3,
    pub light_colour_and_intensity: Vec3,
    pub ambient_colour_and_intensity: Vec3,
    pub material_diffuse: Vec3,
    pub material_specular: Vec3,
    pub material_emissive: Vec3,
    pub material_specular_exponent: f32,
    pub material_alpha: f32,
}

/// The textures a probe binds, read from the same files.
pub struct CaseTextures {
    pub diffuse: MipTexture,
    pub specular: MipTexture,
    pub environment: CubeMap,
    /// `viewToWorldRotationTransform`
    pub view_to_world: Mat3,
}

impl FragmentCase {
    /// The reference's value with exact lookups, and the lowest and highest values the
    /// lookups' filtering freedom allows: `[exact, lowest, highest]`.
    pub fn reference(&self, step: usize, formulas: Formulas, t: &CaseTextures) -> [DVec3; 3] {
        let input = FragmentInput {
            view_space_normal: self.view_space_normal.as_dvec3(),
            view_space_position: self.view_space_position.as_dvec3(),
            tex_coord: self.tex_coord.as_dvec2(),
        };
        let uniforms = Uniforms {
            material: Material {
                diffuse: self.material_diffuse.as_dvec3(),
                specular: self.material_specular.as_dvec3(),
                emissive: self.material_emissive.as_dvec3(),
                specular_exponent: self.material_specular_exponent as f64,
                alpha: self.material_alpha as f64,
            },
            light: Light {
                view_space_position: self.view_space_light_position.as_dvec3(),
                colour_and_intensity: self.light_colour_and_intensity.as_dvec3(),
                ambient_colour_and_intensity: self.ambient_colour_and_intensity.as_dvec3(),
            },
            view_to_world: DMat3::from_cols_array(&t.view_to_world.to_cols_array().map(f64::from)),
        };
        let shade = |lookup| {
            let textures = FilteredTextures {
                diffuse: &t.diffuse,
                specular: &t.specular,
                tex_coord_derivatives: [DVec2::ZERO; 2],
                environment: &t.environment,
                reflection_derivatives: [DVec3::ZERO; 2],
                lookup,
            };
            shading::shade(step, formulas, &input, &uniforms, &textures)
        };
        [
            shade(Lookup::Exact),
            shade(Lookup::Lowest),
            shade(Lookup::Highest),
        ]
    }

    /// The error allowed on a channel of value `reference`: f32 rounding, and from
    /// step 5 on the rounding of the highlight's cosine amplified by pow's exponent n:
    /// `1e-5 + (1e-4 + 4e-7·n)·|reference|`.
    pub fn allowed(&self, reference: f64, step: usize) -> f64 {
        let n = if step >= 5 {
            self.material_specular_exponent.abs() as f64
        } else {
            0.0
        };
        1e-5 + (1e-4 + 4e-7 * n) * reference.abs()
    }

    /// How far a GPU output is outside the reference range [low, high], as a share of
    /// the error allowed (≤ 1 passes; NaN is infinitely far).
    pub fn share_of_tolerance(&self, gpu: [f32; 4], range: [DVec3; 2], step: usize) -> f64 {
        (0..3)
            .map(|k| {
                let g = gpu[k] as f64;
                let (low, high) = (range[0][k], range[1][k]);
                let outside = if g.is_nan() {
                    f64::INFINITY
                } else {
                    (low - g).max(g - high).max(0.0)
                };
                outside / self.allowed(low.abs().max(high.abs()), step)
            })
            .fold(0.0, f64::max)
    }
}
