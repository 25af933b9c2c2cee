//! An X display for the bench and the window tests: the current one, or an Xvfb started
//! for them; and a child process's output, line by line.

use std::io::{BufRead, BufReader};
use std::process::{Child, Command, Stdio};
use std::sync::mpsc::{channel, Receiver};
use std::time::{Duration, Instant};

/// A display's name (`:N`), and the Xvfb behind it when a test started one.
pub struct Display {
    pub name: String,
    xvfb: Option<Child>,
}

impl Display {
    /// `$DISPLAY`, or a new Xvfb on a free display; `None` when there is neither.
    pub fn find() -> Option<Display> {
        if let Some(name) = std::env::var_os("DISPLAY") {
            let name = name.to_string_lossy().into_owned();
            return Some(Display { name, xvfb: None });
        }
        Display::xvfb()
    }

    /// A new Xvfb of its own, even where there is a `$DISPLAY`: for tests that click
    /// around a screen and read it back, which must not be a person's desktop or another
    /// test's. `None` without Xvfb.
    pub fn xvfb() -> Option<Display> {
        // -displayfd: Xvfb picks a free display itself (clearing stale locks) and writes
        // its number to stdout once it is ready for clients.
        let mut xvfb = Command::new("Xvfb")
            .args(["-displayfd", "1", "-screen", "0", "1280x800x24"])
            .args(["-nolisten", "tcp"])
            .stdout(Stdio::piped())
            .spawn()
            .ok()?;
        let mut line = String::new();
        BufReader::new(xvfb.stdout.take()?)
            .read_line(&mut line)
            .ok()?;
        let number: u32 = line.trim().parse().ok()?;
        let name = format!(":{number}");
        Some(Display {
            name,
            xvfb: Some(xvfb),
        })
    }

    /// Whether it is an Xvfb started here (not the user's display).
    pub fn is_xvfb(&self) -> bool {
        self.xvfb.is_some()
    }

    /// For a test that finds none: CI must have Xvfb, elsewhere the test is skipped.
    pub fn skip_without() {
        assert!(
            std::env::var_os("CI").is_none(),
            "CI must have Xvfb (see .ci/run)"
        );
        eprintln!("skipped: no display and no Xvfb (apt-get install xvfb)");
    }
}

impl Drop for Display {
    /// Ends Xvfb with SIGTERM, so that it removes its socket and lock file.
    fn drop(&mut self) {
        if let Some(xvfb) = &mut self.xvfb {
            let _ = Command::new("kill").arg(xvfb.id().to_string()).status();
            let _ = xvfb.wait();
        }
    }
}

/// A child's output (its piped stderr, say), line by line on a channel, so that waiting
/// for a line can time out.
pub fn lines_of(output: impl std::io::Read + Send + 'static) -> Receiver<String> {
    let (sender, receiver) = channel();
    std::thread::spawn(move || {
        for line in BufReader::new(output).lines().map_while(Result::ok) {
            if sender.send(line).is_err() {
                break;
            }
        }
    });
    receiver
}

/// Waits at most `limit` for a line that `matches`; gives the other lines seen on the
/// way (as the error when it never comes, or the sender ends first).
pub fn wait_for_line(
    lines: &Receiver<String>,
    limit: Duration,
    matches: impl Fn(&str) -> bool,
) -> Result<Vec<String>, Vec<String>> {
    let end = Instant::now() + limit;
    let mut other = Vec::new();
    while let Ok(line) = lines.recv_timeout(end.saturating_duration_since(Instant::now())) {
        if matches(&line) {
            return Ok(other);
        }
        other.push(line);
    }
    Err(other)
}

/// xdotool on `display`: the X server's own input (XTest), as a person's mouse and keys.
/// Panics when it fails.
pub fn xdotool(display: &str, args: &[&str]) {
    let status = Command::new("xdotool")
        .args(args)
        .env("DISPLAY", display)
        .status()
        .expect("xdotool runs");
    assert!(status.success(), "xdotool {args:?} failed");
}
