//! With `SHADING_LAB_MARK_RELOAD` set, a line on stderr at each phase of a reload, so
//! that the bench can say where a student's save goes: `reload phase NAME MICROS`, the
//! time since the Unix epoch in µs (the clock a parent process can read too). The
//! phases: `seen` (the watcher's event), `read`, `preprocessed` (the macro check),
//! `compiled`, `linked`, `accepted` (what the program samples is loaded), `built` (the
//! material maps it reads are loaded). The window's `reloaded frame done` follows.

use std::sync::OnceLock;
use std::time::{SystemTime, UNIX_EPOCH};

/// Read once: it is asked at every phase.
fn on() -> bool {
    static ON: OnceLock<bool> = OnceLock::new();
    *ON.get_or_init(|| std::env::var_os("SHADING_LAB_MARK_RELOAD").is_some())
}

/// Prints the phase's line, if asked for.
pub fn mark(phase: &str) {
    if on() {
        let micros = SystemTime::now()
            .duration_since(UNIX_EPOCH)
            .map_or(0, |d| d.as_micros());
        eprintln!("reload phase {phase} {micros}");
    }
}
