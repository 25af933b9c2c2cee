//! Time to first frame: the real release step binary, started as a user starts it, timed
//! from just before the spawn to its `first frame done` line (printed when the binary
//! runs with `SHADING_LAB_MARK_FIRST_FRAME`, right after the first frame is finished:
//! `glFinish` headless, the buffer swap in a window). The exit is timed too.

use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use anyhow::{bail, Context, Result};

use crate::stats::Summary;

pub struct StartupResult {
    pub label: String,
    /// Spawn → first frame done, ms.
    pub first_frame: Summary,
    /// Spawn → process exited, ms (headless: includes writing the PNG).
    pub exit: Summary,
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
        let mut command = Command::new(binary);
        command
            .args(&launch.args)
            .env("SHADING_LAB_MARK_FIRST_FRAME", "1");
        for (key, value) in &launch.env {
            command.env(key, value);
        }
        command.stdout(Stdio::null()).stderr(Stdio::piped());
        let start = Instant::now();
        let mut child = command
            .spawn()
            .with_context(|| format!("cannot start {}", binary.display()))?;
        let stderr = child.stderr.take().expect("piped stderr");
        let mut seen = None;
        let mut other = Vec::new();
        for line in BufReader::new(stderr).lines() {
            let line = line?;
            if line == "first frame done" && seen.is_none() {
                seen = Some(start.elapsed());
            } else {
                other.push(line);
            }
        }
        let status = child.wait()?;
        let ended = start.elapsed();
        match seen {
            Some(at) if status.success() => {
                first.push(at.as_secs_f64() * 1000.0);
                exit.push(ended.as_secs_f64() * 1000.0);
            }
            _ => bail!(
                "{} {:?} failed ({status}): {}",
                binary.display(),
                launch.args,
                other.join("\n")
            ),
        }
    }
    Ok(StartupResult {
        label: launch.label.to_string(),
        first_frame: Summary::of(&first),
        exit: Summary::of(&exit),
    })
}

/// An X display for the windowed start: the current one, or an Xvfb started here (its
/// own start-up is not timed). `None` when there is neither.
pub struct Display {
    pub name: String,
    xvfb: Option<Child>,
}

impl Display {
    pub fn find() -> Option<Display> {
        if let Some(name) = std::env::var_os("DISPLAY") {
            return Some(Display {
                name: name.to_string_lossy().into_owned(),
                xvfb: None,
            });
        }
        for number in 120..140 {
            let socket = PathBuf::from(format!("/tmp/.X11-unix/X{number}"));
            if socket.exists() || Path::new(&format!("/tmp/.X{number}-lock")).exists() {
                continue;
            }
            let child = Command::new("Xvfb")
                .arg(format!(":{number}"))
                .args(["-screen", "0", "1280x800x24", "-nolisten", "tcp"])
                .stdout(Stdio::null())
                .stderr(Stdio::null())
                .spawn()
                .ok()?;
            let display = Display {
                name: format!(":{number}"),
                xvfb: Some(child),
            };
            let start = Instant::now();
            while start.elapsed() < Duration::from_secs(10) {
                if socket.exists() {
                    return Some(display);
                }
                std::thread::sleep(Duration::from_millis(50));
            }
            return None;
        }
        None
    }

    pub fn is_xvfb(&self) -> bool {
        self.xvfb.is_some()
    }
}

impl Drop for Display {
    fn drop(&mut self) {
        if let Some(child) = &mut self.xvfb {
            // SIGTERM (not Child::kill's SIGKILL), so Xvfb removes its socket and lock.
            let _ = Command::new("kill").arg(child.id().to_string()).status();
            let _ = child.wait();
        }
    }
}
