//! The large inputs, generated at run time under `target/bench-inputs/` (never committed):
//! a cube map of six 2048² JPEG faces and a 500k-triangle v/vt/vn sphere OBJ.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use lab_render::texture::CUBE_FACES;

/// Generated once and reused: the files depend only on these constants.
pub struct Inputs {
    pub folder: PathBuf,
    pub cube_map: PathBuf,
    pub sphere_obj: PathBuf,
    pub sphere_triangles: usize,
}

pub const FACE_SIZE: u32 = 2048;
/// 500 × 500 quads of two triangles: 500k triangles, as the original lab's test sphere.
const SEGMENTS: usize = 500;
const RINGS: usize = 500;

pub fn prepare(target_dir: &Path) -> Result<Inputs> {
    let folder = target_dir.join("bench-inputs");
    let cube_map = folder.join(format!("cube_{FACE_SIZE}"));
    let sphere_obj = folder.join("sphere_500k.obj");
    fs::create_dir_all(&cube_map).with_context(|| format!("create {}", cube_map.display()))?;
    for (index, face) in CUBE_FACES.iter().enumerate() {
        let path = cube_map.join(format!("{face}.jpg"));
        if !path.is_file() {
            write_face(&path, index as u32)?;
        }
    }
    if !sphere_obj.is_file() {
        write_sphere(&sphere_obj)?;
    }
    Ok(Inputs {
        folder,
        cube_map,
        sphere_obj,
        sphere_triangles: 2 * SEGMENTS * RINGS,
    })
}

/// A face with smooth gradients, waves and some fine noise, so that it compresses like
/// a photograph (about 1 MB at quality 90) rather than like a flat colour.
fn write_face(path: &Path, face: u32) -> Result<()> {
    let size = FACE_SIZE;
    let image = image::RgbImage::from_fn(size, size, |x, y| {
        let (u, v) = (x as f32 / size as f32, y as f32 / size as f32);
        let noise = (hash(x, y, face) % 24) as f32 - 12.0;
        let wave = ((u * 40.0 + face as f32).sin() * (v * 25.0).cos()) * 40.0;
        let channel =
            |base: f32, slope: f32| (base + slope * v + wave + noise).clamp(0.0, 255.0) as u8;
        image::Rgb([
            channel(60.0 + 20.0 * face as f32, 80.0),
            channel(120.0, 60.0 * u),
            channel(200.0, -120.0),
        ])
    });
    let mut jpeg = Vec::new();
    image::codecs::jpeg::JpegEncoder::new_with_quality(&mut jpeg, 90)
        .encode_image(&image)
        .with_context(|| format!("encode {}", path.display()))?;
    // Whole or not at all: a face cut short by an interrupted run would be reused.
    lab_scene::files::write_atomic(path, &jpeg)
}

fn hash(x: u32, y: u32, seed: u32) -> u32 {
    let mut h =
        x.wrapping_mul(0x9E37_79B1) ^ y.wrapping_mul(0x85EB_CA77) ^ seed.wrapping_mul(0xC2B2_AE3D);
    h ^= h >> 15;
    h = h.wrapping_mul(0x2C1B_3C6D);
    h ^ (h >> 12)
}

/// A latitude/longitude sphere with positions, texture coordinates and normals, each
/// corner written `v/vt/vn` as an exporter does (about 53 MB).
fn write_sphere(path: &Path) -> Result<()> {
    let mut out = Vec::new();
    writeln!(
        out,
        "# {} triangle sphere for the Shading Lab bench",
        2 * SEGMENTS * RINGS
    )?;
    for ring in 0..=RINGS {
        let polar = std::f32::consts::PI * ring as f32 / RINGS as f32;
        for segment in 0..=SEGMENTS {
            let azimuth = std::f32::consts::TAU * segment as f32 / SEGMENTS as f32;
            let (x, y, z) = (
                polar.sin() * azimuth.sin(),
                polar.cos(),
                polar.sin() * azimuth.cos(),
            );
            writeln!(out, "v {x:.6} {y:.6} {z:.6}")?;
            writeln!(
                out,
                "vt {:.6} {:.6}",
                segment as f32 / SEGMENTS as f32,
                1.0 - ring as f32 / RINGS as f32
            )?;
            writeln!(out, "vn {x:.6} {y:.6} {z:.6}")?;
        }
    }
    let row = SEGMENTS + 1;
    for ring in 0..RINGS {
        for segment in 0..SEGMENTS {
            // OBJ indices count from 1.
            let top = ring * row + segment + 1;
            let bottom = top + row;
            for [a, b, c] in [[top, bottom, top + 1], [top + 1, bottom, bottom + 1]] {
                writeln!(out, "f {a}/{a}/{a} {b}/{b}/{b} {c}/{c}/{c}")?;
            }
        }
    }
    // Whole or not at all, so an interrupted run is not reused.
    lab_scene::files::write_atomic(path, &out)
}
