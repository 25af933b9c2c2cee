//! `cargo xtask bench`: measures the lab's performance on this
//! machine and prints a table (and writes it into `docs/performance.md`): time to first
//! frame, frame time per step next to a bare-loop limit, the app's CPU per frame, the
//! window's frame interval, OBJ and cube-map loads, shader reload latency, and with
//! `--build` the build times.
//!
//! Flags (`cargo xtask bench --help`): `--build` (also time a cold build: minutes),
//! `--frames N` (per step, default 300), `--runs N` (start-ups and loads, default 5),
//! `--only a,b` (of the sections in `arguments.rs`), `--no-write` (print only), `--before DIR`
//! (release step binaries of an earlier build, run in turns with the current ones in the
//! `required` rows). Large inputs are generated under `target/bench-inputs/` on first
//! use. `--edit-count` is for counting a shader edit's instructions under callgrind (see
//! `edit_count.rs`).

mod arguments;
mod bare;
mod compile_level;
mod compile_times;
mod edit_count;
mod frame;
mod inputs;
mod loads;
mod phases;
mod previous;
mod probe;
mod reload;
mod report;
mod required;
mod scene;
mod startup;
mod stats;
mod window_frame;
mod window_frame_child;
mod window_reload;

use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{bail, Context, Result};
use lab_render::headless::HeadlessContext;
use xtask::display::Display;

pub use self::arguments::Arguments;
use self::arguments::{Flags, Mode};

/// `cargo xtask bench [FLAGS]`, or one of its child modes.
pub fn main(arguments: Arguments) -> Result<()> {
    match arguments.mode {
        None => run(&arguments.flags),
        Some(Mode::EditCount { piece }) => edit_count::run(piece.as_deref().unwrap_or_default()),
        Some(Mode::LoadObj { path }) => loads::child_load_obj(&path, loads::ObjLoader::Current),
        Some(Mode::LoadObjTobj { path }) => {
            loads::child_load_obj(&path, loads::ObjLoader::Previous)
        }
        Some(Mode::CompileLevelChild { folder }) => compile_level::child(&folder),
        Some(Mode::WindowFrameChild(arguments)) => window_frame_child::child(arguments),
    }
}

/// This program again, as one of the bench's child processes (`xtask bench FLAG …`).
fn child_process() -> Result<Command> {
    let mut command = Command::new(std::env::current_exe()?);
    command.arg("bench");
    Ok(command)
}

fn workspace_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("xtask/ sits in the workspace")
        .to_path_buf()
}

fn cargo() -> PathBuf {
    std::env::var_os("CARGO")
        .map(PathBuf::from)
        .unwrap_or_else(|| "cargo".into())
}

/// The step binary beside this one, brought up to date by cargo (a no-op when it is).
fn release_binary(name: &str) -> Result<PathBuf> {
    built_binary(name, name, true)
}

/// The step binary as `cargo run -p NAME` builds it (the dev profile), in the same
/// target folder.
fn debug_binary(name: &str) -> Result<PathBuf> {
    built_binary(name, name, false)
}

/// The step that the rows timing a reload's phases or the pixel's values run, set on
/// [`watched_binary`], which runs it as the step's own binary does.
const WATCHED_STEP: (&str, &str) = ("SHADING_LAB_BENCH_STEP", "9");

/// This package's `bench_step` (src/bin/bench_step.rs), in the release build beside
/// this one or the dev build: a step binary that also prints the marks
/// `SHADING_LAB_MARK_RELOAD` and `SHADING_LAB_MARK_PROBE` ask for, which a student's
/// step binary does not carry.
fn watched_binary(release: bool) -> Result<PathBuf> {
    built_binary("xtask", "bench_step", release)
}

/// The binary `bin` of `package`, brought up to date by cargo.
fn built_binary(package: &str, bin: &str, release: bool) -> Result<PathBuf> {
    let exe = std::env::current_exe()?;
    let (Some(bin_dir), Some(target_dir)) = (exe.parent(), exe.parent().and_then(Path::parent))
    else {
        bail!("cannot tell the target folder from {}", exe.display());
    };
    let profile = if release {
        "--release"
    } else {
        "--profile=dev"
    };
    let status = Command::new(cargo())
        .args(["build", "--quiet", profile, "-p", package, "--bin", bin])
        .arg("--target-dir")
        .arg(target_dir)
        .current_dir(workspace_dir())
        .status();
    let folder = if release {
        bin_dir.to_path_buf()
    } else {
        target_dir.join("debug")
    };
    let binary = folder.join(bin);
    if !status.is_ok_and(|s| s.success()) || !binary.is_file() {
        bail!(
            "cannot build {}: run `cargo build --release --workspace` first",
            binary.display()
        );
    }
    Ok(binary)
}

fn run(flags: &Flags) -> Result<()> {
    let results = measure(flags)?;
    let table = results.markdown();
    println!("{table}");
    if flags.write {
        let doc = workspace_dir().join("docs/performance.md");
        report::write_into(&doc, &table)?;
        eprintln!("wrote {}", doc.display());
    }
    Ok(())
}

/// Every section the flags ask for, in order.
fn measure(flags: &Flags) -> Result<report::Results> {
    let exe = std::env::current_exe()?;
    let target_dir = exe
        .parent()
        .and_then(Path::parent)
        .context("target folder")?
        .to_path_buf();
    eprintln!(
        "generating inputs (first run only) under {} …",
        target_dir.join("bench-inputs").display()
    );
    let inputs = inputs::prepare(&target_dir)?;
    // First, in a process with no GL context yet, so that loading the driver is counted.
    let phases = if flags.wants("phases") {
        eprintln!("start-up phases …");
        phases::measure(&inputs.cube_map)?
    } else {
        Vec::new()
    };
    let reference = reference_task(&inputs.cube_map)?;
    let context = HeadlessContext::new()?;
    let mut results = report::Results {
        renderer: context.renderer(),
        machine: machine(),
        phases,
        ..Default::default()
    };

    // An X display for the windowed runs: the current one, or an Xvfb started for them.
    let windowed = [
        "startup",
        "reload",
        "scene",
        "window-frame",
        "required",
        "probe",
    ];
    let display = (windowed.iter())
        .any(|section| flags.wants(section))
        .then(xtask::display::Display::find)
        .flatten();
    measure_start_ups(flags, &inputs, &context, display.as_ref(), &mut results)?;
    measure_loads_and_frames(flags, &inputs, &context, &mut results)?;
    if flags.wants("reload") {
        let edits = (flags.runs * 4).max(4);
        measure_reloads(edits, &inputs, &context, display.as_ref(), &mut results)?;
    }
    if flags.wants("probe") {
        match &display {
            Some(display) => results.probe = probe::measure_all(display, &inputs, flags.runs)?,
            None => eprintln!("no display and no Xvfb: the pixel values are skipped"),
        }
    }
    drop(context);
    if flags.wants("compile-level") {
        eprintln!("shader reload and frame time with each driver setting …");
        results.compile_level = Some(compile_level::measure(&inputs.folder)?);
    }
    if flags.build {
        results.build = Some(compile_times::measure(&workspace_dir(), &cargo())?);
    }

    // Other processes' load changes every number here: say how it moved.
    results.machine += &format!(", {} at the end; {reference}", load_average());
    Ok(results)
}

/// The sections that start the step's binary: startup, debug, scene, window-frame and
/// required.
fn measure_start_ups(
    flags: &Flags,
    inputs: &inputs::Inputs,
    context: &HeadlessContext,
    display: Option<&Display>,
    results: &mut report::Results,
) -> Result<()> {
    if flags.wants("startup") {
        let binary = release_binary("step09_emissive")?;
        results.startups = startup::measure_all(&binary, inputs, flags.runs, display)?;
    }
    if flags.wants("debug") {
        eprintln!("start-up of the debug build, in turns with the release build …");
        let (debug, release) = (
            debug_binary("step09_emissive")?,
            release_binary("step09_emissive")?,
        );
        results.debug_build = Some(startup::measure_debug_build(
            &debug, &release, inputs, flags.runs,
        )?);
    }
    if flags.wants("scene") {
        let (release, debug) = (
            release_binary("step09_emissive")?,
            debug_binary("step09_emissive")?,
        );
        let binaries = [release.as_path(), debug.as_path()];
        results.scenes =
            scene::measure(binaries, context, inputs, flags.runs, flags.frames, display)?;
    }
    if flags.wants("window-frame") {
        match display {
            Some(display) => {
                let repeats = ((flags.runs / 2).max(2), (flags.frames / 2).max(20));
                results.window_frames = window_frame::measure_all(display, inputs, repeats)?
            }
            None => eprintln!("no display and no Xvfb: the window's frame interval is skipped"),
        }
    }
    if flags.wants("required") {
        let before = flags.before.as_deref();
        results.required = required::measure(release_binary, before, inputs, flags.runs, display)?;
    }
    Ok(())
}

/// The headless sections: cubemap, frame and obj.
fn measure_loads_and_frames(
    flags: &Flags,
    inputs: &inputs::Inputs,
    context: &HeadlessContext,
    results: &mut report::Results,
) -> Result<()> {
    if flags.wants("cubemap") {
        eprintln!("cube map load …");
        let cube_map = loads::measure_cube_map(context, &inputs.cube_map, flags.runs)?;
        results.cube_map = Some(cube_map);
    }
    if flags.wants("frame") {
        for n in 1..=9 {
            eprintln!("frames: step {n} …");
            results
                .frames
                .push(frame::measure_step(context, n, flags.frames)?);
        }
    }
    if flags.wants("obj") {
        eprintln!("OBJ loads …");
        (results.objs, results.previous_objs) = measure_obj_loads(inputs, flags.runs)?;
    }
    Ok(())
}

/// The shader ball and the generated sphere, with the lab's loader and the previous one.
fn measure_obj_loads(
    inputs: &inputs::Inputs,
    runs: usize,
) -> Result<(Vec<loads::ObjResult>, Vec<loads::ObjResult>)> {
    let ball = lab_scene::assets::default_model_path();
    let files = [
        ("shader ball", &ball),
        ("generated sphere", &inputs.sphere_obj),
    ];
    let (mut current, mut previous) = (Vec::new(), Vec::new());
    for loader in [loads::ObjLoader::Current, loads::ObjLoader::Previous] {
        for (name, path) in files {
            let result = loads::measure_obj(name, path, runs, loader)?;
            if path == &inputs.sphere_obj && result.triangles != inputs.sphere_triangles {
                bail!(
                    "the sphere loaded {} triangles, not {}",
                    result.triangles,
                    inputs.sphere_triangles
                );
            }
            match loader {
                loads::ObjLoader::Current => current.push(result),
                loads::ObjLoader::Previous => previous.push(result),
            }
        }
    }
    Ok((current, previous))
}

/// The shader edit headless, then in the window on the ball and on the heavy house, in
/// the release and the debug build; `edits` of each kind.
fn measure_reloads(
    edits: usize,
    inputs: &inputs::Inputs,
    context: &HeadlessContext,
    display: Option<&Display>,
    results: &mut report::Results,
) -> Result<()> {
    eprintln!("shader reload …");
    results.reload = Some(reload::measure(context, &inputs.folder, edits)?);
    let Some(display) = display else {
        eprintln!("no display and no Xvfb: the window's reload is skipped");
        return Ok(());
    };
    eprintln!("shader reload in a window on display {} …", display.name);
    let builds = [
        (watched_binary(true)?, "release build"),
        (watched_binary(false)?, "debug build (`cargo run`)"),
    ];
    let scenes = scene::prepare(&inputs.folder)?;
    let heavy = [
        "--model".to_string(),
        scenes.large.display().to_string(),
        "--envmap".to_string(),
        inputs.cube_map.display().to_string(),
    ];
    for view in [("shader ball", &[][..]), ("heavy house", &heavy[..])] {
        for (binary, build) in &builds {
            let binary = (binary.as_path(), *build);
            let result = window_reload::measure(binary, display, view, edits)?;
            results.window_reload.push(result);
        }
    }
    Ok(())
}

/// CPU model, core count and load, so a reader can judge the numbers.
fn machine() -> String {
    let cpuinfo = std::fs::read_to_string("/proc/cpuinfo").unwrap_or_default();
    let model = cpuinfo
        .lines()
        .find_map(|l| {
            l.strip_prefix("model name")?
                .split(':')
                .nth(1)
                .map(str::trim)
        })
        .unwrap_or("unknown CPU");
    let cores = std::thread::available_parallelism().map_or(0, |n| n.get());
    let load = load_average();
    format!("{model}, {cores} cores, load average {load} at the start")
}

/// A fixed piece of CPU work, timed, so that tables from different days (a shared machine
/// runs up to twice as fast on one day as on another) can be set side by side.
fn reference_task(cube_map: &Path) -> Result<String> {
    let face = std::fs::read(cube_map.join("posx.jpg"))?;
    let mut times = Vec::new();
    for _ in 0..5 {
        let start = std::time::Instant::now();
        image::load_from_memory(&face)?;
        times.push(start.elapsed().as_secs_f64() * 1000.0);
    }
    let median = stats::Summary::of(&times).median;
    Ok(format!(
        "reference task (decoding one 2048² JPEG face on one thread, median of 5): {median:.1} ms"
    ))
}

/// The 1, 5 and 15 minute load averages.
fn load_average() -> String {
    let load = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    load.split_whitespace()
        .take(3)
        .collect::<Vec<_>>()
        .join(" ")
}
