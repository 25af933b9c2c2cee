//! The lab's window: the 3D view, the panel beside it, the mouse and keys, the shader
//! reload as the student saves.

pub mod observe;
pub mod ui;
pub mod window;

pub use window::run;
