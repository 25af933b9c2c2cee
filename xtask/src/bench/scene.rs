//! A lab-like scene, generated at run time like the other large inputs: a house of six
//! materials (one transparent, the walls textured with a 2048² JPEG), about the lab
//! house's size (≈1.1k triangles), and the same house tessellated finely (≈110k).

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use common::Options;
use lab_render::headless::HeadlessContext;

use super::inputs::Inputs;
use super::startup::{self, Launch, StartupResult};
use super::stats::Summary;
use xtask::display::Display;

/// The two houses: the lab's size and a heavier one.
pub struct Scenes {
    pub small: PathBuf,
    pub large: PathBuf,
}

const MTL: &str = "# Six materials, as the lab's house has: one transparent, one textured.
newmtl ground
Kd 0.35 0.45 0.3
Ks 0.05 0.05 0.05
Ns 5
newmtl walls
Kd 1 1 1
Ks 0.1 0.1 0.1
Ns 10
map_Kd walls.jpg
newmtl roof
Kd 0.55 0.12 0.08
Ks 0.2 0.2 0.2
Ns 20
newmtl door
Kd 0.35 0.2 0.1
Ks 0.1 0.1 0.1
Ns 8
newmtl window
Kd 0.2 0.3 0.5
Ks 0.9 0.9 0.9
Ns 200
d 0.4
newmtl ornament
Kd 0.5 0.35 0.06
Ks 1.0 0.71 0.12
Ns 55
";

/// Writes both houses under `folder` (once: the files depend only on this code).
pub fn prepare(folder: &Path) -> Result<Scenes> {
    let scenes = Scenes {
        small: folder.join("house_small").join("house.obj"),
        large: folder.join("house_large").join("house.obj"),
    };
    for (obj, boxes, sphere) in [(&scenes.small, 4, (16, 8)), (&scenes.large, 32, (160, 80))] {
        let dir = obj.parent().expect("a folder");
        fs::create_dir_all(dir).with_context(|| format!("create {}", dir.display()))?;
        if !dir.join("walls.jpg").is_file() {
            write_wall_texture(&dir.join("walls.jpg"))?;
        }
        fs::write(dir.join("house.mtl"), MTL)?;
        if !obj.is_file() {
            write_house(obj, boxes, sphere)?;
        }
    }
    Ok(scenes)
}

/// Bricks with some noise, 2048², so that it compresses like a photograph.
fn write_wall_texture(path: &Path) -> Result<()> {
    let size = 2048;
    let image = image::RgbImage::from_fn(size, size, |x, y| {
        let row = y / 64;
        let shifted = x + (row % 2) * 64;
        let mortar = y % 64 < 6 || shifted % 128 < 6;
        let noise = ((x.wrapping_mul(7919) ^ y.wrapping_mul(104729)) % 23) as u8;
        if mortar {
            image::Rgb([200 - noise, 195 - noise, 185 - noise])
        } else {
            image::Rgb([150 + noise, 70 + noise / 2, 50 + noise / 3])
        }
    });
    let mut jpeg = Vec::new();
    image::codecs::jpeg::JpegEncoder::new_with_quality(&mut jpeg, 90)
        .encode_image(&image)
        .with_context(|| format!("encode {}", path.display()))?;
    // Whole or not at all: a texture cut short by an interrupted run would be reused.
    lab_scene::files::write_atomic(path, &jpeg)
}

/// The OBJ being written: positions, texture coordinates and normals as it goes.
struct Obj {
    out: Vec<u8>,
    vertices: usize,
}

impl Obj {
    /// A quad from `corner` along `u` and `v`, cut into `n`×`n` quads, facing `u × v`.
    fn quad(&mut self, corner: [f32; 3], u: [f32; 3], v: [f32; 3], n: usize) -> Result<()> {
        let normal = normalize(cross(u, v));
        let first = self.vertices + 1;
        for j in 0..=n {
            for i in 0..=n {
                let (s, t) = (i as f32 / n as f32, j as f32 / n as f32);
                let p: [f32; 3] = std::array::from_fn(|k| corner[k] + s * u[k] + t * v[k]);
                writeln!(self.out, "v {:.5} {:.5} {:.5}", p[0], p[1], p[2])?;
                writeln!(self.out, "vt {s:.5} {t:.5}")?;
                writeln!(
                    self.out,
                    "vn {:.5} {:.5} {:.5}",
                    normal[0], normal[1], normal[2]
                )?;
            }
        }
        self.vertices += (n + 1) * (n + 1);
        for j in 0..n {
            for i in 0..n {
                let a = first + j * (n + 1) + i;
                let (b, c, d) = (a + 1, a + n + 2, a + n + 1);
                writeln!(
                    self.out,
                    "f {a}/{a}/{a} {b}/{b}/{b} {c}/{c}/{c} {d}/{d}/{d}"
                )?;
            }
        }
        Ok(())
    }

    /// An axis-aligned box, each face cut into `n`×`n` quads, facing outwards.
    fn cuboid(&mut self, min: [f32; 3], max: [f32; 3], n: usize) -> Result<()> {
        let [x0, y0, z0] = min;
        let [dx, dy, dz] = [max[0] - x0, max[1] - y0, max[2] - z0];
        let (x, y, z) = ([dx, 0.0, 0.0], [0.0, dy, 0.0], [0.0, 0.0, dz]);
        let neg = |a: [f32; 3]| a.map(|c| -c);
        self.quad([x0, y0, z0 + dz], x, y, n)?; // front (+z)
        self.quad([x0 + dx, y0, z0], neg(x), y, n)?; // back
        self.quad([x0 + dx, y0, z0 + dz], neg(z), y, n)?; // right (+x)
        self.quad([x0, y0, z0], z, y, n)?; // left
        self.quad([x0, y0 + dy, z0 + dz], x, neg(z), n)?; // top
        self.quad([x0, y0, z0], x, z, n) // bottom
    }

    /// A latitude/longitude sphere.
    fn sphere(
        &mut self,
        centre: [f32; 3],
        radius: f32,
        (segments, rings): (usize, usize),
    ) -> Result<()> {
        let first = self.vertices + 1;
        for ring in 0..=rings {
            let polar = std::f32::consts::PI * ring as f32 / rings as f32;
            for segment in 0..=segments {
                let azimuth = std::f32::consts::TAU * segment as f32 / segments as f32;
                let n = [
                    polar.sin() * azimuth.sin(),
                    polar.cos(),
                    polar.sin() * azimuth.cos(),
                ];
                let p: [f32; 3] = std::array::from_fn(|k| centre[k] + radius * n[k]);
                writeln!(self.out, "v {:.5} {:.5} {:.5}", p[0], p[1], p[2])?;
                writeln!(
                    self.out,
                    "vt {:.5} {:.5}",
                    segment as f32 / segments as f32,
                    ring as f32 / rings as f32
                )?;
                writeln!(self.out, "vn {:.5} {:.5} {:.5}", n[0], n[1], n[2])?;
            }
        }
        self.vertices += (rings + 1) * (segments + 1);
        let row = segments + 1;
        for ring in 0..rings {
            for segment in 0..segments {
                let top = first + ring * row + segment;
                let bottom = top + row;
                for [a, b, c] in [[top, bottom, top + 1], [top + 1, bottom, bottom + 1]] {
                    writeln!(self.out, "f {a}/{a}/{a} {b}/{b}/{b} {c}/{c}/{c}")?;
                }
            }
        }
        Ok(())
    }
}

fn cross(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn normalize(a: [f32; 3]) -> [f32; 3] {
    let length = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
    a.map(|c| c / length)
}

/// The house: ground, walls, a roof, a door, a transparent window, a gold ornament.
fn write_house(path: &Path, n: usize, sphere: (usize, usize)) -> Result<()> {
    let mut obj = Obj {
        out: Vec::new(),
        vertices: 0,
    };
    writeln!(
        obj.out,
        "# A lab-like house for the Shading Lab bench\nmtllib house.mtl"
    )?;
    let parts: [(&str, [f32; 3], [f32; 3]); 5] = [
        ("ground", [-12.0, -0.2, -12.0], [12.0, 0.0, 12.0]),
        ("walls", [-5.0, 0.0, -4.0], [5.0, 6.0, 4.0]),
        ("roof", [-5.6, 6.0, -4.6], [5.6, 8.0, 4.6]),
        ("door", [-1.0, 0.0, 4.0], [1.0, 3.2, 4.15]),
        ("window", [2.0, 2.5, 4.0], [4.0, 4.5, 4.3]),
    ];
    for (material, min, max) in parts {
        writeln!(obj.out, "o {material}\nusemtl {material}")?;
        obj.cuboid(min, max, n)?;
    }
    writeln!(obj.out, "o ornament\nusemtl ornament")?;
    obj.sphere([0.0, 9.5, 0.0], 1.5, sphere)?;
    // Whole or not at all, so an interrupted run is not reused.
    lab_scene::files::write_atomic(path, &obj.out)
}

/// What the bench measures on one house.
pub struct SceneResult {
    pub name: String,
    pub triangles: usize,
    /// Headless `--screenshot`: the release build, then the debug build, in turns.
    pub headless: [StartupResult; 2],
    /// The window's first frame (`--frames 1`), the release build, then the debug build
    /// (what `cargo run` opens), in turns; none without a display.
    pub window: Option<[StartupResult; 2]>,
    /// The step 9 frame at 960×640, headless, release: `Lab::render` + `glFinish`, ms.
    pub frame: Summary,
}

/// First frames (headless in both builds, in turns, and in a window) and the frame time
/// of step 9 on each house, with the 2048² JPEG cube map.
pub fn measure(
    binaries: [&Path; 2],
    context: &HeadlessContext,
    inputs: &Inputs,
    runs: usize,
    frames: usize,
    display: Option<&Display>,
) -> Result<Vec<SceneResult>> {
    let scenes = prepare(&inputs.folder)?;
    let mut results = Vec::new();
    for (name, obj) in [("house", &scenes.small), ("heavy house", &scenes.large)] {
        eprintln!("scene: {name} …");
        let scene = vec![
            "--model".to_string(),
            obj.display().to_string(),
            "--envmap".to_string(),
            inputs.cube_map.display().to_string(),
        ];
        let screenshot = inputs.folder.join("scene.png").display().to_string();
        let headless = Launch {
            label: "",
            args: [vec!["--screenshot".to_string(), screenshot], scene.clone()].concat(),
            env: vec![],
        };
        let headless = startup::in_turns(
            [(binaries[0], "release"), (binaries[1], "debug")],
            &headless,
            runs,
        )?;
        let window = match display {
            Some(display) => {
                let launch = Launch {
                    label: "window",
                    args: [vec!["--frames".to_string(), "1".to_string()], scene.clone()].concat(),
                    env: vec![("DISPLAY", display.name.clone())],
                };
                let builds = [(binaries[0], "release"), (binaries[1], "debug")];
                Some(startup::in_turns(builds, &launch, runs)?)
            }
            None => None,
        };
        let options = Options {
            model: Some(obj.clone()),
            envmap: Some(inputs.cube_map.display().to_string()),
            ..Options::with_size(super::frame::WIDTH, super::frame::HEIGHT)
        };
        let (frame, triangles) = super::frame::measure_lab(context, 9, &options, frames)?;
        results.push(SceneResult {
            name: name.to_string(),
            triangles,
            headless,
            window,
            frame,
        });
    }
    Ok(results)
}
