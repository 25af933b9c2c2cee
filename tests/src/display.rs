//! What the window tests do with a window: start the student's program on a display, send it
//! keys and clicks, read the screen back. The display itself and a child's output line
//! by line are the bench's too (`xtask::display`), re-exported here.

use std::ffi::OsStr;
use std::process::{Child, Command, Stdio};
use std::sync::mpsc::Receiver;
use std::time::{Duration, Instant};

pub use xtask::display::{lines_of, wait_for_line, xdotool, Display};

/// The student's program, `lab` (an integration test's `env!("CARGO_BIN_EXE_lab_step")`),
/// as step `n` with the command line `args`, a client of `display`: the window a test
/// drives, which starts itself again as a step binary does (the check's render child).
pub fn lab_window<I, S>(lab: &str, n: usize, args: I, display: &Display) -> Command
where
    I: IntoIterator<Item = S>,
    S: AsRef<OsStr>,
{
    let mut command = Command::new(lab);
    command
        .env("SHADING_LAB_TEST_STEP", n.to_string())
        .env("DISPLAY", &display.name)
        .args(args);
    command
}

/// Whether xdotool is installed; a window-input test without it is skipped, except
/// under CI, which must have it (.ci/run installs it).
pub fn has_xdotool() -> bool {
    let found = Command::new("xdotool").arg("version").output().is_ok();
    if !found {
        assert!(
            std::env::var_os("CI").is_none(),
            "CI must have xdotool (see .ci/run)"
        );
        eprintln!("skipped: no xdotool for the mouse and keys (apt-get install xdotool)");
    }
    found
}

/// Gives the keyboard to the window of `child`: under a bare X server (no window
/// manager) nothing else does.
pub fn focus(display: &str, child: &Child) {
    let window = Command::new("xdotool")
        .args(["search", "--sync", "--pid", &child.id().to_string()])
        .env("DISPLAY", display)
        .output()
        .expect("xdotool runs");
    let window = String::from_utf8_lossy(&window.stdout);
    let window = window
        .lines()
        .next()
        .expect("the window is found by its process");
    xdotool(display, &["windowfocus", "--sync", window]);
}

/// Whether `child` exits successfully within `limit` (it is killed otherwise).
pub fn exits_within(child: &mut Child, limit: Duration) -> bool {
    let end = Instant::now() + limit;
    while Instant::now() < end {
        if let Ok(Some(status)) = child.try_wait() {
            return status.success();
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    let _ = child.kill();
    let _ = child.wait();
    false
}

/// The X screen of `display` as an image (the whole window: panel, pop-ups and 3D view),
/// read from the server as a person's screenshot would be; `None` if it cannot be read.
pub fn capture_screen(display: &str) -> Option<image::RgbImage> {
    use x11rb::connection::Connection;
    use x11rb::protocol::xproto::{ConnectionExt, ImageFormat};
    let (connection, screen) = x11rb::connect(Some(display)).ok()?;
    let root = &connection.setup().roots[screen];
    let (width, height) = (root.width_in_pixels, root.height_in_pixels);
    let reply = connection
        .get_image(ImageFormat::Z_PIXMAP, root.root, 0, 0, width, height, !0)
        .ok()?
        .reply()
        .ok()?;
    // A 24-bit screen (Xvfb's here) sends 32 bits a pixel, blue first.
    if reply.depth != 24 || reply.data.len() != width as usize * height as usize * 4 {
        return None;
    }
    let pixels = reply.data.chunks_exact(4).flat_map(|p| [p[2], p[1], p[0]]);
    image::RgbImage::from_raw(width.into(), height.into(), pixels.collect())
}

/// A window child under a display, driven as a student drives it: xdotool's keys and
/// mouse, its stdout and stderr read line by line, screenshots of the whole screen.
pub struct Session {
    pub child: Child,
    pub display: String,
    pub output: Receiver<String>,
    pub errors: Receiver<String>,
    /// What it wrote on stderr before its first frame was done.
    pub before_first_frame: Vec<String>,
    /// Stderr lines read while waiting for frames, not yet asked for.
    kept: std::cell::RefCell<std::collections::VecDeque<String>>,
    /// Where `shot` writes its PNGs.
    pub dir: std::path::PathBuf,
}

impl Session {
    /// Starts `command` (a `lab_window`, its frames marked on stderr) and waits for its
    /// first frame; gives it the keyboard.
    pub fn start(mut command: Command, display: &Display, dir: &std::path::Path) -> Session {
        let mut child = command
            .current_dir(dir)
            .env("SHADING_LAB_MARK_FIRST_FRAME", "1")
            .env("SHADING_LAB_MARK_FRAMES", "1")
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("the window's process starts");
        let errors = lines_of(child.stderr.take().unwrap());
        let output = lines_of(child.stdout.take().unwrap());
        let before_first_frame = match wait_for_line(&errors, Duration::from_secs(90), |l| {
            l == "first frame done"
        }) {
            Ok(lines) => lines,
            Err(lines) => {
                let _ = child.kill();
                panic!("the window drew no first frame: {lines:?}");
            }
        };
        focus(&display.name, &child);
        Session {
            child,
            display: display.name.clone(),
            output,
            errors,
            before_first_frame,
            kept: Default::default(),
            dir: dir.to_path_buf(),
        }
    }

    pub fn xdotool(&self, args: &[&str]) {
        xdotool(&self.display, args);
    }

    /// Moves the mouse there and clicks.
    pub fn click(&self, x: i32, y: i32) {
        self.xdotool(&["mousemove", "--sync", &x.to_string(), &y.to_string()]);
        self.xdotool(&["click", "1"]);
        self.settle();
    }

    pub fn key(&self, key: &str) {
        self.xdotool(&["key", key]);
        self.settle();
    }

    pub fn type_text(&self, text: &str) {
        self.xdotool(&["type", "--delay", "60", text]);
        self.settle();
    }

    /// Waits for the window to draw what the input did: its frames (each marked on
    /// stderr), until it has been idle a while, as a window left alone is. Other stderr
    /// lines are kept for [`Session::error_line`].
    pub fn settle(&self) {
        self.frames_until_idle(false);
    }

    /// `drew`: a frame is not waited for (nothing was asked of the window), only quiet.
    fn frames_until_idle(&self, mut drew: bool) {
        // Input that changes nothing (a move to where the pointer is) draws no frame.
        let first = Instant::now() + Duration::from_secs(5);
        let end = Instant::now() + Duration::from_secs(30);
        loop {
            let now = Instant::now();
            let wait = match drew {
                true => end
                    .saturating_duration_since(now)
                    .min(Duration::from_millis(250)),
                false => first.saturating_duration_since(now),
            };
            match self.errors.recv_timeout(wait) {
                Ok(line) if line == "frame done" => drew = true,
                Ok(line) => self.kept.borrow_mut().push_back(line),
                Err(_) => break,
            }
        }
        // The frame is swapped; give the X server a moment to show it.
        std::thread::sleep(Duration::from_millis(50));
    }

    /// The screen now, also written as `NAME.png` in the folder (to look at).
    pub fn shot(&self, name: &str) -> image::RgbImage {
        self.frames_until_idle(true);
        let image = capture_screen(&self.display).expect("the screen can be read");
        image
            .save(self.dir.join(format!("{name}.png")))
            .expect("the screenshot is written");
        image
    }

    /// Waits for a stdout line that `matches`; the line.
    pub fn output_line(&self, matches: impl Fn(&str) -> bool) -> String {
        next_line(&self.output, "stdout", matches)
    }

    /// Waits for a stderr line that `matches` (frame marks aside); the line.
    pub fn error_line(&self, matches: impl Fn(&str) -> bool) -> String {
        let mut kept = self.kept.borrow_mut();
        if let Some(at) = kept.iter().position(|l| matches(l)) {
            let line = kept.remove(at).unwrap_or_default();
            kept.drain(..at);
            return line;
        }
        kept.clear();
        next_line(&self.errors, "stderr", |l| l != "frame done" && matches(l))
    }

    /// Whether it exits (successfully) within `limit`; killed otherwise.
    pub fn exits_within(&mut self, limit: Duration) -> bool {
        exits_within(&mut self.child, limit)
    }
}

/// The next line that `matches` within a minute (a liveness limit); panics with the
/// lines seen on the way when none comes.
fn next_line(lines: &Receiver<String>, name: &str, matches: impl Fn(&str) -> bool) -> String {
    let end = Instant::now() + Duration::from_secs(60);
    let mut seen = Vec::new();
    while let Ok(line) = lines.recv_timeout(end.saturating_duration_since(Instant::now())) {
        if matches(&line) {
            return line;
        }
        seen.push(line);
    }
    panic!("no such line on the window's {name} within a minute: {seen:?}");
}

impl Drop for Session {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}
