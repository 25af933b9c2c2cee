//! What the lab tells a watcher about itself: the phases of a shader reload, the
//! pinned pixel's values shown, the trade panel's reference ready. A step installs no
//! watcher, so in a student's program each `tell_…` does nothing; the tests' and the
//! bench's programs install one (`lab_testkit::watch_from_environment`) that prints
//! the lines they time.

use std::sync::OnceLock;
use std::time::Duration;

/// A watcher of the lab; every method does nothing unless it is overridden.
pub trait Observer: Send + Sync {
    /// A phase of a shader reload: `seen` (the watcher's event), `read`, `preprocessed`
    /// (the macro check), `compiled`, `linked`, `accepted` (what the program samples is
    /// loaded), `built` (the material maps it reads are loaded).
    fn reload_phase(&self, _phase: &str) {}

    /// The panel shows a pinned pixel's values complete: how long its reference took on
    /// its thread and its GPU read.
    fn pixel_shown(&self, _reference: Duration, _gpu: Duration) {}

    /// The trade panel's f64 reference is ready, after `took` on its thread.
    fn trade_reference_ready(&self, _took: Duration) {}
}

static OBSERVER: OnceLock<Box<dyn Observer>> = OnceLock::new();

/// Installs the lab's one watcher, before the lab starts; false (and `observer`
/// dropped) if one already is.
pub fn install(observer: Box<dyn Observer>) -> bool {
    OBSERVER.set(observer).is_ok()
}

fn observer() -> Option<&'static dyn Observer> {
    OBSERVER.get().map(Box::as_ref)
}

/// Tells the watcher, if any, of a reload phase ([`Observer::reload_phase`]).
pub fn tell_reload_phase(phase: &str) {
    if let Some(observer) = observer() {
        observer.reload_phase(phase);
    }
}

/// Tells the watcher, if any, that a pixel's values are shown ([`Observer::pixel_shown`]).
pub fn tell_pixel_shown(reference: Duration, gpu: Duration) {
    if let Some(observer) = observer() {
        observer.pixel_shown(reference, gpu);
    }
}

/// Tells the watcher, if any, that the trade's reference is ready
/// ([`Observer::trade_reference_ready`]).
pub fn tell_trade_reference_ready(took: Duration) {
    if let Some(observer) = observer() {
        observer.trade_reference_ready(took);
    }
}

#[cfg(test)]
mod tests {
    use std::sync::Mutex;

    use super::*;

    #[derive(Default)]
    struct Heard(Mutex<Vec<String>>);

    impl Observer for &'static Heard {
        fn reload_phase(&self, phase: &str) {
            self.0.lock().unwrap().push(format!("phase {phase}"));
        }
        fn pixel_shown(&self, reference: Duration, gpu: Duration) {
            let ms = |d: Duration| d.as_millis();
            let line = format!("pixel {} {}", ms(reference), ms(gpu));
            self.0.lock().unwrap().push(line);
        }
    }

    #[test]
    fn the_installed_watcher_hears_what_is_told_and_a_second_is_refused() {
        let heard: &'static Heard = Box::leak(Box::default());
        assert!(install(Box::new(heard)));
        assert!(!install(Box::new(heard)), "a second watcher is refused");
        tell_reload_phase("compiled");
        tell_pixel_shown(Duration::from_millis(12), Duration::from_millis(3));
        // Not overridden: the default does nothing.
        tell_trade_reference_ready(Duration::from_millis(40));
        let heard = heard.0.lock().unwrap().clone();
        assert_eq!(heard, ["phase compiled", "pixel 12 3"]);
    }
}
