//! `--build`: a cold `cargo build --workspace` (debug, the README's build) in a target
//! folder of its own, then rebuilds after touching one step's `lib.rs`. "Cold" means
//! nothing compiled; the crates' sources are already in ~/.cargo (no download timed).

use std::fs::File;
use std::path::Path;
use std::process::Command;
use std::time::{Instant, SystemTime};

use anyhow::{bail, Context, Result};

pub struct BuildResult {
    pub cold_seconds: f64,
    /// CPU time of the cold build (all rustc processes): the number a busy machine
    /// changes least. On 2 cores the wall time is at least half of it.
    pub cold_cpu_seconds: f64,
    /// `cargo build -p step05_specular` after touching its `src/lib.rs`.
    pub step_rebuild_seconds: f64,
    /// `cargo build --workspace` after the same touch (the tests crate relinks too).
    pub workspace_rebuild_seconds: f64,
}

pub fn measure(workspace: &Path, cargo: &Path) -> Result<BuildResult> {
    let target = workspace.join("target/bench-cold");
    if target.exists() {
        std::fs::remove_dir_all(&target).with_context(|| format!("remove {}", target.display()))?;
    }
    let build = |args: &[&str]| -> Result<f64> {
        let start = Instant::now();
        eprintln!("  cargo build {}", args.join(" "));
        let status = Command::new(cargo)
            .args(["build", "--quiet", "--target-dir"])
            .arg(&target)
            .args(args)
            .current_dir(workspace)
            .status()?;
        if !status.success() {
            bail!("cargo build {args:?} failed");
        }
        Ok(start.elapsed().as_secs_f64())
    };
    let touch = || -> Result<()> {
        let lib = workspace.join("step05_specular/src/lib.rs");
        File::options()
            .append(true)
            .open(&lib)?
            .set_modified(SystemTime::now())?;
        Ok(())
    };
    eprintln!("  cold build of the workspace into {} …", target.display());
    let cpu_before = children_cpu_seconds();
    let cold_seconds = build(&["--workspace"])?;
    let cold_cpu_seconds = children_cpu_seconds() - cpu_before;
    // `-p` alone may unify features differently from `--workspace`: build it once
    // untimed, as a student's first `cargo run -p step05_specular` would.
    build(&["-p", "step05_specular"])?;
    touch()?;
    let step_rebuild_seconds = build(&["-p", "step05_specular"])?;
    touch()?;
    let workspace_rebuild_seconds = build(&["--workspace"])?;
    // Several GB of debug artefacts that nothing else uses.
    let _ = std::fs::remove_dir_all(&target);
    Ok(BuildResult {
        cold_seconds,
        cold_cpu_seconds,
        step_rebuild_seconds,
        workspace_rebuild_seconds,
    })
}

/// User + system time of this process's finished children and their descendants
/// (`cutime` and `cstime` in `/proc/self/stat`, in the kernel's 100 Hz ticks).
fn children_cpu_seconds() -> f64 {
    let stat = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    let after_name = stat.rsplit_once(')').map_or("", |(_, rest)| rest);
    let fields: Vec<&str> = after_name.split_whitespace().collect();
    let ticks = |i: usize| {
        fields
            .get(i)
            .and_then(|f| f.parse::<f64>().ok())
            .unwrap_or(0.0)
    };
    (ticks(13) + ticks(14)) / 100.0
}
