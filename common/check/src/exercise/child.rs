//! A student's shader renders in a child process with a time cap per view: an endless
//! loop in a shader hangs the GL call itself (on llvmpipe, and on many drivers), so the
//! only safe way to stop it is to kill the process. The child is the same program run
//! again (a step binary with the hidden flag `--check-render FILE DIR`, `handout` with a
//! hidden command), which calls [`serve`]: it says `ready` once the shader is built,
//! then writes one PNG per view into DIR (and its float frame, for the student's linear
//! value at the worst pixel) and a line `view N K` on stdout after each (K: the view's
//! NaN and infinite pixels). Each view has its own cap, a multiple of the
//! step's own shader's time there ([`super::check::References::caps`]): llvmpipe ends
//! a loop after 65535 turns, so an endless loop finishes, slowly, and is stopped as one.

use std::io::{BufRead, BufReader, Read};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus, Stdio};
use std::sync::mpsc;
use std::thread::JoinHandle;
use std::time::Duration;

use anyhow::Result;

use super::worst_pixel;

mod serve;
pub use serve::serve;

/// The longest the child may take to start (the process, the model, the shader's build),
/// and the most any one view may take, before it is killed.
pub const RENDER_CAP: Duration = Duration::from_secs(20);

/// The most memory the child may allocate: far more than any check needs, and far less
/// than a shader that makes the compiler grow without end would take from the machine.
pub const MEMORY_CAP_BYTES: u64 = 3 << 30;

/// The name a timeout gives while the child starts, before any view.
pub const STARTING: &str = "start-up (building the shader and loading the model)";

/// Why a student's shader has no frames.
#[derive(Clone, Debug, PartialEq)]
pub enum Failure {
    /// No such file.
    Missing(PathBuf),
    /// Something is there but it is not a readable file (a folder, a link loop): why.
    NotAFile(PathBuf, String),
    /// It does not compile or link: the driver's messages, each `file:line: …`.
    Compile(String),
    /// A render took longer than its cap: the view it was on, and the step's own time.
    Timeout {
        view: String,
        cap: Duration,
        answer: Duration,
    },
    /// The child failed in another way: what it said.
    Crashed(String),
    /// The check could not write the frames (a full disk or quota): not the shader's
    /// doing; what failed, naming the file.
    Unwritable(String),
}

impl std::fmt::Display for Failure {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        match self {
            Failure::Missing(path) => write!(f, "{}: no such file", path.display()),
            Failure::NotAFile(path, why) => write!(f, "{}: {why}", path.display()),
            Failure::Compile(log) => write!(f, "does not compile:\n{log}"),
            Failure::Timeout { view, cap, answer } => write!(
                f,
                "too slow: a runaway loop? `{view}` took over {:.1} s (the step's own shader: {} ms), so it was stopped",
                cap.as_secs_f64(),
                answer.as_millis()
            ),
            Failure::Crashed(message) => write!(f, "the render failed: {message}"),
            Failure::Unwritable(message) => write!(
                f,
                "the check could not write its frames, so the shader was not judged: {message}"
            ),
        }
    }
}

/// Exit status of a child whose shader does not build.
const EXIT_COMPILE: i32 = 3;
/// Exit status of a child that could not write a frame (a [`lab_scene::files::WriteError`]).
const EXIT_UNWRITABLE: i32 = 4;

/// How to start a child that serves `(shader, dir)`.
pub type Starter<'a> = &'a dyn Fn(&Path, &Path) -> Command;

/// A view as the parent waits for it: its name, its cap and the step's own time there.
#[derive(Clone, Debug)]
pub struct Wait {
    pub name: String,
    pub cap: Duration,
    pub answer: Duration,
}

/// What a child rendered: a frame per view and its NaN and infinite pixels, and the
/// compiler's warnings about the shader (`file:line: warning: …`).
pub struct Frames {
    pub frames: Vec<image::RgbImage>,
    pub non_finite: Vec<usize>,
    /// The float frame of each view, row 0 at the top (empty where it could not be read).
    pub linear: Vec<Vec<[f32; 4]>>,
    pub warnings: Vec<String>,
}

/// Renders `shader` on the step's check views in a child made by `start`, which may
/// take up to `startup` to build the shader; returns one frame per view.
pub fn render(
    start: Starter,
    shader: &Path,
    views: &[Wait],
    startup: Duration,
) -> Result<Frames, Failure> {
    not_a_file(shader)?;
    let dir = scratch_folder().map_err(|e| Failure::Unwritable(format!("{e:#}")))?;
    let result = run_child(&mut start(shader, &dir), &dir, views, startup);
    let _ = std::fs::remove_dir_all(&dir);
    result
}

fn run_child(
    command: &mut Command,
    dir: &Path,
    views: &[Wait],
    startup: Duration,
) -> Result<Frames, Failure> {
    let mut child = spawn(command)?;
    let (lines, errors) = read_output(&mut child);
    let starting = Wait {
        name: STARTING.to_string(),
        cap: startup,
        answer: Duration::ZERO,
    };
    let said = wait_for_views(&mut child, &lines, std::iter::once(&starting).chain(views))?;
    let status = child.wait().map_err(crashed)?;
    let errors = errors.join().unwrap_or_default().trim().to_string();
    check_exit(status, errors)?;
    read_frames(dir, views.len(), said)
}

fn crashed(e: std::io::Error) -> Failure {
    Failure::Crashed(e.to_string())
}

/// Starts the child with its memory capped and its output piped.
fn spawn(command: &mut Command) -> Result<Child, Failure> {
    cap_memory(command);
    // Mesa's disk cache would skip the compiler, and with it the warnings, for a source
    // it has built before.
    command
        .env("MESA_SHADER_CACHE_DISABLE", "true")
        .env("MESA_GLSL_CACHE_DISABLE", "true")
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(crashed)
}

/// Threads that read the child's output: its progress lines, one by one, and the start
/// of what it says on stderr, whole once it ends.
fn read_output(child: &mut Child) -> (mpsc::Receiver<String>, JoinHandle<String>) {
    let (stdout, stderr) = (child.stdout.take(), child.stderr.take());
    let (lines, done) = mpsc::channel();
    std::thread::spawn(move || {
        for line in BufReader::new(stdout.expect("piped")).lines() {
            let Ok(line) = line else { break };
            // Only the child's progress lines: a test harness may print its own.
            let ours = line.starts_with("view ") || line.starts_with("warning ") || line == "ready";
            if ours && lines.send(line).is_err() {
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
    (done, errors)
}

/// What the child's progress lines said: each view's NaN and infinite pixels, and the
/// compiler's warnings.
#[derive(Default)]
struct Said {
    non_finite: Vec<usize>,
    warnings: Vec<String>,
}

/// Waits for each of `waits` in turn, each up to its cap; kills the child and names the
/// view when one takes longer. Stops early when the child ends.
fn wait_for_views<'a>(
    child: &mut Child,
    lines: &mpsc::Receiver<String>,
    waits: impl Iterator<Item = &'a Wait>,
) -> Result<Said, Failure> {
    let mut said = Said::default();
    'views: for wait in waits {
        loop {
            match lines.recv_timeout(wait.cap) {
                Ok(line) => {
                    if let Some(warning) = line.strip_prefix("warning ") {
                        said.warnings.push(warning.to_string());
                        continue;
                    }
                    let count = line.split(' ').nth(2).and_then(|n| n.parse::<usize>().ok());
                    said.non_finite.extend(count);
                    break;
                }
                Err(mpsc::RecvTimeoutError::Timeout) => {
                    let _ = child.kill();
                    let _ = child.wait();
                    return Err(Failure::Timeout {
                        view: wait.name.clone(),
                        cap: wait.cap,
                        answer: wait.answer,
                    });
                }
                Err(mpsc::RecvTimeoutError::Disconnected) => break 'views,
            }
        }
    }
    Ok(said)
}

/// The failure the child's exit status means, with what it said on stderr.
fn check_exit(status: ExitStatus, said: String) -> Result<(), Failure> {
    if status.code() == Some(EXIT_COMPILE) {
        return Err(Failure::Compile(said));
    }
    if status.code() == Some(EXIT_UNWRITABLE) {
        return Err(Failure::Unwritable(said));
    }
    if killed_by_signal(&status) {
        return Err(Failure::Crashed(format!(
            "{status}: the shader compiler or the renderer ran out of its {} GiB of memory, \
             or crashed on this shader (a macro or loop that grows without end does that){}",
            MEMORY_CAP_BYTES >> 30,
            if said.is_empty() {
                String::new()
            } else {
                format!("; it said: {said}")
            }
        )));
    }
    if !status.success() {
        return Err(Failure::Crashed(format!("{status}: {said}")));
    }
    Ok(())
}

/// The frames the child wrote into `dir`, one per view.
fn read_frames(dir: &Path, count: usize, said: Said) -> Result<Frames, Failure> {
    let frames = (0..count)
        .map(|i| {
            let path = dir.join(frame_name(i));
            image::open(&path)
                .map(|i| i.to_rgb8())
                .map_err(|e| Failure::Crashed(format!("{}: {e}", path.display())))
        })
        .collect::<Result<Vec<_>, _>>()?;
    let Said {
        mut non_finite,
        warnings,
    } = said;
    non_finite.resize(count, 0);
    let linear = (0..count)
        .map(|i| worst_pixel::read_linear(&dir.join(worst_pixel::linear_name(i))))
        .collect();
    Ok(Frames {
        frames,
        non_finite,
        linear,
        warnings,
    })
}

/// Whether `path` is a file to read, and if not, why not in words.
fn not_a_file(path: &Path) -> Result<(), Failure> {
    let why = match std::fs::metadata(path) {
        Ok(metadata) if metadata.is_file() => return Ok(()),
        Ok(metadata) if metadata.is_dir() => "is a folder, not a shader file".to_string(),
        Ok(_) => "is not a plain file".to_string(),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            let dangling = std::fs::symlink_metadata(path).is_ok();
            if !dangling {
                return Err(Failure::Missing(path.to_path_buf()));
            }
            "is a link to nothing".to_string()
        }
        Err(e) => format!("cannot be read: {e}"),
    };
    Err(Failure::NotAFile(path.to_path_buf(), why))
}

fn frame_name(index: usize) -> String {
    format!("{index:02}.png")
}

/// A fresh folder for a child's frames: in the system's temporary folder, or when that
/// cannot be used (`TMPDIR` naming a file, say), in another.
fn scratch_folder() -> Result<PathBuf> {
    use std::sync::atomic::{AtomicUsize, Ordering};
    static COUNT: AtomicUsize = AtomicUsize::new(0);
    let n = COUNT.fetch_add(1, Ordering::Relaxed);
    let name = format!("shading-lab-check-{}-{n}", std::process::id());
    let mut tried = Vec::new();
    let fallbacks = [PathBuf::from("/tmp"), PathBuf::from("/var/tmp")];
    for base in std::iter::once(std::env::temp_dir()).chain(fallbacks) {
        let dir = base.join(&name);
        let _ = std::fs::remove_dir_all(&dir);
        // Only inside a folder that exists: a TMPDIR that names none is not made.
        match std::fs::create_dir(&dir) {
            Ok(()) => return Ok(dir),
            Err(e) => tried.push(format!("{}: {e}", base.display())),
        }
    }
    anyhow::bail!(
        "cannot make a scratch folder for the frames (is TMPDIR a folder you can write?): {}",
        tried.join("; ")
    )
}

/// Caps what the child may allocate (`RLIMIT_DATA`), so that a compiler that grows
/// without end fails in the child instead of taking the machine's memory.
#[cfg(unix)]
fn cap_memory(command: &mut Command) {
    use std::os::unix::process::CommandExt;
    let limit = libc::rlimit {
        rlim_cur: MEMORY_CAP_BYTES as libc::rlim_t,
        rlim_max: MEMORY_CAP_BYTES as libc::rlim_t,
    };
    // SAFETY: setrlimit is async-signal-safe, and `limit` is a plain value moved in.
    unsafe {
        command.pre_exec(move || match libc::setrlimit(libc::RLIMIT_DATA, &limit) {
            0 => Ok(()),
            _ => Err(std::io::Error::last_os_error()),
        });
    }
}

#[cfg(not(unix))]
fn cap_memory(_command: &mut Command) {}

#[cfg(unix)]
fn killed_by_signal(status: &std::process::ExitStatus) -> bool {
    std::os::unix::process::ExitStatusExt::signal(status).is_some()
}

#[cfg(not(unix))]
fn killed_by_signal(_status: &std::process::ExitStatus) -> bool {
    false
}
