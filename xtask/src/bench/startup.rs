//! Time to first frame: the real release step binary, started as a user starts it, timed
//! from just before the spawn to its `first frame done` line (printed when the binary
//! runs with `SHADING_LAB_MARK_FIRST_FRAME`, right after the first frame is finished:
//! `glFinish` headless, the buffer swap in a window). The exit is timed too.

use std::io::{BufRead, BufReader};
use std::os::unix::process::ExitStatusExt;
use std::path::Path;
use std::process::{Command, ExitStatus, Stdio};
use std::time::Instant;

use anyhow::{bail, Context, Result};

use super::inputs::Inputs;
use super::stats::Summary;
use xtask::display::Display;

pub struct StartupResult {
    pub label: String,
    /// Spawn → first frame done, ms.
    pub first_frame: Summary,
    /// Spawn → process exited, ms (headless: includes writing the PNG).
    pub exit: Summary,
}

/// The start-ups the bench times: headless with the big cube map (Mesa's shader cache
/// on and off) and with the small bundled one, and the same in a window when there is
/// a display (or Xvfb).
pub fn measure_all(
    binary: &Path,
    inputs: &Inputs,
    runs: usize,
    display: Option<&Display>,
) -> Result<Vec<StartupResult>> {
    let screenshot = inputs.folder.join("first-frame.png").display().to_string();
    let sky = lab_scene::assets::environment_folder("Sky");
    let big = inputs.cube_map.as_path();
    let envmap = |folder: &Path| vec!["--envmap".to_string(), folder.display().to_string()];
    let headless = |label, folder: &Path, env| Launch {
        label,
        args: [
            vec!["--screenshot".to_string(), screenshot.clone()],
            envmap(folder),
        ]
        .concat(),
        env,
    };
    let cache_off = vec![("MESA_SHADER_CACHE_DISABLE", "true".to_string())];
    let mut launches = vec![
        headless("headless `--screenshot`, 2048² JPEG cube map", big, vec![]),
        headless(
            "headless, 2048² JPEG cube map, Mesa shader cache off",
            big,
            cache_off,
        ),
        headless("headless, bundled 256² Sky cube map", &sky, vec![]),
    ];
    match display {
        Some(display) => {
            let window = |label, folder: &Path| Launch {
                label,
                args: [
                    vec!["--frames".to_string(), "1".to_string()],
                    envmap(folder),
                ]
                .concat(),
                env: vec![("DISPLAY", display.name.clone())],
            };
            launches.push(window("window `--frames 1`, 2048² JPEG cube map", big));
            launches.push(window(
                "window `--frames 1`, bundled 256² Sky cube map",
                &sky,
            ));
            let xvfb = if display.is_xvfb() {
                " (an Xvfb started for it)"
            } else {
                ""
            };
            eprintln!("windowed start-up on display {}{xvfb}", display.name);
        }
        None => eprintln!("no display and no Xvfb: the windowed start-up is skipped"),
    }
    let mut results = Vec::new();
    for launch in &launches {
        eprintln!("start-up: {} …", launch.label);
        results.push(measure(binary, launch, runs)?);
    }
    Ok(results)
}

/// One way to start the binary: its arguments and environment.
pub struct Launch<'a> {
    pub label: &'a str,
    pub args: Vec<String>,
    pub env: Vec<(&'a str, String)>,
}

pub fn measure(binary: &Path, launch: &Launch, runs: usize) -> Result<StartupResult> {
    let mut first = Vec::new();
    let mut exit = Vec::new();
    for _ in 0..runs {
        let started = start_once(binary, &launch.args, &launch.env)?;
        first.push(started.first_frame_ms);
        exit.push(started.exit_ms);
    }
    Ok(StartupResult {
        label: launch.label.to_string(),
        first_frame: Summary::of(&first),
        exit: Summary::of(&exit),
    })
}

/// One start of a step binary, as a user starts it.
pub struct Started {
    /// Spawn → `first frame done`.
    pub first_frame_ms: f64,
    /// Spawn → `complete frame done`: the first frame drawn with the complete cube map.
    /// A binary that prints no such line waited for it before its first frame.
    pub complete_frame_ms: f64,
    /// Spawn → exit.
    pub exit_ms: f64,
    /// The process's peak resident memory, from the kernel's own account of it
    /// (`wait4`'s `ru_maxrss`).
    pub peak_mb: f64,
}

pub fn start_once(binary: &Path, args: &[String], env: &[(&str, String)]) -> Result<Started> {
    let mut command = Command::new(binary);
    command
        .args(args)
        .env("SHADING_LAB_MARK_FIRST_FRAME", "1")
        .envs(env.iter().map(|(k, v)| (k, v)))
        .stdout(Stdio::null())
        .stderr(Stdio::piped());
    let start = Instant::now();
    let mut child = command
        .spawn()
        .with_context(|| format!("cannot start {}", binary.display()))?;
    let stderr = child.stderr.take().expect("piped stderr");
    let (mut seen, mut complete) = (None, None);
    let mut other = Vec::new();
    for line in BufReader::new(stderr).lines() {
        let line = line?;
        if line == "first frame done" && seen.is_none() {
            seen = Some(start.elapsed());
        } else if line == "complete frame done" && complete.is_none() {
            complete = Some(start.elapsed());
        } else {
            other.push(line);
        }
    }
    let (status, peak_kb) = wait_with_peak(child.id())?;
    let ended = start.elapsed();
    match seen {
        Some(at) if status.success() => Ok(Started {
            first_frame_ms: at.as_secs_f64() * 1000.0,
            complete_frame_ms: complete.unwrap_or(at).as_secs_f64() * 1000.0,
            exit_ms: ended.as_secs_f64() * 1000.0,
            peak_mb: peak_kb as f64 / 1024.0,
        }),
        _ => bail!(
            "{} {args:?} failed ({status}): {}",
            binary.display(),
            other.join("\n")
        ),
    }
}

/// Waits for the child and gives its status and peak resident memory in KiB.
fn wait_with_peak(pid: u32) -> Result<(ExitStatus, i64)> {
    let mut status = 0;
    // SAFETY: an all-zero rusage is a valid value for wait4 to fill in.
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    // SAFETY: the pid is our own child, not yet waited for; both pointers are valid.
    let waited = unsafe { libc::wait4(pid as i32, &mut status, 0, &mut usage) };
    if waited != pid as i32 {
        bail!("wait4 failed: {}", std::io::Error::last_os_error());
    }
    Ok((ExitStatus::from_raw(status), usage.ru_maxrss))
}

/// The README's `cargo run` (a debug build) against the release build, in turns: the
/// first frame of `--screenshot` with the 2048² JPEG cube map and the 500k-triangle OBJ.
pub fn measure_debug_build(
    debug: &Path,
    release: &Path,
    inputs: &Inputs,
    runs: usize,
) -> Result<[StartupResult; 2]> {
    let launch = Launch {
        label: "",
        args: vec![
            "--screenshot".to_string(),
            inputs.folder.join("first-frame.png").display().to_string(),
            "--envmap".to_string(),
            inputs.cube_map.display().to_string(),
            "--model".to_string(),
            inputs.sphere_obj.display().to_string(),
        ],
        env: vec![],
    };
    in_turns(
        [
            (debug, "debug build (`cargo run`)"),
            (release, "release build"),
        ],
        &launch,
        runs,
    )
}

/// The same launch of each binary, taking turns run by run, so that the machine's
/// changing speed moves them alike.
pub fn in_turns(
    binaries: [(&Path, &str); 2],
    launch: &Launch,
    runs: usize,
) -> Result<[StartupResult; 2]> {
    let (mut first, mut exit) = ([Vec::new(), Vec::new()], [Vec::new(), Vec::new()]);
    for _ in 0..runs {
        for (i, (binary, _)) in binaries.iter().enumerate() {
            let one = measure(binary, launch, 1)?;
            first[i].push(one.first_frame.median);
            exit[i].push(one.exit.median);
        }
    }
    Ok([0, 1].map(|i| StartupResult {
        label: binaries[i].1.to_string(),
        first_frame: Summary::of(&first[i]),
        exit: Summary::of(&exit[i]),
    }))
}
