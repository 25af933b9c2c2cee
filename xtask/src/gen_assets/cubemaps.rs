//! Cube maps: `None` (black), `Sky` (a procedural outdoor sky) and `Debug` (labelled
//! flat faces). Faces are stored as OpenGL expects them: `posx negx posy negy posz negz`,
//! row 0 of each image at the top, as in the widely used Humus cube maps.

use std::fs::File;
use std::io::BufWriter;
use std::path::Path;

use anyhow::{Context, Result};
use glam::{Vec2, Vec3};
use image::codecs::jpeg::JpegEncoder;
use image::{Rgb, RgbImage};

use super::font;
use super::noise::fractal_noise;

/// File names of the faces, in GL_TEXTURE_CUBE_MAP_POSITIVE_X + i order.
const FACES: [&str; 6] = ["posx", "negx", "posy", "negy", "posz", "negz"];

/// The world direction through a point of face `face`, OpenGL convention: s runs to the
/// right of the stored image and t downwards (row 0 = top), both in [-1, 1].
fn face_direction(face: usize, s: f32, t: f32) -> Vec3 {
    match face {
        0 => Vec3::new(1.0, -t, -s),
        1 => Vec3::new(-1.0, -t, s),
        2 => Vec3::new(s, 1.0, t),
        3 => Vec3::new(s, -1.0, -t),
        4 => Vec3::new(s, -t, 1.0),
        5 => Vec3::new(-s, -t, -1.0),
        _ => unreachable!("a cube has six faces"),
    }
}

fn save_png(image: &RgbImage, path: &Path) -> Result<()> {
    image
        .save(path)
        .with_context(|| format!("writing {}", path.display()))
}

pub fn write_none(dir: &Path) -> Result<()> {
    let black = RgbImage::new(4, 4);
    for name in FACES {
        save_png(&black, &dir.join(format!("{name}.png")))?;
    }
    Ok(())
}

// ---------------------------------------------------------------------------------------
// Sky

const SKY_SIZE: u32 = 256;
const SKY_JPEG_QUALITY: u8 = 85;
/// Roughly behind and to the right of the default camera, so the gold shell reflects it.
const SUN_DIRECTION: Vec3 = Vec3::new(0.35, 0.45, 0.82);
/// Angular radius of the sun disc; larger than the real 0.27° so it spans a few texels.
const SUN_RADIUS_DEGREES: f32 = 2.5;

pub fn write_sky(dir: &Path) -> Result<()> {
    // 3 × 3 samples per texel smooth the sun's edge and the cloud outlines.
    const SAMPLES: u32 = 3;
    for (face, name) in FACES.iter().enumerate() {
        let image = RgbImage::from_fn(SKY_SIZE, SKY_SIZE, |x, y| {
            let mut sum = Vec3::ZERO;
            for sy in 0..SAMPLES {
                for sx in 0..SAMPLES {
                    let offset = (Vec2::new(sx as f32, sy as f32) + 0.5) / SAMPLES as f32;
                    let st = (Vec2::new(x as f32, y as f32) + offset) / SKY_SIZE as f32 * 2.0 - 1.0;
                    sum += sky_colour(face_direction(face, st.x, st.y).normalize());
                }
            }
            to_rgb(sum / (SAMPLES * SAMPLES) as f32)
        });
        let path = dir.join(format!("{name}.jpg"));
        let file = File::create(&path).with_context(|| format!("creating {}", path.display()))?;
        JpegEncoder::new_with_quality(BufWriter::new(file), SKY_JPEG_QUALITY)
            .encode_image(&image)
            .with_context(|| format!("writing {}", path.display()))?;
    }
    Ok(())
}

/// The sky's colour (sRGB-encoded, 0..1) seen along the unit direction `d`. It depends on
/// the direction only, which keeps the map continuous across face edges.
fn sky_colour(d: Vec3) -> Vec3 {
    let elevation = d.y;

    // Deep blue at the zenith, pale near the horizon.
    let zenith = Vec3::new(0.20, 0.40, 0.78);
    let horizon = Vec3::new(0.74, 0.84, 0.95);
    let mut sky = horizon.lerp(zenith, 1.0 - (1.0 - elevation.max(0.0)).powi(3));

    // Sun: a wide faint halo, a tighter glow, and the disc with a soft edge.
    let cos_to_sun = d.dot(SUN_DIRECTION.normalize());
    let glow = Vec3::new(1.0, 0.85, 0.6);
    sky +=
        glow * (0.12 * ((cos_to_sun - 1.0) * 6.0).exp() + 0.3 * ((cos_to_sun - 1.0) * 80.0).exp());
    let angle = cos_to_sun.clamp(-1.0, 1.0).acos().to_degrees();
    let disc = 1.0 - smoothstep(SUN_RADIUS_DEGREES - 0.4, SUN_RADIUS_DEGREES, angle);
    sky = sky.lerp(Vec3::new(1.0, 0.98, 0.92), disc);

    // Clouds on a flat layer overhead: project the direction onto it, so they shrink
    // and thin out towards the horizon like real ones.
    if elevation > 0.0 {
        let layer = Vec2::new(d.x, d.z) / (elevation + 0.1);
        let density = fractal_noise(layer * 1.3 + Vec2::new(17.0, 5.0), 5, 1);
        let cover = smoothstep(0.52, 0.75, density) * smoothstep(0.0, 0.2, elevation);
        // Thick parts are a little grey, as their undersides are in shadow.
        let cloud =
            Vec3::splat(0.98).lerp(Vec3::new(0.78, 0.80, 0.84), smoothstep(0.65, 0.9, density));
        sky = sky.lerp(cloud, cover * 0.9);
    }

    // Ground: fields of green and brown, fading into haze at the horizon where the
    // projected pattern would get too fine to show.
    let depth = (-elevation).max(0.0);
    let fields = Vec2::new(d.x, d.z) / (depth + 0.05);
    let mix = smoothstep(0.35, 0.65, fractal_noise(fields * 1.2, 4, 2));
    let ground = Vec3::new(0.27, 0.38, 0.17).lerp(Vec3::new(0.42, 0.33, 0.21), mix);
    let ground = ground * (0.8 + 0.2 * depth);
    let haze = Vec3::new(0.58, 0.64, 0.62);
    let ground = haze.lerp(ground, smoothstep(0.0, 0.15, depth));

    ground.lerp(sky, smoothstep(-0.01, 0.01, elevation))
}

fn smoothstep(edge0: f32, edge1: f32, x: f32) -> f32 {
    let t = ((x - edge0) / (edge1 - edge0)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

fn to_rgb(colour: Vec3) -> Rgb<u8> {
    let byte = |c: f32| (c.clamp(0.0, 1.0) * 255.0).round() as u8;
    Rgb([byte(colour.x), byte(colour.y), byte(colour.z)])
}

// ---------------------------------------------------------------------------------------
// Debug

const DEBUG_SIZE: u32 = 128;
const TEXT_SCALE: u32 = 8;

/// Opposite faces get complementary colours: X red/cyan, Y green/magenta, Z blue/yellow.
const DEBUG_FACES: [(&str, [u8; 3]); 6] = [
    ("+X", [210, 40, 40]),
    ("-X", [40, 200, 210]),
    ("+Y", [40, 170, 50]),
    ("-Y", [200, 50, 200]),
    ("+Z", [40, 70, 210]),
    ("-Z", [230, 210, 40]),
];

/// Each face: a flat colour, its name in big letters, and a white square in the
/// top-left corner, so a mirrored, rotated or swapped face is obvious on screen.
pub fn write_debug(dir: &Path) -> Result<()> {
    for ((label, colour), name) in DEBUG_FACES.iter().zip(FACES) {
        let mut image = RgbImage::from_pixel(DEBUG_SIZE, DEBUG_SIZE, Rgb(*colour));

        // Black outline, white inside: visible on the light faces too.
        fill_rect(&mut image, 6, 6, 20, 20, Rgb([0, 0, 0]));
        fill_rect(&mut image, 8, 8, 16, 16, Rgb([255, 255, 255]));

        let luminance = 0.3 * colour[0] as f32 + 0.59 * colour[1] as f32 + 0.11 * colour[2] as f32;
        let ink = if luminance > 140.0 {
            Rgb([0, 0, 0])
        } else {
            Rgb([255, 255, 255])
        };
        let (width, height) = font::text_size(label, TEXT_SCALE);
        let left = (DEBUG_SIZE - width) / 2;
        let top = (DEBUG_SIZE - height) / 2;
        font::draw_text(&mut image, label, left, top, TEXT_SCALE, ink);

        save_png(&image, &dir.join(format!("{name}.png")))?;
    }
    Ok(())
}

fn fill_rect(image: &mut RgbImage, left: u32, top: u32, width: u32, height: u32, colour: Rgb<u8>) {
    for y in top..top + height {
        for x in left..left + width {
            image.put_pixel(x, y, colour);
        }
    }
}
