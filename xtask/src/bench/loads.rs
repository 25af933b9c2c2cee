//! Load times: OBJ files (in a child process each, so its peak memory is the load's
//! alone) and a cube map of generated 2048² JPEG faces.

use std::path::Path;
use std::time::Instant;

use anyhow::{bail, Context, Result};
use common::glow::HasContext;
use lab_render::headless::HeadlessContext;
use lab_render::texture;

use super::stats::{status_kb, Summary};

/// Which loader a child runs: `load_obj`, or the previous one (tobj alone, in
/// `previous`).
#[derive(Clone, Copy, PartialEq)]
pub enum ObjLoader {
    Current,
    Previous,
}

/// The child's side: `bench --load-obj PATH` (or `--load-obj-tobj PATH`) loads the file
/// and prints one line of `key=value` numbers for the parent.
pub fn child_load_obj(path: &Path, loader: ObjLoader) -> Result<()> {
    // Triangles, vertices and the bytes of vertex and index data.
    let load = |path: &Path| -> Result<(usize, usize, usize)> {
        match loader {
            ObjLoader::Current => {
                let data = lab_scene::obj::load_obj(path)?;
                let bytes = std::mem::size_of_val(data.vertices.as_slice())
                    + std::mem::size_of_val(data.indices.as_slice());
                Ok((data.triangle_count(), data.vertices.len(), bytes))
            }
            ObjLoader::Previous => super::previous::load_obj(path),
        }
    };
    // A tiny model first, so the loader's code is paged in and only its data is counted.
    let warm_up = std::env::temp_dir().join(format!("bench-warm-up-{}", std::process::id()));
    std::fs::create_dir_all(&warm_up)?;
    std::fs::write(warm_up.join("tiny.mtl"), "newmtl m\nKd 1 1 1\n")?;
    let tiny = "mtllib tiny.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\nusemtl m\nf 1/1/1 2/1/1 3/1/1\nf 1 2 3\n";
    std::fs::write(warm_up.join("tiny.obj"), tiny)?;
    load(&warm_up.join("tiny.obj"))?;
    std::fs::remove_dir_all(&warm_up)?;

    let resident_before = status_kb("VmRSS").unwrap_or(0);
    let start = Instant::now();
    let (triangles, vertices, data_bytes) = load(path)?;
    let seconds = start.elapsed().as_secs_f64();
    let peak = status_kb("VmHWM").unwrap_or(0);
    println!(
        "seconds={seconds} triangles={triangles} vertices={vertices} data_bytes={data_bytes} rss_before_kb={resident_before} peak_kb={peak}",
    );
    Ok(())
}

pub struct ObjResult {
    pub name: String,
    pub file_bytes: u64,
    pub triangles: usize,
    pub vertices: usize,
    pub seconds: Summary,
    /// Final vertex + index bytes.
    pub data_bytes: u64,
    /// Peak resident memory of the child, and what it had before the load.
    pub peak_bytes: u64,
    pub before_bytes: u64,
}

impl ObjResult {
    pub fn triangles_per_second(&self) -> f64 {
        self.triangles as f64 / self.seconds.median
    }

    /// The load's peak (over the process's own start-up memory) per final data byte.
    pub fn peak_ratio(&self) -> f64 {
        self.peak_bytes.saturating_sub(self.before_bytes) as f64 / self.data_bytes as f64
    }
}

pub fn measure_obj(name: &str, path: &Path, runs: usize, loader: ObjLoader) -> Result<ObjResult> {
    let flag = match loader {
        ObjLoader::Current => "--load-obj",
        ObjLoader::Previous => "--load-obj-tobj",
    };
    let mut times = Vec::new();
    let mut last = Vec::new();
    for _ in 0..runs {
        let output = super::child_process()?.arg(flag).arg(path).output()?;
        if !output.status.success() {
            bail!(
                "loading {} failed: {}",
                path.display(),
                String::from_utf8_lossy(&output.stderr)
            );
        }
        let text = String::from_utf8_lossy(&output.stdout).into_owned();
        let field = |key: &str| -> Result<f64> {
            let prefix = format!("{key}=");
            let value = text
                .split_whitespace()
                .find_map(|w| w.strip_prefix(&prefix));
            value
                .and_then(|v| v.parse().ok())
                .with_context(|| format!("no {key} in `{text}`"))
        };
        times.push(field("seconds")?);
        last = [
            "triangles",
            "vertices",
            "data_bytes",
            "rss_before_kb",
            "peak_kb",
        ]
        .iter()
        .map(|k| field(k))
        .collect::<Result<Vec<f64>>>()?;
    }
    Ok(ObjResult {
        name: name.to_string(),
        file_bytes: std::fs::metadata(path)?.len(),
        triangles: last[0] as usize,
        vertices: last[1] as usize,
        seconds: Summary::of(&times),
        data_bytes: last[2] as u64,
        before_bytes: last[3] as u64 * 1024,
        peak_bytes: last[4] as u64 * 1024,
    })
}

pub struct CubeMapResult {
    /// Decoding the six faces to RGBA8, ms.
    pub decode: Summary,
    /// Decoding, upload and mipmaps: `texture::load_cube_map`, ms.
    pub load: Summary,
    /// The same with the previous loader, ms.
    pub previous: Summary,
}

pub fn measure_cube_map(
    context: &HeadlessContext,
    folder: &Path,
    runs: usize,
) -> Result<CubeMapResult> {
    let gl = &context.gl;
    let (mut decode, mut load, mut previous) = (Vec::new(), Vec::new(), Vec::new());
    for _ in 0..runs {
        let start = Instant::now();
        let cube_map = super::previous::load_cube_map(gl, folder)?;
        // SAFETY: waits for GL to finish; no object is named.
        unsafe { gl.finish() };
        previous.push(start.elapsed().as_secs_f64() * 1000.0);
        drop(cube_map);
        let start = Instant::now();
        let faces = lab_render::texture::read_cube_faces(folder)?;
        decode.push(start.elapsed().as_secs_f64() * 1000.0);
        drop(faces);
        let start = Instant::now();
        let cube_map = texture::load_cube_map(gl, folder)?;
        // SAFETY: waits for GL to finish; no object is named.
        unsafe { gl.finish() };
        load.push(start.elapsed().as_secs_f64() * 1000.0);
        drop(cube_map);
    }
    Ok(CubeMapResult {
        decode: Summary::of(&decode),
        load: Summary::of(&load),
        previous: Summary::of(&previous),
    })
}
