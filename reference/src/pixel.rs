//! One pixel's terms: what a step's shader computes at the pixel a student points at,
//! line by line, from the reference, without rendering the frame. Only the textures of
//! the surface seen there are loaded, and the cube map only for steps 8 and 9.

use anyhow::Result;
use glam::{DVec2, DVec3};

use super::image::{fragment_input, shade_pixel};
use super::raster::Hit;
use super::scene::{Scene, Surface, TextureCache};
use super::shading::{Formulas, FragmentInput, Value};

/// What one pixel shows.
#[derive(Clone, Debug)]
pub struct PixelProbe {
    pub x: u32,
    pub y: u32,
    pub seen: Seen,
    /// What the GPU may show there instead: the pixel's centre is so near an edge that
    /// its f32 arithmetic may put it on the other side (or GL's choice there is the
    /// driver's). Empty for most pixels.
    pub others: Vec<Seen>,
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
    /// The triangle seen, an index into the scene's triangles.
    pub triangle: usize,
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
/// the surface there needs through `cache`; and those of what the GPU may show instead.
pub fn probe(
    scene: &mut Scene,
    step: usize,
    formulas: Formulas,
    x: u32,
    y: u32,
    cache: &mut TextureCache,
) -> Result<PixelProbe> {
    let candidates = scene.candidates_at(x, y);
    let mut seen_at = |hit| seen(scene, step, formulas, hit, [x, y], cache);
    let seen = seen_at(candidates.hit)?;
    let others = (candidates.others.into_iter())
        .map(seen_at)
        .collect::<Result<_>>()?;
    Ok(PixelProbe { x, y, seen, others })
}

/// What pixel (`x`, `y`) shows where it sees `hit`.
fn seen(
    scene: &mut Scene,
    step: usize,
    formulas: Formulas,
    hit: Option<Hit>,
    [x, y]: [u32; 2],
    cache: &mut TextureCache,
) -> Result<Seen> {
    let Some(hit) = hit else {
        return Ok(Seen::Nothing);
    };
    let surface = scene.triangle_surfaces[hit.triangle];
    let Surface::Shaded {
        name, transparent, ..
    } = &scene.surfaces[surface]
    else {
        return Ok(Seen::LightMarker);
    };
    let (material, transparent) = (name.clone(), *transparent);
    let notes = (scene.load_surface_or_default(surface, cache).into_iter())
        .map(|e| format!("{e}; the default white texture, as the lab draws it"))
        .collect();
    if step >= 8 {
        scene.load_environment(cache)?;
    }
    let mut terms = Vec::new();
    let pixel = shade_pixel(scene, step, formulas, hit.triangle, x, y, &mut |n, v| {
        terms.push((n, v))
    });
    let centre = DVec2::new(x as f64 + 0.5, y as f64 + 0.5);
    Ok(Seen::Surface(Box::new(Shaded {
        material,
        triangle: hit.triangle,
        notes,
        transparent,
        alpha: pixel.alpha,
        input: fragment_input(scene, hit.triangle, centre),
        terms,
        colour: pixel.colour,
        range: pixel.range,
    })))
}
