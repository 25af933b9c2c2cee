//! Whether a loaded model can be viewed and drawn: not a point, not too large or far
//! to view, normals the shader can normalise; and warnings for what would draw as
//! nothing, nearly nothing, or very slowly.

use anyhow::{bail, Result};
use glam::Vec3;
use std::path::Path;

use super::{bounding_radius, Vertex};

/// The smallest a model may be across: below it, its triangles' arithmetic in `f32`
/// (areas, normals, the camera's planes) underflows, and it is a point.
pub const SMALLEST_MODEL: f32 = 1e-12;
/// The largest a model may be across or away from the origin: beyond it the default
/// camera distance (3.1 × half its size) would pass the settings' largest value.
pub const LARGEST_MODEL: f32 = crate::limits::LARGEST_VALUE / 4.0;

/// How many times over a model's triangles may cover its bounding box's surface before
/// the load warns that drawing it will be slow (a closed mesh covers it about once).
const MOST_OVERLAP: f64 = 50.0;

/// A model that cannot be viewed: a single point, or too large or far.
pub(super) fn check_size(path: &Path, aabb_min: Vec3, aabb_max: Vec3) -> Result<()> {
    // In f64: the span of two points 1e-40 apart is not 0 there.
    let (lo, hi) = (aabb_min.as_dvec3(), aabb_max.as_dvec3());
    let span = (hi - lo).length();
    let far = lo.abs().max(hi.abs()).max_element();
    if span.is_finite() && span < SMALLEST_MODEL as f64 {
        bail!(
            "model {} is a single point: every vertex its faces use is at {} \
             (to within {span:.1e}), so there is nothing to view",
            path.display(),
            aabb_min
        );
    }
    if !span.is_finite() || span > LARGEST_MODEL as f64 || far > LARGEST_MODEL as f64 {
        bail!(
            "model {} is too large to view: it spans {span:.2e} units and reaches \
             {far:.2e} from the origin (at most {LARGEST_MODEL:e}); scale it down",
            path.display()
        );
    }
    Ok(())
}

/// Warnings for a model that would draw as nothing or nearly: only zero-area
/// triangles, or far from the origin that the lab's camera orbits.
pub(super) fn placement_warnings(
    path: &Path,
    vertices: &[Vertex],
    indices: &[u32],
    aabb_min: Vec3,
    aabb_max: Vec3,
) -> Vec<String> {
    let mut warnings = Vec::new();
    let area = |t: &[u32]| {
        let p = |k: usize| vertices[t[k] as usize].position.as_dvec3();
        (p(1) - p(0)).cross(p(2) - p(0)).length()
    };
    let total: f64 = indices.chunks_exact(3).map(area).sum::<f64>() * 0.5;
    if total == 0.0 {
        warnings.push(format!(
            "warning: {}: every triangle has zero area (its corners are on one line), \
             so nothing is drawn",
            path.display()
        ));
    }
    // Triangles that cover the bounding box's surface many times over overlap: each is
    // shaded, so a frame takes that many times longer, minutes on a software renderer.
    let [a, b, c] = (aabb_max - aabb_min).as_dvec3().to_array();
    let surface = 2.0 * (a * b + b * c + c * a);
    let overlap = total / surface;
    if surface > 0.0 && overlap > MOST_OVERLAP {
        warnings.push(format!(
            "warning: {}: its {} triangles cover its bounding box's surface about {overlap:.0} \
             times over (they overlap): every frame shades each of them, so it may take \
             seconds or minutes to draw, most of all with a software renderer such as llvmpipe",
            path.display(),
            indices.len() / 3
        ));
    }
    let centre = (aabb_min + aabb_max) * 0.5;
    let radius = bounding_radius(aabb_min, aabb_max);
    let far = centre.length();
    if far > 10.0 * radius.max(f32::MIN_POSITIVE) {
        // The camera beyond the model on the line from the origin, looking back at it:
        // the lab's orbit (settings::orbit_offset) with these angles points there.
        let yaw = (-centre.x).atan2(centre.z).to_degrees();
        let pitch = (-centre.y / far)
            .clamp(-1.0, 1.0)
            .asin()
            .to_degrees()
            .clamp(-89.0, 89.0);
        warnings.push(format!(
            "warning: {}: the model's centre is {far:.3} from the origin, {:.0} times its \
             size; the camera orbits the origin, as in the lab, so the model looks small. \
             Move it to the origin in your modelling tool, or frame it with \
             --camera-yaw {yaw:.1} --camera-pitch {pitch:.1} --camera-distance {:.3}",
            path.display(),
            far / radius.max(f32::MIN_POSITIVE),
            far + super::start_distance(radius)
        ));
    }
    warnings
}

/// Normals whose length squared is not a normal `f32` (shorter than about 1e-19 or
/// longer than 1e19) cannot be normalised by the shader: scaled to length 1 here, in
/// `f64`. Returns how many.
pub(super) fn rescale_normals(vertices: &mut [Vertex]) -> usize {
    let mut count = 0;
    for vertex in vertices {
        let n = vertex.normal;
        let length_squared = n.length_squared();
        if n != Vec3::ZERO && n.is_finite() && !(1e-30..=1e30).contains(&length_squared) {
            vertex.normal = n.as_dvec3().normalize_or_zero().as_vec3();
            count += 1;
        }
    }
    count
}
