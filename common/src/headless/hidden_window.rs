//! The last way: a window that is never shown, on the desktop's display, with the
//! platform's own GL (GLX, WGL, CGL) or EGL. It needs a display, and a process can open
//! only one such event loop, so it comes after the ways that need neither.

use std::ffi::{c_void, CStr};

use anyhow::{anyhow, bail, Result};
use glutin::display::GetGlDisplay;
use glutin::prelude::*;
use glutin_winit::ApiPreference;
use winit::dpi::PhysicalSize;
use winit::event_loop::EventLoop;
use winit::window::Window;

use crate::window::gl_setup::{create_window_before_running, GlWindowParts};

pub(super) struct WindowContext {
    parts: GlWindowParts,
    // Last: the window belongs to it.
    _event_loop: EventLoop<()>,
}

impl WindowContext {
    pub(super) fn new() -> Result<WindowContext> {
        let event_loop = event_loop()?;
        let attributes = Window::default_attributes()
            .with_title("Shading Lab (headless)")
            .with_visible(false)
            .with_inner_size(PhysicalSize::new(16, 16));
        let parts =
            create_window_before_running(&event_loop, attributes, ApiPreference::FallbackEgl)?;
        Ok(WindowContext {
            parts,
            _event_loop: event_loop,
        })
    }

    pub(super) fn get_proc_address(&self, name: &CStr) -> *const c_void {
        self.parts.context.display().get_proc_address(name)
    }
}

impl Drop for WindowContext {
    fn drop(&mut self) {
        let _ = self.parts.context.make_not_current_in_place();
    }
}

/// An event loop on this thread, which need not be the main one (tests run on others).
fn event_loop() -> Result<EventLoop<()>> {
    let mut builder = EventLoop::builder();
    #[cfg(all(unix, not(target_vendor = "apple"), not(target_os = "android")))]
    {
        let names = ["DISPLAY", "WAYLAND_DISPLAY", "WAYLAND_SOCKET"];
        if names.iter().all(|name| std::env::var_os(name).is_none()) {
            bail!("no display to open it on: neither DISPLAY nor WAYLAND_DISPLAY is set");
        }
        use winit::platform::x11::EventLoopBuilderExtX11;
        // Also lets the Wayland backend run off the main thread: they share the flag.
        builder.with_any_thread(true);
    }
    #[cfg(windows)]
    {
        use winit::platform::windows::EventLoopBuilderExtWindows;
        builder.with_any_thread(true);
    }
    // winit panics where it cannot run here (macOS off the main thread): an error too.
    let built = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| builder.build()));
    match built {
        Ok(event_loop) => event_loop.map_err(|e| anyhow!("{e}")),
        Err(_) => bail!("winit cannot open a window on this thread"),
    }
}
