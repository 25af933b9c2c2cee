//! The nine steps' fragment shaders in f64, line by line as in their GLSL, so that a
//! difference from the GPU is a difference in the GPU's arithmetic, not in the formula.
//!
//! Two sets of formulas: [`Formulas::Lab`] is the lab text as written, with GLSL's
//! undefined cases made visible as NaN (`normalize` of a zero vector, `pow(x, y)` for
//! x < 0 or x = 0 with y ≤ 0); [`Formulas::Guarded`] is what the step shaders compute,
//! the lab's formulas plus the guards that choose a limit where the lab's are undefined.

use glam::{DMat3, DVec2, DVec3};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Formulas {
    /// The lab's formulas; NaN where GLSL leaves the result undefined.
    Lab,
    /// The step shaders' formulas: the lab's with their guards.
    Guarded,
}

/// The material uniforms (`material_*`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    pub diffuse: DVec3,
    pub specular: DVec3,
    pub emissive: DVec3,
    pub specular_exponent: f64,
    pub alpha: f64,
}

/// The light uniforms set by the program.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Light {
    pub view_space_position: DVec3,
    pub colour_and_intensity: DVec3,
    pub ambient_colour_and_intensity: DVec3,
}

/// Every uniform a step's fragment shader reads, except the samplers.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Uniforms {
    pub material: Material,
    pub light: Light,
    /// `viewToWorldRotationTransform` (steps 8 and 9).
    pub view_to_world: DMat3,
}

/// The `VertexData` block as the fragment shader receives it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FragmentInput {
    /// Interpolated, so not unit length.
    pub view_space_normal: DVec3,
    pub view_space_position: DVec3,
    pub tex_coord: DVec2,
}

/// The shader's texture lookups; the caller decides the level of detail.
pub trait Textures {
    /// `texture(diffuse_texture, uv).xyz`
    fn diffuse(&self, uv: DVec2) -> DVec3;
    /// `texture(specular_texture, uv).xyz`
    fn specular(&self, uv: DVec2) -> DVec3;
    /// `texture(environmentCubeTexture, worldSpaceDirection).xyz`
    fn environment(&self, world_space_direction: DVec3) -> DVec3;
}

/// GLSL `max(0.0, x)`; a NaN stays NaN (GLSL does not say which operand `max` returns).
fn max0(x: f64) -> f64 {
    if x.is_nan() {
        f64::NAN
    } else {
        x.max(0.0)
    }
}

/// GLSL `normalize`, undefined (NaN) for a zero vector; guarded, a zero vector stays 0.
fn normalize(v: DVec3, formulas: Formulas) -> DVec3 {
    let length_squared = v.dot(v);
    match formulas {
        Formulas::Lab if length_squared == 0.0 => DVec3::NAN,
        Formulas::Lab => v / length_squared.sqrt(),
        Formulas::Guarded if length_squared > 0.0 => v / length_squared.sqrt(),
        Formulas::Guarded => DVec3::ZERO,
    }
}

/// GLSL `pow`: undefined (NaN) for x < 0, and for x = 0 with y ≤ 0.
fn pow(x: f64, y: f64) -> f64 {
    if x < 0.0 || (x == 0.0 && y <= 0.0) {
        f64::NAN
    } else {
        x.powf(y)
    }
}

/// GLSL `reflect(i, n)`.
fn reflect(i: DVec3, n: DVec3) -> DVec3 {
    i - 2.0 * n.dot(i) * n
}

/// §5: the Blinn-Phong lobe `pow(cosHalfNormal, exponent)`, where `cosHalfNormal` is
/// `max(0.0, dot(halfVector, n))`. Guarded, a facet facing away (cosine 0) reflects
/// nothing at any exponent, where `pow(0, y ≤ 0)` is undefined.
fn blinn_phong_lobe(cos_half_normal: f64, exponent: f64, formulas: Formulas) -> f64 {
    match formulas {
        Formulas::Lab => pow(cos_half_normal, exponent),
        Formulas::Guarded if cos_half_normal > 0.0 => pow(cos_half_normal, exponent),
        Formulas::Guarded => 0.0,
    }
}

/// §7: `fresnelSchlick(r0, cosAngle)`. In exact arithmetic 1 − cos of two unit vectors
/// is never negative; in f32 it can be (the dot product rounds above 1), and the guard
/// clamps it. Here in f64 a rounding residue below 1e-12 is not the formula's failure.
fn fresnel_schlick(r0: DVec3, cos_angle: f64, formulas: Formulas) -> DVec3 {
    let one_minus_cos = 1.0 - cos_angle;
    let base = match formulas {
        Formulas::Lab if one_minus_cos > -1e-12 => one_minus_cos.max(0.0),
        Formulas::Lab => one_minus_cos,
        Formulas::Guarded => max0(one_minus_cos),
    };
    r0 + (DVec3::ONE - r0) * pow(base, 5.0)
}

/// The directions every lit step computes, in view space.
#[derive(Clone, Copy, Debug)]
pub struct Directions {
    pub to_light: DVec3,
    pub normal: DVec3,
    pub to_eye: DVec3,
    pub half_vector: DVec3,
}

pub fn directions(input: &FragmentInput, light: &Light, formulas: Formulas) -> Directions {
    let to_light = normalize(
        light.view_space_position - input.view_space_position,
        formulas,
    );
    let normal = normalize(input.view_space_normal, formulas);
    // Not guarded: the near plane keeps every shaded point 0.1 or more from the eye.
    let to_eye = normalize(-input.view_space_position, Formulas::Lab);
    let half_vector = normalize(to_eye + to_light, formulas);
    Directions {
        to_light,
        normal,
        to_eye,
        half_vector,
    }
}

/// §8: `viewToWorldRotationTransform * reflect(-viewSpaceDirToEye, viewSpaceNormal)`.
pub fn world_space_reflection_dir(
    input: &FragmentInput,
    uniforms: &Uniforms,
    formulas: Formulas,
) -> DVec3 {
    let d = directions(input, &uniforms.light, formulas);
    uniforms.view_to_world * reflect(-d.to_eye, d.normal)
}

/// A value one line of a step's shader computes, for [`shade_recorded`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Value {
    Scalar(f64),
    /// A direction or position.
    Vector(DVec3),
    /// Light or a material's colour: shown with a swatch.
    Colour(DVec3),
    /// `max(0.0, raw)` of a dot product: `value` is what the shader goes on with, `raw`
    /// the dot product before the clamp, which says why a clamped term is 0.
    Clamped {
        value: f64,
        raw: f64,
    },
}

impl Value {
    /// The value the shader goes on with (a clamped term's clamped value).
    pub fn components(&self) -> Vec<f64> {
        match self {
            Value::Scalar(v) | Value::Clamped { value: v, .. } => vec![*v],
            Value::Vector(v) | Value::Colour(v) => v.to_array().to_vec(),
        }
    }
}

/// A clamped dot product as [`Value::Clamped`].
fn clamped(raw: f64) -> Value {
    Value::Clamped {
        value: max0(raw),
        raw,
    }
}

/// The colour step `step` (1 to 9) writes for one fragment (its alpha is
/// `material_alpha`).
pub fn shade(
    step: usize,
    formulas: Formulas,
    input: &FragmentInput,
    uniforms: &Uniforms,
    textures: &dyn Textures,
) -> DVec3 {
    shade_recorded(step, formulas, input, uniforms, textures, &mut |_, _| {})
}

/// As [`shade`], handing `record` each local variable of the step's shader as it is
/// computed, by its GLSL name, in the shader's order: the lab's terms at one pixel.
pub fn shade_recorded(
    step: usize,
    formulas: Formulas,
    input: &FragmentInput,
    uniforms: &Uniforms,
    textures: &dyn Textures,
    record: &mut impl FnMut(&'static str, Value),
) -> DVec3 {
    use Value::{Colour, Scalar, Vector};
    let material = &uniforms.material;
    let light = &uniforms.light;
    let material_diffuse = textures.diffuse(input.tex_coord) * material.diffuse;
    record("materialDiffuse", Colour(material_diffuse));
    if step == 1 {
        return material_diffuse;
    }
    // §2
    let d = directions(input, light, formulas);
    record("viewSpaceDirToLight", Vector(d.to_light));
    record("viewSpaceNormal", Vector(d.normal));
    let incoming_dot = d.normal.dot(d.to_light);
    let incoming_intensity = max0(incoming_dot);
    record("incomingIntensity", clamped(incoming_dot));
    let incoming_light = incoming_intensity * light.colour_and_intensity;
    record("incomingLight", Colour(incoming_light));
    let ambient = light.ambient_colour_and_intensity;
    let lambert = match step {
        2 => return incoming_light,
        3 => incoming_light * material_diffuse,
        _ => (incoming_light + ambient) * material_diffuse,
    };
    if step <= 4 {
        record("outgoingLight", Colour(lambert));
        return lambert;
    }
    // §5, §6
    record("viewSpaceDirToEye", Vector(d.to_eye));
    record("halfVector", Vector(d.half_vector));
    let exponent = material.specular_exponent;
    let normalization = if step >= 6 {
        let factor = (exponent + 2.0) / 2.0;
        record("specularNormalizationFactor", Scalar(factor));
        factor
    } else {
        1.0
    };
    let half_normal_dot = d.half_vector.dot(d.normal);
    let cos_half_normal = max0(half_normal_dot);
    record("cosHalfNormal", clamped(half_normal_dot));
    let specular_intensity = normalization * blinn_phong_lobe(cos_half_normal, exponent, formulas);
    record("specularIntensity", Scalar(specular_intensity));
    let material_specular = textures.specular(input.tex_coord) * material.specular;
    record("materialSpecular", Colour(material_specular));
    // §7
    let fresnel_specular = if step >= 7 {
        let f = fresnel_schlick(
            material_specular,
            max0(d.to_light.dot(d.half_vector)),
            formulas,
        );
        record("fresnelSpecular", Colour(f));
        f
    } else {
        material_specular
    };
    let mut outgoing_light = lambert + incoming_light * specular_intensity * fresnel_specular;
    // §8
    if step >= 8 {
        let reflection = uniforms.view_to_world * reflect(-d.to_eye, d.normal);
        record("worldSpaceReflectionDir", Vector(reflection));
        let env_sample = textures.environment(reflection);
        record("envSample", Colour(env_sample));
        let fresnel_specular_eye =
            fresnel_schlick(material_specular, max0(d.to_eye.dot(d.normal)), formulas);
        record("fresnelSpecularEye", Colour(fresnel_specular_eye));
        outgoing_light += env_sample * fresnel_specular_eye;
    }
    // §9
    if step >= 9 {
        outgoing_light += material.emissive;
    }
    record("outgoingLight", Colour(outgoing_light));
    outgoing_light
}
