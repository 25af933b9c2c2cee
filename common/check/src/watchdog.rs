//! The time limit of a headless render (`--screenshot`, `--stats`, `--probe`), as
//! `--check` has one: a shader with a runaway loop, or one so large that the driver takes
//! minutes to build it, is stopped with a message. llvmpipe cannot be interrupted inside
//! a GL call, and `--check`'s way (a child process per render) would build the shader
//! twice, so a watchdog thread ends the process instead. It is paused while a file is
//! written, so a stop never leaves a cut file, only the files already whole.

use std::sync::{Arc, Condvar, Mutex, MutexGuard};
use std::time::{Duration, Instant};

/// The limit unless `--time-limit` says otherwise: the check's own start-up cap.
pub const DEFAULT_TIME_LIMIT: Duration = crate::exercise::child::RENDER_CAP;

/// What a frame of `width`×`height` may take under `limit`: `limit` for each million
/// pixels begun, since a draw's time grows with its pixels, so that the largest size
/// renders in a slow (debug, shared) build while a runaway shader at the usual sizes is
/// stopped as soon as the load is.
pub fn draw_limit(limit: Duration, width: u32, height: u32) -> Duration {
    let millions = (u64::from(width) * u64::from(height)).div_ceil(1 << 20);
    limit.saturating_mul(millions.max(1) as u32)
}

/// Watches the parts of one render; dropped, it stops watching.
pub struct Watchdog {
    shared: Option<Arc<Shared>>,
}

struct Shared {
    state: Mutex<State>,
    changed: Condvar,
}

struct State {
    /// What is being done, its limit, and since when; `None` while nothing is watched.
    part: Option<Part>,
    done: bool,
}

#[derive(Clone, Copy)]
struct Part {
    what: &'static str,
    limit: Duration,
    since: Instant,
}

impl Watchdog {
    /// A watchdog that stops any part taking longer than its limit; with `false`, one
    /// that watches nothing (`--time-limit 0`).
    pub fn start(on: bool) -> Watchdog {
        if !on {
            return Watchdog { shared: None };
        }
        let shared = Arc::new(Shared {
            state: Mutex::new(State {
                part: None,
                done: false,
            }),
            changed: Condvar::new(),
        });
        let watched = Arc::clone(&shared);
        let started = std::thread::Builder::new()
            .name("time limit".into())
            .spawn(move || watch(&watched));
        // No thread, no limit: the render itself still runs.
        Watchdog {
            shared: started.is_ok().then_some(shared),
        }
    }

    /// Starts watching `what` ("drawing the frame", named if it is stopped) under `limit`.
    pub fn part(&self, what: &'static str, limit: Duration) {
        self.set(Some(Part {
            what,
            limit,
            since: Instant::now(),
        }));
    }

    /// Stops watching until the next [`Watchdog::part`]: while a file is written.
    pub fn pause(&self) {
        self.set(None);
    }

    fn set(&self, part: Option<Part>) {
        if let Some(shared) = &self.shared {
            // The watchdog holds the lock while it ends the process, so a file is never
            // begun once it has decided to.
            lock(shared).part = part;
            shared.changed.notify_all();
        }
    }
}

impl Drop for Watchdog {
    fn drop(&mut self) {
        if let Some(shared) = &self.shared {
            lock(shared).done = true;
            shared.changed.notify_all();
        }
    }
}

fn lock(shared: &Shared) -> MutexGuard<'_, State> {
    shared.state.lock().unwrap_or_else(|e| e.into_inner())
}

fn watch(shared: &Shared) {
    let mut state = lock(shared);
    loop {
        if state.done {
            return;
        }
        state = match state.part {
            None => shared
                .changed
                .wait(state)
                .unwrap_or_else(|e| e.into_inner()),
            Some(part) => {
                let left = part.limit.saturating_sub(part.since.elapsed());
                if left.is_zero() {
                    stop(part.what, part.limit);
                }
                let waited = shared.changed.wait_timeout(state, left);
                waited.unwrap_or_else(|e| e.into_inner()).0
            }
        };
    }
}

/// Says what was stopped and ends the process at once: the render thread is inside the
/// driver, and running the exit handlers under it could hang.
fn stop(part: &str, limit: Duration) -> ! {
    use std::io::Write as _;
    let _ = writeln!(
        std::io::stderr(),
        "error: {part} took longer than the time limit of {} s, so it was stopped (a \
         runaway loop in the shader, or a shader too large to build quickly?). Files \
         already written are whole; no other file was made. Give --time-limit SECONDS \
         for longer, or --time-limit 0 for no limit",
        limit.as_secs()
    );
    #[cfg(unix)]
    // SAFETY: _exit ends the process without running anything of it; nothing is
    // half-written (see `Watchdog::set`).
    unsafe {
        libc::_exit(1)
    }
    #[cfg(not(unix))]
    std::process::exit(1)
}
