//! Lines on stderr that let a parent process (the bench, a window test) time a run
//! without its exit. Off unless their environment variables are set.

use crate::reload::Reload;

/// Lines on stderr that let a parent process time a run without its exit: with
/// `SHADING_LAB_MARK_FIRST_FRAME` set, `first frame done` after the first finished frame
/// (rendered and, in a window, swapped) and `reloaded frame done` after the first frame
/// drawn with a reloaded shader, `complete frame done` after the first frame drawn with
/// the complete cube map (in a window, where the first may show its stand-in); with `SHADING_LAB_MARK_FRAMES` set, `frame done` after
/// every frame, so a test can tell an idle window (which draws nothing) from a busy one.
#[derive(Default)]
pub struct FrameMarks {
    /// A reloaded shader not drawn yet.
    reloaded: bool,
}

impl FrameMarks {
    pub fn reload(&mut self, outcome: &Reload) {
        self.reloaded |= matches!(outcome, Reload::Loaded(_));
    }

    /// `complete`: the frame was drawn with everything loaded (no stand-in cube map).
    pub fn frame_done(&mut self, complete: bool) {
        mark_first_frame();
        if complete {
            mark_complete_frame();
        }
        if marks_every_frame() {
            eprintln!("frame done");
        }
        if std::mem::take(&mut self.reloaded) && marks_first_frames() {
            eprintln!("reloaded frame done");
        }
    }
}

/// `first frame done`, once per process, as [`FrameMarks`] says.
pub fn mark_first_frame() {
    static FIRST: std::sync::Once = std::sync::Once::new();
    FIRST.call_once(|| {
        if marks_first_frames() {
            eprintln!("first frame done");
        }
    });
}

/// `complete frame done`, once per process: after the first frame drawn with the
/// complete cube map (the window draws frames with a stand-in while it loads).
pub fn mark_complete_frame() {
    static FIRST: std::sync::Once = std::sync::Once::new();
    FIRST.call_once(|| {
        if marks_first_frames() {
            eprintln!("complete frame done");
        }
    });
}

fn marks_first_frames() -> bool {
    std::env::var_os("SHADING_LAB_MARK_FIRST_FRAME").is_some()
}

/// Read once: it is asked after every frame.
fn marks_every_frame() -> bool {
    static MARK: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    *MARK.get_or_init(|| std::env::var_os("SHADING_LAB_MARK_FRAMES").is_some())
}
