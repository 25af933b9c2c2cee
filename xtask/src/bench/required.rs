//! Only what the scene requires: the first frame and the peak memory of a step that
//! does not sample the cube map (step 1) against one that does (step 9) and against no
//! cube map at all, of an MTL whose 300 materials share one 2048² texture, and of the
//! lab-like house in the window. With `--before DIR` (release step binaries of an
//! earlier build), each launch also runs those, in turns with the current ones.

use std::path::{Path, PathBuf};

use anyhow::Result;

use super::inputs::Inputs;
use super::startup::start_once;
use super::stats::Summary;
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

struct Launch {
    label: String,
    step: &'static str,
    args: Vec<String>,
    display: Option<String>,
}

/// The launches in turns, `runs` times each; `binary(step)` is the current build's.
pub fn measure(
    binary: impl Fn(&str) -> Result<PathBuf>,
    before: Option<&Path>,
    inputs: &Inputs,
    runs: usize,
    display: Option<&Display>,
) -> Result<Vec<Row>> {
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
        for (step, number) in [("step09_emissive", 9), ("step01_basic", 1)] {
            launches.push(Launch {
                label: format!("step {number} window `--frames 1`, house, 2048² JPEG cube map"),
                step,
                args: ["--frames", "1", "--model", &house, "--envmap", &big]
                    .map(String::from)
                    .to_vec(),
                display: Some(display.name.clone()),
            });
        }
    }
    let mut rows = Vec::new();
    for launch in &launches {
        eprintln!("only what is required: {} …", launch.label);
        let current = binary(launch.step)?;
        let earlier = before.map(|dir| dir.join(launch.step));
        let (mut ours, mut theirs) = (Vec::new(), Vec::new());
        for _ in 0..runs {
            ours.push(run_once(&current, launch)?);
            if let Some(earlier) = &earlier {
                theirs.push(run_once(earlier, launch)?);
            }
        }
        let row = Row {
            label: launch.label.clone(),
            current: sample(&ours),
            before: earlier.map(|_| sample(&theirs)),
        };
        // Each row as it is measured, so a later failure does not lose it.
        eprintln!("{}", super::report::required_row(&row));
        rows.push(row);
    }
    Ok(rows)
}

fn sample(runs: &[(f64, f64)]) -> Sample {
    let first: Vec<f64> = runs.iter().map(|r| r.0).collect();
    let peak: Vec<f64> = runs.iter().map(|r| r.1).collect();
    Sample {
        first_frame: Summary::of(&first),
        peak_mb: Summary::of(&peak),
    }
}

/// One start: its first frame in ms and its peak memory in MB.
fn run_once(binary: &Path, launch: &Launch) -> Result<(f64, f64)> {
    let display = launch.display.iter().map(|d| ("DISPLAY", d.clone()));
    let started = start_once(binary, &launch.args, &display.collect::<Vec<_>>())?;
    Ok((started.first_frame_ms, started.peak_mb))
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
