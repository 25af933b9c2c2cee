//! `IndentC.png`: the inner sphere's texture, an off-white surface with a regular grid
//! of round dimples, shaded as if lit from the top left.

use std::path::Path;

use anyhow::{Context, Result};
use glam::{Vec2, Vec3};
use image::{Rgb, RgbImage};

const SIZE: u32 = 256;
/// Dimples per row and column. SIZE is a multiple, so the texture tiles seamlessly.
const DIMPLES: u32 = 8;
const CELL: f32 = (SIZE / DIMPLES) as f32;
/// Dimple radius in texels; below half a cell, so dimples never cross a cell (or tile) edge.
const RADIUS: f32 = 12.0;
/// Dimple depth in texels: the steepest wall then has a slope of about 0.8.
const DEPTH: f32 = 6.0;
const BASE: Vec3 = Vec3::new(0.86, 0.85, 0.82);

pub fn write_indent_texture(path: &Path) -> Result<()> {
    // 4 × 4 samples per texel keep the dimple outlines smooth.
    const SAMPLES: u32 = 4;
    // Image axes: x right, y down, z out of the image towards the viewer.
    let light = Vec3::new(-1.0, -1.0, 1.2).normalize();
    let image = RgbImage::from_fn(SIZE, SIZE, |x, y| {
        let mut sum = Vec3::ZERO;
        for sy in 0..SAMPLES {
            for sx in 0..SAMPLES {
                let offset = (Vec2::new(sx as f32, sy as f32) + 0.5) / SAMPLES as f32;
                let p = Vec2::new(x as f32, y as f32) + offset;
                sum += shade(p, light);
            }
        }
        let colour = sum / (SAMPLES * SAMPLES) as f32;
        let byte = |c: f32| (c.clamp(0.0, 1.0) * 255.0).round() as u8;
        Rgb([byte(colour.x), byte(colour.y), byte(colour.z)])
    });
    image
        .save(path)
        .with_context(|| format!("writing {}", path.display()))
}

/// Colour at texel position `p`. Each dimple is the height field
/// h(r) = -DEPTH · (1 − r²/RADIUS²)², smooth where it meets the flat surface.
fn shade(p: Vec2, light: Vec3) -> Vec3 {
    let from_centre = p - (p / CELL).floor() * CELL - Vec2::splat(CELL / 2.0);
    let q = from_centre.length_squared() / (RADIUS * RADIUS);
    if q >= 1.0 {
        return BASE;
    }
    // dh/dx and dh/dy of the height field above.
    let gradient = from_centre * (4.0 * DEPTH * (1.0 - q) / (RADIUS * RADIUS));
    let normal = Vec3::new(-gradient.x, -gradient.y, 1.0).normalize();
    // 1 on the flat surface; the wall facing the light is brighter, the other darker.
    let lighting = normal.dot(light).max(0.0) / light.z;
    // The bottom of the bowl gets a little less ambient light.
    let occlusion = 1.0 - 0.1 * (1.0 - q) * (1.0 - q);
    BASE * (0.35 + 0.65 * lighting.min(1.2)) * occlusion
}
