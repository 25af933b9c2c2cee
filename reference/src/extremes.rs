//! The extreme cases the probe runs (tests/tests/extremes.rs): inputs at and beyond
//! the edges of the lab's formulas, and for those where the formulas are undefined,
//! the limit the guarded shaders choose, expressed with the lab's formulas for a
//! defined case.

use glam::{DQuat, DVec3, Vec2, Vec3};

use super::fragment::{CaseTextures, FragmentCase};
use super::shading::Formulas;

/// What the guarded shaders give where the lab's formulas are undefined.
#[derive(Clone, Copy)]
pub enum Limit {
    /// The lab's value for another, defined case.
    SameAs(&'static str, fn(FragmentCase) -> FragmentCase),
    /// The lab's value without the direct highlight: ambient, diffuse, mirror, emission.
    NoHighlight(&'static str),
}

pub struct Case {
    pub name: &'static str,
    pub input: FragmentCase,
    pub limit: Option<Limit>,
}

const EYE_AXIS_POINT: Vec3 = Vec3::new(0.0, 0.0, -3.0);

/// The gold of the main sphere, lit as in the lab, seen at an angle.
fn gold() -> FragmentCase {
    FragmentCase {
        view_space_position: Vec3::new(0.4, -0.3, -2.5),
        view_space_normal: Vec3::new(0.2, 0.3, 1.0).normalize(),
        tex_coord: Vec2::new(0.3, 0.7),
        view_space_light_position: Vec3::new(1.5, 2.0, -1.0),
        light_colour_and_intensity: Vec3::new(0.9, 0.9, 0.6),
        ambient_colour_and_intensity: Vec3::splat(0.1),
        material_diffuse: Vec3::new(0.5, 0.35, 0.06),
        material_specular: Vec3::new(1.0, 0.71, 0.12),
        material_emissive: Vec3::ZERO,
        material_specular_exponent: 55.0,
        material_alpha: 1.0,
    }
}

/// A point on the eye's axis (the direction to the eye is exactly (0, 0, 1)).
fn on_axis(normal: Vec3, light: Vec3) -> FragmentCase {
    FragmentCase {
        view_space_position: EYE_AXIS_POINT,
        view_space_normal: normal,
        view_space_light_position: light,
        ..gold()
    }
}

/// The gold case with its normal `degrees` away from the half vector, exponent `n`.
fn near_half_vector(degrees: f64, n: f32) -> FragmentCase {
    let c = gold();
    let p = c.view_space_position.as_dvec3();
    let to_light = (c.view_space_light_position.as_dvec3() - p).normalize();
    let half = (to_light - p.normalize()).normalize();
    let axis = half.cross(DVec3::X).normalize();
    let normal = DQuat::from_axis_angle(axis, degrees.to_radians()) * half;
    FragmentCase {
        view_space_normal: normal.as_vec3(),
        material_specular_exponent: n,
        ..c
    }
}

/// The light at the eye: its direction equals the eye direction bit for bit, so the
/// cosines in Schlick's term are 1 up to f32 rounding, which can land above 1.
fn light_at_eye(position: Vec3) -> FragmentCase {
    FragmentCase {
        view_space_position: position,
        view_space_normal: -position.normalize(),
        view_space_light_position: Vec3::ZERO,
        ..gold()
    }
}

/// The same point with no direct light: the light dark and moved where its direction
/// and the half vector are defined.
fn unlit(c: FragmentCase) -> FragmentCase {
    FragmentCase {
        light_colour_and_intensity: Vec3::ZERO,
        view_space_light_position: c.view_space_position + Vec3::new(0.3, 1.0, 0.2),
        ..c
    }
}

fn defined(name: &'static str, input: FragmentCase) -> Case {
    Case {
        name,
        input,
        limit: None,
    }
}

fn undefined(name: &'static str, input: FragmentCase, limit: Limit) -> Case {
    Case {
        name,
        input,
        limit: Some(limit),
    }
}

/// The gold case, changed by `f`.
fn gold_with(f: impl FnOnce(&mut FragmentCase)) -> FragmentCase {
    let mut c = gold();
    f(&mut c);
    c
}

const NO_HIGHLIGHT_AT_EXPONENT_0: Limit = Limit::SameAs(
    "pow(0, 0) taken as its limit for exponent → 0+: no highlight",
    |c| FragmentCase {
        material_specular_exponent: 1e-30,
        ..c
    },
);

/// The gold case with the light a little behind the surface, beside the point.
fn light_behind() -> FragmentCase {
    gold_with(|c| {
        let beside = c.view_space_normal.cross(Vec3::X).normalize();
        c.view_space_light_position = c.view_space_position + beside - 0.01 * c.view_space_normal;
    })
}

/// Every extreme case, named: a table that reads best whole.
#[allow(clippy::too_many_lines)] // a list of cases, one after the other
pub fn cases() -> Vec<Case> {
    let with = |f: &dyn Fn(&mut FragmentCase)| gold_with(f);
    let facing_away = FragmentCase {
        // The light behind the facets that face the eye: cos(h, n) clamps to 0.
        view_space_normal: Vec3::new(0.0, -1.0, 0.2).normalize(),
        view_space_light_position: Vec3::new(0.4, -0.3, -5.0),
        ..gold()
    };
    // Seen from behind (n·v = −0.7) and lit (n·l = 0.6), the half vector faces away.
    let lit_but_half_vector_away = on_axis(
        Vec3::new(1.0, 0.0, -1.0).normalize(),
        EYE_AXIS_POINT + Vec3::new(2.0, 0.0, 0.2),
    );
    let zero_half_vector = Vec3::new(0.0, 0.0, -5.0); // straight behind the point
    vec![
        defined("gold, lit at an angle", gold()),
        defined(
            "inner sphere material",
            with(&|c| {
                c.material_diffuse = Vec3::splat(0.2);
                c.material_specular = Vec3::splat(0.02);
                c.material_specular_exponent = 5.0;
            }),
        ),
        defined(
            "foot material (no specular)",
            with(&|c| {
                c.material_diffuse = Vec3::splat(0.8);
                c.material_specular = Vec3::ZERO;
                c.material_specular_exponent = 1.0;
            }),
        ),
        defined("exponent 0", near_half_vector(5.0, 0.0)),
        undefined(
            "exponent 0, facet facing away",
            FragmentCase {
                material_specular_exponent: 0.0,
                ..facing_away
            },
            NO_HIGHLIGHT_AT_EXPONENT_0,
        ),
        undefined(
            "exponent 0, lit facet, half vector facing away",
            FragmentCase {
                material_specular_exponent: 0.0,
                ..lit_but_half_vector_away
            },
            NO_HIGHLIGHT_AT_EXPONENT_0,
        ),
        defined("exponent 1e-3", near_half_vector(5.0, 1e-3)),
        defined(
            "exponent 1e-3, facet facing away",
            FragmentCase {
                material_specular_exponent: 1e-3,
                ..facing_away
            },
        ),
        defined("exponent 1", near_half_vector(5.0, 1.0)),
        defined("exponent 55", near_half_vector(5.0, 55.0)),
        defined("exponent 2000", near_half_vector(1.0, 2000.0)),
        defined("exponent 1e4", near_half_vector(0.5, 1e4)),
        defined(
            "exponent 1e6, normal 1° off the half vector",
            near_half_vector(1.0, 1e6),
        ),
        defined(
            "exponent 1e6, normal along the half vector",
            on_axis(Vec3::Z, Vec3::ZERO),
        ),
        defined(
            "exponent 55, normal along the half vector",
            FragmentCase {
                material_specular_exponent: 55.0,
                ..on_axis(Vec3::Z, Vec3::ZERO)
            },
        ),
        defined(
            "exponent 2000, normal along a slanted half vector",
            near_half_vector(0.0, 2000.0),
        ),
        undefined(
            "light exactly on the shaded point",
            FragmentCase {
                view_space_light_position: gold().view_space_position,
                ..gold()
            },
            Limit::SameAs("no direction to the light: no direct light", unlit),
        ),
        defined(
            "light 1e-3 from the shaded point",
            FragmentCase {
                view_space_light_position: gold().view_space_position + Vec3::new(0.0, 1e-3, 0.0),
                ..gold()
            },
        ),
        undefined(
            "light opposite the eye direction (zero half vector)",
            on_axis(Vec3::new(0.3, 0.2, 1.0).normalize(), zero_half_vector),
            Limit::SameAs(
                "no half vector: no highlight (the facet is unlit anyway)",
                unlit,
            ),
        ),
        undefined(
            "zero half vector, normal facing the light",
            on_axis(Vec3::new(0.3, 0.2, -1.0).normalize(), zero_half_vector),
            Limit::NoHighlight("no half vector: no highlight, the diffuse light stays"),
        ),
        defined(
            "grazing view, n·v = 1e-6",
            on_axis(Vec3::new(1.0, 0.0, 1e-6), Vec3::new(2.0, 1.0, -2.6)),
        ),
        defined(
            "grazing view, n·v = 0",
            on_axis(Vec3::X, Vec3::new(2.0, 1.0, -2.6)),
        ),
        defined(
            "grazing view, n·v = -1e-3",
            on_axis(Vec3::new(1.0, 0.0, -1e-3), Vec3::new(2.0, 1.0, -2.6)),
        ),
        undefined(
            "zero-length normal",
            on_axis(Vec3::ZERO, Vec3::new(2.0, 1.0, -2.6)),
            Limit::SameAs(
                "no orientation: no direct light; the mirror term sees it edge-on",
                |c| FragmentCase {
                    view_space_normal: Vec3::X,
                    ..unlit(c)
                },
            ),
        ),
        defined(
            "normal of length 1e-18",
            with(&|c| c.view_space_normal *= 1e-18),
        ),
        defined(
            "normal of length 1e-3",
            with(&|c| c.view_space_normal *= 1e-3),
        ),
        defined(
            "normal of length 0.5 (interpolated)",
            with(&|c| c.view_space_normal *= 0.5),
        ),
        defined(
            "normal of length 1e3",
            with(&|c| c.view_space_normal *= 1e3),
        ),
        defined(
            "light intensity 0",
            with(&|c| c.light_colour_and_intensity = Vec3::ZERO),
        ),
        defined(
            "light intensity 1e6",
            with(&|c| c.light_colour_and_intensity = Vec3::new(0.9, 0.9, 0.6) * 1e6),
        ),
        defined(
            "light 1e6 away",
            with(&|c| c.view_space_light_position = Vec3::new(3e5, 8e5, 5e5)),
        ),
        defined("light just behind the surface", light_behind()),
        defined(
            "black material",
            with(&|c| {
                c.material_diffuse = Vec3::ZERO;
                c.material_specular = Vec3::ZERO;
            }),
        ),
        defined(
            "white material",
            with(&|c| {
                c.material_diffuse = Vec3::ONE;
                c.material_specular = Vec3::ONE;
            }),
        ),
        defined(
            "emissive-only material",
            with(&|c| {
                c.material_diffuse = Vec3::ZERO;
                c.material_specular = Vec3::ZERO;
                c.material_emissive = Vec3::new(1.0, 0.5, 0.25);
            }),
        ),
        defined(
            "light at the eye, head-on (cos = 1), 1",
            light_at_eye(Vec3::new(-1.3, 0.7, -2.9)),
        ),
        defined(
            "light at the eye, head-on (cos = 1), 2",
            light_at_eye(Vec3::new(0.37, 0.61, -1.7)),
        ),
        defined(
            "light at the eye, head-on (cos = 1), 3",
            light_at_eye(Vec3::new(2.1, -1.9, -3.3)),
        ),
    ]
}

impl Limit {
    /// What the guarded shaders choose, in words.
    pub fn says(&self) -> &'static str {
        match self {
            Limit::SameAs(says, _) | Limit::NoHighlight(says) => says,
        }
    }

    /// The value the guarded shaders must give for an undefined case, from the lab's formulas.
    pub fn value(&self, c: &FragmentCase, step: usize, t: &CaseTextures) -> DVec3 {
        let lab = |c: &FragmentCase, step| c.reference(step, Formulas::Lab, t)[0];
        match self {
            Limit::SameAs(_, equivalent) => lab(&equivalent(*c), step),
            Limit::NoHighlight(_) => {
                let unlit = unlit(*c);
                // Steps 1 and 2 give the diffuse reflectance and the incoming light.
                let diffuse_light = match step {
                    1 => DVec3::ZERO,
                    2 => lab(c, 2),
                    _ => lab(c, 2) * lab(c, 1),
                };
                lab(&unlit, step) + diffuse_light
            }
        }
    }
}
