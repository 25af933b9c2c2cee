//! Only what the scene requires: the first frame and the peak memory of a step that
//! does not sample the cube map (step 1) against one that does (step 9) and against no
//! cube map at all, of an MTL whose 300 materials share one 2048² texture, and of the
//! lab-like house in the window, in the release and the debug build: its first frame,
//! and its first frame drawn with the complete cube map. With `--before DIR` (release
//! step binaries of an earlier build, and its debug ones in `DIR/debug`), each launch
//! also runs those, in turns with the current ones.

use std::path::{Path, PathBuf};

use anyhow::Result;

use super::inputs::Inputs;
use super::startup::{start_once, Started as Run};
use super::stats::{spread_ms, Summary};
use xtask::display::Display;

/// First frame (ms) and the process's peak resident memory (MB), over the runs.
pub struct Sample {
    pub first_frame: Summary,
    pub peak_mb: Summary,
}

pub struct Row {
    pub label: String,
    pub current: Sample,
    /// The same launch of the earlier build's binary, in turns.
    pub before: Option<Sample>,
}

impl Row {
    /// The table's row: first frame and peak memory, and the earlier build's in turns.
    pub fn markdown(&self) -> String {
        let numbers = |s: &Sample| {
            format!(
                "{}, peak {:.0} MB ({:.0}–{:.0})",
                spread_ms(&s.first_frame),
                s.peak_mb.median,
                s.peak_mb.min,
                s.peak_mb.max
            )
        };
        let before = self.before.as_ref().map_or(String::new(), |before| {
            format!(
                "; the earlier build in turns: {}, so {:.2}× sooner and {:.2}× the memory",
                numbers(before),
                before.first_frame.median / self.current.first_frame.median,
                self.current.peak_mb.median / before.peak_mb.median
            )
        });
        format!(
            "| first frame: {} | {}{before} | | | |",
            self.label,
            numbers(&self.current)
        )
    }
}

struct Launch {
    label: String,
    step: &'static str,
    args: Vec<String>,
    display: Option<String>,
    /// The `cargo run` build's binary, not the release one.
    debug: bool,
}

/// The launches in turns, `runs` times each; `binary(step)` is the current build's.
pub fn measure(
    binary: impl Fn(&str) -> Result<PathBuf>,
    before: Option<&Path>,
    inputs: &Inputs,
    runs: usize,
    display: Option<&Display>,
) -> Result<Vec<Row>> {
    let launches = launches(inputs, display)?;
    let mut rows = Vec::new();
    for launch in &launches {
        eprintln!("only what is required: {} …", launch.label);
        let (current, earlier) = match launch.debug {
            true => (
                super::debug_binary(launch.step)?,
                before.map(|dir| dir.join("debug").join(launch.step)),
            ),
            false => (
                binary(launch.step)?,
                before.map(|dir| dir.join(launch.step)),
            ),
        };
        let earlier = earlier.filter(|path| path.is_file());
        let (mut ours, mut theirs) = (Vec::new(), Vec::new());
        for _ in 0..runs {
            ours.push(run_once(&current, launch)?);
            if let Some(earlier) = &earlier {
                theirs.push(run_once(earlier, launch)?);
            }
        }
        let mut row = |label: String, frame: fn(&Run) -> f64| {
            let row = Row {
                label,
                current: sample(&ours, frame),
                before: earlier.as_ref().map(|_| sample(&theirs, frame)),
            };
            // Each row as it is measured, so a later failure does not lose it.
            eprintln!("{}", row.markdown());
            rows.push(row);
        };
        row(launch.label.clone(), |run| run.first_frame_ms);
        if launch.display.is_some() {
            let label = format!("{}, drawn with the complete cube map", launch.label);
            row(label, |run| run.complete_frame_ms);
        }
    }
    // Last: the faces it decodes raise this process's peak memory, which a child's
    // `ru_maxrss` would include (a spawned child starts in the parent's memory).
    mip_levels(&inputs.cube_map, runs)?;
    Ok(rows)
}

/// What is launched: headless screenshots of steps 1 and 9 with and without the cube
/// map and of the atlas models, and, with a display, the house in the window of the
/// release and the debug build.
fn launches(inputs: &Inputs, display: Option<&Display>) -> Result<Vec<Launch>> {
    let atlas = atlas_models(&inputs.folder, &inputs.cube_map)?;
    let house = super::scene::prepare(&inputs.folder)?.small;
    let screenshot = inputs.folder.join("required.png").display().to_string();
    let big = inputs.cube_map.display().to_string();
    let headless = |label: &str, step, extra: &[&str]| Launch {
        label: label.to_string(),
        step,
        args: [&["--screenshot", &screenshot], extra]
            .concat()
            .iter()
            .map(|s| s.to_string())
            .collect(),
        display: None,
        debug: false,
    };
    let (many, one) = (atlas.0.display().to_string(), atlas.1.display().to_string());
    let house = house.display().to_string();
    let mut launches = vec![
        headless(
            "step 1 `--screenshot`, 2048² JPEG cube map",
            "step01_basic",
            &["--envmap", &big],
        ),
        headless(
            "step 1 `--screenshot`, `--envmap None`",
            "step01_basic",
            &["--envmap", "None"],
        ),
        headless(
            "step 9 `--screenshot`, 2048² JPEG cube map",
            "step09_emissive",
            &["--envmap", &big],
        ),
        headless(
            "step 1 `--screenshot`, 300 materials sharing one 2048² JPEG `map_Kd`, one triangle",
            "step01_basic",
            &["--envmap", "None", "--model", &many],
        ),
        headless(
            "step 1 `--screenshot`, the same with one material",
            "step01_basic",
            &["--envmap", "None", "--model", &one],
        ),
    ];
    if let Some(display) = display {
        for (build, debug) in [("", false), (" (debug build)", true)] {
            for (step, number) in [("step09_emissive", 9), ("step01_basic", 1)] {
                launches.push(Launch {
                    label: format!(
                        "step {number} window `--frames 1`{build}, house, 2048² JPEG cube map"
                    ),
                    step,
                    args: ["--frames", "1", "--model", &house, "--envmap", &big]
                        .map(String::from)
                        .to_vec(),
                    display: Some(display.name.clone()),
                    debug,
                });
            }
        }
    }
    Ok(launches)
}

fn sample(runs: &[Run], frame: fn(&Run) -> f64) -> Sample {
    let first: Vec<f64> = runs.iter().map(frame).collect();
    let peak: Vec<f64> = runs.iter().map(|r| r.peak_mb).collect();
    Sample {
        first_frame: Summary::of(&first),
        peak_mb: Summary::of(&peak),
    }
}

/// One start: its first frame, its first complete frame, its peak memory.
fn run_once(binary: &Path, launch: &Launch) -> Result<Run> {
    let display = launch.display.iter().map(|d| ("DISPLAY", d.clone()));
    start_once(binary, &launch.args, &display.collect::<Vec<_>>())
}

/// The MTL of the bad-input report: 300 materials, each with `map_Kd atlas.jpg` (a
/// 2048² JPEG), and one triangle that uses one of them; and the same with one material.
fn atlas_models(folder: &Path, cube_map: &Path) -> Result<(PathBuf, PathBuf)> {
    let dir = folder.join("atlas");
    std::fs::create_dir_all(&dir)?;
    std::fs::copy(cube_map.join("posx.jpg"), dir.join("atlas.jpg"))?;
    let mut paths = Vec::new();
    for (name, materials) in [("many", 300), ("one", 1)] {
        let mut mtl = String::new();
        for index in 0..materials {
            mtl += &format!("newmtl m{index}\nKd 1 1 1\nmap_Kd atlas.jpg\n\n");
        }
        std::fs::write(dir.join(format!("{name}.mtl")), mtl)?;
        let obj = format!(
            "mtllib {name}.mtl\nv -1 -1 0\nv 1 -1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0.5 1\n\
             vn 0 0 1\nusemtl m0\nf 1/1/1 2/2/1 3/3/1\n"
        );
        let path = dir.join(format!("{name}.obj"));
        std::fs::write(&path, obj)?;
        paths.push(path);
    }
    Ok((paths[0].clone(), paths[1].clone()))
}

/// The cube map's mip levels two ways, from the six decoded faces, each ending with
/// `glFinish`: made on the CPU (`kernels`, what the lab does, on one thread here) and
/// uploaded level by level, against level 0 uploaded and `glGenerateMipmap` (the
/// driver's, which on llvmpipe renders them). Printed, `runs` times in turns; ms.
pub fn mip_levels(cube_map: &Path, runs: usize) -> Result<[Summary; 2]> {
    use common::glow::{self, HasContext};
    use lab_render::texture::{self, ColourSpace};

    let context = lab_render::headless::HeadlessContext::new()?;
    let gl = &context.gl;
    let faces = lab_render::texture::read_cube_faces(cube_map)?;
    // SAFETY: the current context with a cube map bound; `image`'s pixels are RGBA8 of
    // the width and height passed with them.
    let upload = |level: i32, image: &image::RgbaImage, face: u32| unsafe {
        gl.tex_image_2d(
            glow::TEXTURE_CUBE_MAP_POSITIVE_X + face,
            level,
            glow::SRGB8_ALPHA8 as i32,
            image.width() as i32,
            image.height() as i32,
            0,
            glow::RGBA,
            glow::UNSIGNED_BYTE,
            glow::PixelUnpackData::Slice(Some(image.as_raw())),
        )
    };
    let timed = |driver: bool| -> Result<f64> {
        let faces = faces.clone();
        let start = std::time::Instant::now();
        // SAFETY: a new texture on the current context, bound before each upload and
        // deleted after its last use.
        unsafe {
            let cube = gl.create_texture().map_err(anyhow::Error::msg)?;
            gl.bind_texture(glow::TEXTURE_CUBE_MAP, Some(cube));
            for (face, image) in faces.into_iter().enumerate() {
                if driver {
                    upload(0, &image, face as u32);
                } else {
                    let levels = texture::with_mip_levels(image, ColourSpace::Srgb);
                    for (level, image) in levels.iter().enumerate() {
                        upload(level as i32, image, face as u32);
                    }
                }
            }
            if driver {
                gl.generate_mipmap(glow::TEXTURE_CUBE_MAP);
            }
            gl.finish();
            let ms = start.elapsed().as_secs_f64() * 1000.0;
            gl.bind_texture(glow::TEXTURE_CUBE_MAP, None);
            gl.delete_texture(cube);
            Ok(ms)
        }
    };
    let (mut cpu, mut driver) = (Vec::new(), Vec::new());
    for _ in 0..runs {
        cpu.push(timed(false)?);
        driver.push(timed(true)?);
    }
    let (cpu, driver) = (Summary::of(&cpu), Summary::of(&driver));
    eprintln!(
        "cube map mip levels and upload from decoded faces: CPU (kernels) {:.1} ms \
         ({:.1}–{:.1}), glGenerateMipmap {:.1} ms ({:.1}–{:.1}), n={runs}",
        cpu.median, cpu.min, cpu.max, driver.median, driver.min, driver.max
    );
    Ok([cpu, driver])
}
