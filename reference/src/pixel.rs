//! One pixel's terms: what a step's shader computes at the pixel a student points at,
//! line by line, from the reference, without rendering the frame. Only the textures of
//! the surface seen there are loaded, and the cube map only for steps 8 and 9.

use anyhow::Result;
use glam::{DVec2, DVec3};

use super::image::{fragment_input, shade_pixel};
use super::scene::{Scene, Surface, TextureCache};
use super::shading::{Formulas, FragmentInput, Value};

/// What one pixel shows.
#[derive(Clone, Debug)]
pub struct PixelProbe {
    pub x: u32,
    pub y: u32,
    pub seen: Seen,
}

/// The surface at a pixel.
#[derive(Clone, Debug)]
pub enum Seen {
    /// No surface: the clear colour.
    Nothing,
    /// The light's marker sphere, drawn in one colour by its own shader.
    LightMarker,
    Surface(Box<Shaded>),
}

/// A model surface at a pixel, and the step's terms there.
#[derive(Clone, Debug)]
pub struct Shaded {
    pub material: String,
    /// What the reference could not load, and what it used instead.
    pub notes: Vec<String>,
    /// Blended over what lies behind it: the screen shows a mix, not this fragment.
    pub transparent: bool,
    /// `material_alpha`, the fragment's alpha.
    pub alpha: f64,
    /// The interpolated `VertexData` the fragment shader receives.
    pub input: FragmentInput,
    /// The shader's local variables in its order, by their GLSL names.
    pub terms: Vec<(&'static str, Value)>,
    /// The fragment's colour with GL's exact level of detail.
    pub colour: DVec3,
    /// The lowest and highest colour texture filtering may give.
    pub range: [DVec3; 2],
}

/// Step `step`'s terms at pixel (`x`, `y`) of `scene` (row 0 at the top), loading what
/// the surface there needs through `cache`.
pub fn probe(
    scene: &mut Scene,
    step: usize,
    formulas: Formulas,
    x: u32,
    y: u32,
    cache: &mut TextureCache,
) -> Result<PixelProbe> {
    let seen = match scene.hit_at(x, y) {
        None => Seen::Nothing,
        Some(hit) => {
            let surface = scene.triangle_surfaces[hit.triangle];
            match &scene.surfaces[surface] {
                Surface::Unlit { .. } => Seen::LightMarker,
                Surface::Shaded {
                    name, transparent, ..
                } => {
                    let (material, transparent) = (name.clone(), *transparent);
                    let notes = (scene.load_surface_or_default(surface, cache).into_iter())
                        .map(|e| format!("{e}; the default white texture, as the lab draws it"))
                        .collect();
                    if step >= 8 {
                        scene.load_environment(cache)?;
                    }
                    let mut terms = Vec::new();
                    let pixel =
                        shade_pixel(scene, step, formulas, hit.triangle, x, y, &mut |n, v| {
                            terms.push((n, v))
                        });
                    let centre = DVec2::new(x as f64 + 0.5, y as f64 + 0.5);
                    Seen::Surface(Box::new(Shaded {
                        material,
                        notes,
                        transparent,
                        alpha: pixel.alpha,
                        input: fragment_input(scene, hit.triangle, centre),
                        terms,
                        colour: pixel.colour,
                        range: pixel.range,
                    }))
                }
            }
        }
    };
    Ok(PixelProbe { x, y, seen })
}
