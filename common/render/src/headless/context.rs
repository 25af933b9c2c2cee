//! The headless GL context, and the three ways to one, tried in order.

use std::ffi::{c_void, CStr};
use std::fmt;
use std::sync::Arc;

use anyhow::{anyhow, bail, Result};
use glow::HasContext;

use crate::gl_setup::OldGl;

#[cfg(not(target_vendor = "apple"))]
use super::egl_device;
use super::hidden_window;
#[cfg(all(unix, not(target_vendor = "apple")))]
use super::surfaceless;

/// A GL 3.3 core context current on this thread, drawing only into framebuffer objects.
/// The GL objects made on it hold `gl` and delete themselves when dropped, which they
/// do only while this context lives (see [`crate::gl_name`]): drop them first.
pub struct HeadlessContext {
    pub gl: Arc<glow::Context>,
    way: HeadlessWay,
    _backend: Backend,
}

/// How a headless context was made, in the order they are tried.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum HeadlessWay {
    /// An EGL device: no display needed (Mesa's llvmpipe is one).
    EglDevice,
    /// Mesa's surfaceless EGL platform, where EGL lists no devices.
    Surfaceless,
    /// A window never shown, on the desktop's display (GLX, WGL, CGL or EGL).
    HiddenWindow,
}

impl HeadlessWay {
    const ALL: [HeadlessWay; 3] = [
        HeadlessWay::EglDevice,
        HeadlessWay::Surfaceless,
        HeadlessWay::HiddenWindow,
    ];

    /// The environment variable that skips this way (`=1`), so each later one can be
    /// tried on a machine that has the earlier ones.
    fn skip_variable(self) -> Option<&'static str> {
        match self {
            HeadlessWay::EglDevice => Some("SHADING_LAB_NO_EGL_DEVICE"),
            HeadlessWay::Surfaceless => Some("SHADING_LAB_NO_SURFACELESS"),
            HeadlessWay::HiddenWindow => None,
        }
    }

    fn skipped(self) -> Option<&'static str> {
        let variable = self.skip_variable()?;
        let value = std::env::var_os(variable)?;
        (!value.is_empty() && value != "0").then_some(variable)
    }

    fn open(self) -> Result<Backend> {
        match self {
            #[cfg(not(target_vendor = "apple"))]
            HeadlessWay::EglDevice => egl_device::DeviceContext::new().map(Backend::Device),
            #[cfg(all(unix, not(target_vendor = "apple")))]
            HeadlessWay::Surfaceless => {
                surfaceless::SurfacelessContext::new().map(Backend::Surfaceless)
            }
            HeadlessWay::HiddenWindow => {
                hidden_window::WindowContext::new().map(|c| Backend::Window(Box::new(c)))
            }
            #[allow(unreachable_patterns)] // on the platforms without EGL
            _ => bail!("not on this platform"),
        }
    }
}

impl fmt::Display for HeadlessWay {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str(match self {
            HeadlessWay::EglDevice => "an EGL device",
            HeadlessWay::Surfaceless => "surfaceless EGL (EGL_MESA_platform_surfaceless)",
            HeadlessWay::HiddenWindow => "a hidden window on the display",
        })
    }
}

/// What keeps the context alive, and releases it from this thread when dropped, so a
/// window (or another context) can be made current here afterwards.
enum Backend {
    #[cfg(not(target_vendor = "apple"))]
    Device(egl_device::DeviceContext),
    #[cfg(all(unix, not(target_vendor = "apple")))]
    Surfaceless(surfaceless::SurfacelessContext),
    Window(Box<hidden_window::WindowContext>),
}

impl Backend {
    fn get_proc_address(&self, name: &CStr) -> *const c_void {
        match self {
            #[cfg(not(target_vendor = "apple"))]
            Backend::Device(context) => context.get_proc_address(name),
            #[cfg(all(unix, not(target_vendor = "apple")))]
            Backend::Surfaceless(context) => context.get_proc_address(name),
            Backend::Window(context) => context.get_proc_address(name),
        }
    }
}

impl HeadlessContext {
    /// Tries an EGL device, then surfaceless EGL, then a hidden window; the error names
    /// each way and why it failed.
    pub fn new() -> Result<HeadlessContext> {
        let mut tried = Vec::new();
        for way in HeadlessWay::ALL {
            if let Some(variable) = way.skipped() {
                tried.push(format!("{way}: skipped, {variable} is set"));
                continue;
            }
            match way.open() {
                Ok(backend) => {
                    // SAFETY: the functions are the current context's, and the backend
                    // that keeps it alive is kept beside them.
                    let gl = Arc::new(unsafe {
                        glow::Context::from_loader_function_cstr(|name| {
                            backend.get_proc_address(name)
                        })
                    });
                    crate::gl_name::made_current(&gl);
                    return Ok(HeadlessContext {
                        gl,
                        way,
                        _backend: backend,
                    });
                }
                // The driver's GL is too old whichever way is tried: say that alone.
                Err(e) if e.downcast_ref::<OldGl>().is_some() => {
                    return Err(e.context("cannot create a headless OpenGL 3.3 context"))
                }
                Err(e) => tried.push(format!("{way}: {e:#}")),
            }
        }
        Err(anyhow!(
            "cannot create a headless OpenGL 3.3 context; tried\n  {}\n\
             Install Mesa's EGL and llvmpipe (on Debian: apt-get install libegl1 \
             libegl-mesa0 libgl1-mesa-dri), or run it on a desktop, where a window can open",
            tried.join("\n  ")
        ))
    }

    /// Which way made this context.
    pub fn way(&self) -> HeadlessWay {
        self.way
    }

    /// Another handle on this context's GL functions, for code that keeps one (egui's
    /// painter).
    pub fn shared_gl(&self) -> Arc<glow::Context> {
        Arc::clone(&self.gl)
    }

    /// E.g. "llvmpipe (LLVM 15.0.6, 256 bits)".
    pub fn renderer(&self) -> String {
        // SAFETY: the context is current on this thread while `self` lives.
        unsafe { self.gl.get_parameter_string(glow::RENDERER) }
    }
}

impl Drop for HeadlessContext {
    fn drop(&mut self) {
        // The backend releases the context next: names dropped after it delete nothing.
        crate::gl_name::released(&self.gl);
    }
}
