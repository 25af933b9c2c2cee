//! A student's shader renders in a child process with a time cap per view: an endless
//! loop in a shader hangs the GL call itself (on llvmpipe, and on many drivers), so the
//! only safe way to stop it is to kill the process. The child is the same program run
//! again (a step binary with the hidden flag `--check-render FILE DIR`, `handout` with a
//! hidden command), which calls [`serve`]: it writes one PNG per view into DIR and a
//! line `view N` on stdout after each.

use std::io::{BufRead, BufReader, Read};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::mpsc;
use std::time::Duration;

use anyhow::{Context as _, Result};

use super::check::{self, CHECK_SIZE};
use super::views;
use crate::cli::Options;
use crate::files;
use crate::headless::HeadlessContext;
use crate::lab::Lab;
use crate::step::Step;

/// The longest one view may take to render (the first includes starting the process
/// and loading the model) before the child is killed and the check says "timeout".
pub const RENDER_CAP: Duration = Duration::from_secs(20);

/// Why a student's shader has no frames.
#[derive(Clone, Debug, PartialEq)]
pub enum Failure {
    /// No such file.
    Missing(PathBuf),
    /// It does not compile or link: the driver's messages, each `file:line: …`.
    Compile(String),
    /// A render took longer than the cap: the view it was on.
    Timeout { view: String, cap: Duration },
    /// The child failed in another way: what it said.
    Crashed(String),
}

impl std::fmt::Display for Failure {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        match self {
            Failure::Missing(path) => write!(f, "{}: no such file", path.display()),
            Failure::Compile(log) => write!(f, "does not compile:\n{log}"),
            Failure::Timeout { view, cap } => write!(
                f,
                "timeout: view `{view}` took over {} s to render (an endless loop?)",
                cap.as_secs()
            ),
            Failure::Crashed(message) => write!(f, "the render failed: {message}"),
        }
    }
}

/// Exit status of a child whose shader does not build.
const EXIT_COMPILE: i32 = 3;

/// How to start a child that serves `(shader, dir)`.
pub type Starter<'a> = &'a dyn Fn(&Path, &Path) -> Command;

/// Renders `shader` on the step's check views in a child made by `start`; returns one
/// frame per view.
pub fn render(
    start: Starter,
    shader: &Path,
    view_names: &[String],
    cap: Duration,
) -> Result<Vec<image::RgbImage>, Failure> {
    if !shader.is_file() {
        return Err(Failure::Missing(shader.to_path_buf()));
    }
    let dir = scratch_folder().map_err(|e| Failure::Crashed(format!("{e:#}")))?;
    let result = run_child(&mut start(shader, &dir), &dir, view_names, cap);
    let _ = std::fs::remove_dir_all(&dir);
    result
}

fn run_child(
    command: &mut Command,
    dir: &Path,
    view_names: &[String],
    cap: Duration,
) -> Result<Vec<image::RgbImage>, Failure> {
    let crashed = |e: std::io::Error| Failure::Crashed(e.to_string());
    let mut child = command
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(crashed)?;
    let (stdout, stderr) = (child.stdout.take(), child.stderr.take());
    let (lines, done) = mpsc::channel();
    std::thread::spawn(move || {
        for line in BufReader::new(stdout.expect("piped")).lines() {
            let Ok(line) = line else { break };
            // Only the child's progress lines: a test harness may print its own.
            if line.starts_with("view ") && lines.send(line).is_err() {
                break;
            }
        }
    });
    // The first 64 KiB of what the child says (enough for any compile log); the rest is
    // read and dropped, so that a child saying more never blocks on a full pipe.
    let errors = std::thread::spawn(move || {
        let mut pipe = stderr.expect("piped");
        let mut text = Vec::new();
        let _ = (&mut pipe).take(64 * 1024).read_to_end(&mut text);
        let _ = std::io::copy(&mut pipe, &mut std::io::sink());
        String::from_utf8_lossy(&text).into_owned()
    });
    for name in view_names {
        match done.recv_timeout(cap) {
            Ok(_) => {}
            Err(mpsc::RecvTimeoutError::Timeout) => {
                let _ = child.kill();
                let _ = child.wait();
                return Err(Failure::Timeout {
                    view: name.clone(),
                    cap,
                });
            }
            Err(mpsc::RecvTimeoutError::Disconnected) => break,
        }
    }
    let status = child.wait().map_err(crashed)?;
    let said = errors.join().unwrap_or_default().trim().to_string();
    if status.code() == Some(EXIT_COMPILE) {
        return Err(Failure::Compile(said));
    }
    if !status.success() {
        return Err(Failure::Crashed(format!("{status}: {said}")));
    }
    (0..view_names.len())
        .map(|i| {
            let path = dir.join(frame_name(i));
            image::open(&path)
                .map(|i| i.to_rgb8())
                .map_err(|e| Failure::Crashed(format!("{}: {e}", path.display())))
        })
        .collect()
}

fn frame_name(index: usize) -> String {
    format!("{index:02}.png")
}

fn scratch_folder() -> Result<PathBuf> {
    use std::sync::atomic::{AtomicUsize, Ordering};
    static COUNT: AtomicUsize = AtomicUsize::new(0);
    let n = COUNT.fetch_add(1, Ordering::Relaxed);
    let dir = std::env::temp_dir().join(format!("shading-lab-check-{}-{n}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).with_context(|| format!("cannot make {}", dir.display()))?;
    Ok(dir)
}

/// The child's side: renders `shader` with the step's setup on every view into `dir`.
/// Returns the process's exit status.
pub fn serve(step: Step, shader: &Path, dir: &Path) -> i32 {
    let context = match HeadlessContext::new() {
        Ok(context) => context,
        Err(e) => {
            eprintln!("{e:#}");
            return 1;
        }
    };
    let gl = &context.gl;
    let options = Options {
        fragment_shader: Some(shader.to_path_buf()),
        ..Options::with_size(CHECK_SIZE[0], CHECK_SIZE[1])
    };
    let mut lab = match Lab::new(gl, step.clone(), &options) {
        Ok(lab) => lab,
        Err(e) => {
            eprintln!("{e:#}");
            return EXIT_COMPILE;
        }
    };
    let result = (|| -> Result<()> {
        let views = views::list(&step, &lab.defaults())?;
        for (i, view) in views.iter().enumerate() {
            let frame = check::render(gl, &mut lab, std::slice::from_ref(view), &mut [None])?
                .remove(0)
                .remove(0);
            files::save_image(&frame, &dir.join(frame_name(i)))?;
            println!("view {i}");
        }
        Ok(())
    })();
    match result {
        Ok(()) => 0,
        Err(e) => {
            eprintln!("{e:#}");
            1
        }
    }
}
