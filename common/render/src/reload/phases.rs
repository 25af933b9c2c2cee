//! A reload's phases, told to the lab's watcher ([`lab_scene::observe`]), so that the
//! bench can say where a student's save goes. The phases: `seen` (the watcher's event),
//! `read`, `preprocessed` (the macro check), `compiled`, `linked`, `accepted` (what the
//! program samples is loaded), `built` (the material maps it reads are loaded).

/// Tells the watcher, if one is installed, that the reload reached `phase`.
pub fn mark(phase: &str) {
    lab_scene::observe::tell_reload_phase(phase);
}
