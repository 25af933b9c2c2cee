//! When the window draws: when something may have changed (input, the panel's own
//! animations, a saved shader, the light's animation), not over and over. An idle
//! window then costs no CPU, and a saved shader is drawn at once instead of after the
//! frame that happened to be in flight.

use std::sync::{Arc, Mutex, MutexGuard};
use std::time::{Duration, Instant};

use winit::event_loop::EventLoopProxy;

/// A shared "draw again at" time, and a way to wake the event loop when it comes sooner.
/// Any thread may ask for a draw: egui's repaint requests and the shader watcher do.
#[derive(Clone)]
pub struct Redraw {
    at: Arc<Mutex<Option<Instant>>>,
    proxy: EventLoopProxy<()>,
}

impl Redraw {
    /// Starts with a draw due at once: the first frame.
    pub fn new(proxy: EventLoopProxy<()>) -> Redraw {
        Redraw {
            at: Arc::new(Mutex::new(Some(Instant::now()))),
            proxy,
        }
    }

    /// Asks for a draw `after` from now (zero: as soon as possible).
    pub fn request(&self, after: Duration) {
        let when = Instant::now() + after;
        let mut at = self.lock();
        if at.is_none_or(|pending| when < pending) {
            *at = Some(when);
            drop(at);
            // Wakes the loop so that it waits for the new time; fails only once it has ended.
            let _ = self.proxy.send_event(());
        }
    }

    /// Wakes the event loop without asking for a draw (for work it does between frames).
    pub fn wake(&self) {
        let _ = self.proxy.send_event(());
    }

    /// Whether a draw is due by `now`; a due request is taken.
    pub fn take_due(&self, now: Instant) -> bool {
        let mut at = self.lock();
        match *at {
            Some(pending) if pending <= now => {
                *at = None;
                true
            }
            _ => false,
        }
    }

    /// When the pending request is due, if there is one.
    pub fn next(&self) -> Option<Instant> {
        *self.lock()
    }

    fn lock(&self) -> MutexGuard<'_, Option<Instant>> {
        // A panic elsewhere cannot leave an Option<Instant> half-written.
        self.at
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner())
    }
}
