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
use std::process::{Command, Stdio};
use std::sync::mpsc;
use std::sync::Arc;
use std::time::Duration;

use anyhow::Result;

use super::check::{self, CHECK_SIZE};
use super::{pixel, views};
use lab_render::headless::{render_frame, HeadlessContext, TargetFormat};
use lab_render::lab::Lab;
use lab_render::step::Step;
use lab_scene::cli::Options;
use lab_scene::files;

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
/// Exit status of a child that could not write a frame (a [`files::WriteError`]).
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
    let crashed = |e: std::io::Error| Failure::Crashed(e.to_string());
    cap_memory(command);
    // Mesa's disk cache would skip the compiler, and with it the warnings, for a source
    // it has built before.
    let mut child = command
        .env("MESA_SHADER_CACHE_DISABLE", "true")
        .env("MESA_GLSL_CACHE_DISABLE", "true")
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
    let starting = Wait {
        name: STARTING.to_string(),
        cap: startup,
        answer: Duration::ZERO,
    };
    let mut non_finite = Vec::new();
    let mut warnings = Vec::new();
    'views: for wait in std::iter::once(&starting).chain(views) {
        loop {
            match done.recv_timeout(wait.cap) {
                Ok(line) => {
                    if let Some(warning) = line.strip_prefix("warning ") {
                        warnings.push(warning.to_string());
                        continue;
                    }
                    let count = line.split(' ').nth(2).and_then(|n| n.parse::<usize>().ok());
                    non_finite.extend(count);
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
    let status = child.wait().map_err(crashed)?;
    let said = errors.join().unwrap_or_default().trim().to_string();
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
    let frames = (0..views.len())
        .map(|i| {
            let path = dir.join(frame_name(i));
            image::open(&path)
                .map(|i| i.to_rgb8())
                .map_err(|e| Failure::Crashed(format!("{}: {e}", path.display())))
        })
        .collect::<Result<Vec<_>, _>>()?;
    non_finite.resize(views.len(), 0);
    let linear = (0..views.len())
        .map(|i| pixel::read_linear(&dir.join(pixel::linear_name(i))))
        .collect();
    Ok(Frames {
        frames,
        non_finite,
        linear,
        warnings,
    })
}

/// The driver's warnings on compiling the fragment shader at `path` (the lab's build
/// keeps only errors), each `file:line: …`.
fn compiler_warnings(gl: &Arc<glow::Context>, path: &Path) -> Vec<String> {
    use glow::HasContext;
    let Ok(source) = lab_render::shader::read_source(path) else {
        return Vec::new();
    };
    let log = unsafe {
        let Ok(shader) = gl.create_shader(glow::FRAGMENT_SHADER) else {
            return Vec::new();
        };
        gl.shader_source(shader, &source);
        gl.compile_shader(shader);
        let log = gl.get_shader_info_log(shader);
        gl.delete_shader(shader);
        log
    };
    (lab_render::shader::with_file_names(path, &log).lines())
        .filter(|line| line.contains("warning"))
        .map(str::to_string)
        .collect()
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
    // Before the lab builds it: a second build of the same source may come from the
    // driver's cache, with no log.
    for warning in compiler_warnings(gl, shader) {
        println!("warning {warning}");
    }
    let mut lab = match Lab::new(gl, step.clone(), &options) {
        Ok(lab) => lab,
        Err(e) => {
            eprintln!("{e:#}");
            return EXIT_COMPILE;
        }
    };
    // The driver compiles the shader's machine code at its first draw into each kind of
    // target: one pixel of each here, under the start-up's cap, so that a view's cap
    // measures its render and not the compiler on a busy machine.
    for format in [TargetFormat::Srgb8, TargetFormat::Float32] {
        drop(render_frame(gl, &mut lab, 1, 1, format));
    }
    println!("ready");
    let result = (|| -> Result<()> {
        let views = views::list(&step, &lab.defaults())?;
        for (i, view) in views.iter().enumerate() {
            let mut rendered = check::render_keeping_linear(
                gl,
                &mut lab,
                std::slice::from_ref(view),
                &mut [None],
            )?;
            let frame = rendered.frames.remove(0).remove(0);
            files::save_image(&frame, &dir.join(frame_name(i)))?;
            pixel::write_linear(&rendered.linear[0][0], &dir.join(pixel::linear_name(i)))?;
            println!("view {i} {}", rendered.non_finite[0][0]);
        }
        Ok(())
    })();
    match result {
        Ok(()) => 0,
        Err(e) => {
            eprintln!("{e:#}");
            match e.downcast_ref::<files::WriteError>() {
                Some(_) => EXIT_UNWRITABLE,
                None => 1,
            }
        }
    }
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
