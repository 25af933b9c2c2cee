//! The last way: a window that is never shown, on the desktop's display, with the
//! platform's own GL (GLX, WGL, CGL) or EGL. It needs a display, so it comes after the
//! ways that do not.
//!
//! A process may make only one winit event loop, ever, and a window is made on its
//! thread. So one thread of its own holds the loop and makes the windows (it never runs
//! the loop: a window that is never shown needs no events), and each context is made
//! and made current on the thread that asked for it, as many as are asked for.
//! macOS makes windows on the main thread only: there the loop is made on the thread
//! that asks first, and only that one context can be made.

use std::ffi::{c_void, CStr};

use anyhow::{anyhow, bail, Result};
use glutin::display::GetGlDisplay;
use glutin::prelude::*;
use glutin_winit::ApiPreference;
use winit::dpi::PhysicalSize;
use winit::event_loop::EventLoop;
use winit::window::WindowAttributes;

use crate::gl_setup::{self, Built, GlWindowParts};

pub(super) struct WindowContext {
    parts: GlWindowParts,
    // Last, where this thread holds it (macOS): the window belongs to it.
    #[cfg(target_os = "macos")]
    _event_loop: EventLoop<()>,
}

impl WindowContext {
    pub(super) fn new() -> Result<WindowContext> {
        #[cfg(not(target_os = "macos"))]
        {
            let parts = gl_setup::with_context(window_thread::make_window())?;
            Ok(WindowContext { parts })
        }
        #[cfg(target_os = "macos")]
        {
            let event_loop = event_loop()?;
            let parts = gl_setup::with_context(make_window(&event_loop))?;
            Ok(WindowContext {
                parts,
                _event_loop: event_loop,
            })
        }
    }

    pub(super) fn get_proc_address(&self, name: &CStr) -> *const c_void {
        self.parts.context.display().get_proc_address(name)
    }
}

fn make_window(event_loop: &EventLoop<()>) -> Built {
    let attributes = WindowAttributes::default()
        .with_title("Shading Lab (headless)")
        .with_visible(false)
        .with_inner_size(PhysicalSize::new(16, 16));
    gl_setup::build_window(event_loop, attributes, ApiPreference::FallbackEgl)
}

#[cfg(not(target_os = "macos"))]
mod window_thread {
    use std::sync::mpsc::{channel, Sender};
    use std::sync::OnceLock;

    use glutin::config::Config;
    use winit::window::Window;

    /// Where a window is sent back: the window and its GL config, or why not.
    type Reply = Sender<Result<(Option<Window>, Config), String>>;

    /// The thread's inbox, or why it has none (no display): found out once.
    static WINDOWS: OnceLock<Result<Sender<Reply>, String>> = OnceLock::new();

    pub(super) fn make_window() -> super::Built {
        let inbox = WINDOWS.get_or_init(start).as_ref().map_err(|e| e.clone())?;
        let (reply, made) = channel();
        inbox
            .send(reply)
            .map_err(|_| "the hidden windows' thread has ended")?;
        let made = made
            .recv()
            .map_err(|_| "the hidden windows' thread has ended")?;
        Ok(made?)
    }

    fn start() -> Result<Sender<Reply>, String> {
        let (ready, started) = channel();
        let spawned = std::thread::Builder::new()
            .name("hidden windows".into())
            .spawn(move || {
                let event_loop = match super::event_loop() {
                    Ok(event_loop) => event_loop,
                    Err(e) => return drop(ready.send(Err(format!("{e:#}")))),
                };
                let (inbox, requests) = channel::<Reply>();
                let _ = ready.send(Ok(inbox));
                for reply in requests {
                    let made = super::make_window(&event_loop).map_err(|e| e.to_string());
                    let _ = reply.send(made);
                }
            });
        spawned.map_err(|e| format!("cannot start a thread for it: {e}"))?;
        started
            .recv()
            .unwrap_or_else(|_| Err("its thread ended".to_string()))
    }
}

/// An event loop on this thread, which need not be the main one.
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
        Ok(event_loop) => {
            event_loop.map_err(|e| anyhow!("{}", gl_setup::cannot_open_display(&e.to_string())))
        }
        Err(_) => bail!("winit cannot open a window on this thread"),
    }
}
