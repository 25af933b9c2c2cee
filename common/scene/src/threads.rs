//! Work the window does beside its frames.

/// Lowers the calling thread's scheduling priority, so that the driver's threads drawing
/// the frames come first (on Linux a thread's nice value is its own, and the workers it
/// spawns inherit it); elsewhere nothing.
pub fn background_priority() {
    #[cfg(target_os = "linux")]
    // SAFETY: setpriority only reads its integer arguments; `0` is this thread.
    unsafe {
        libc::setpriority(libc::PRIO_PROCESS, 0, 10);
    }
}
