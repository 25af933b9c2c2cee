//! The panel's widgets, told to a watcher a tool installs (the tests find controls by
//! their label in them, `lab_testkit::watch_from_environment`). egui's AccessKit tree
//! holds exactly that; it is built only while a watcher is installed, so a student's
//! program (which installs none) never builds it.

use std::sync::OnceLock;

use egui::accesskit::TreeUpdate;

/// A watcher of the panel.
pub trait WidgetObserver: Send + Sync {
    /// After a frame: the widgets egui drew (`update`) and the window's size in points.
    fn widgets(&self, update: &TreeUpdate, window: egui::Vec2);
}

static OBSERVER: OnceLock<Box<dyn WidgetObserver>> = OnceLock::new();

/// Installs the panel's one watcher, before the window opens; false (and `observer`
/// dropped) if one already is.
pub fn install(observer: Box<dyn WidgetObserver>) -> bool {
    OBSERVER.set(observer).is_ok()
}

/// Whether a watcher is installed (the window then turns AccessKit on).
pub fn installed() -> bool {
    OBSERVER.get().is_some()
}

/// Tells the watcher, if any, of a frame's widgets.
pub fn tell_widgets(update: &TreeUpdate, window: egui::Vec2) {
    if let Some(observer) = OBSERVER.get() {
        observer.widgets(update, window);
    }
}
