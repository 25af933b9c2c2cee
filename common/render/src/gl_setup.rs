//! The GL side of opening the window: the driver settings asked for before the driver
//! loads, and the framebuffer config.

use std::num::NonZeroU32;
use std::sync::Arc;

use anyhow::{anyhow, Result};
use glutin::config::{Config, ConfigTemplateBuilder, GlConfig};
use glutin::context::{
    ContextApi, ContextAttributesBuilder, GlProfile, PossiblyCurrentContext, Version,
};
use glutin::display::GetGlDisplay;
use glutin::prelude::*;
use glutin::surface::{Surface, SurfaceAttributesBuilder, SwapInterval, WindowSurface};
use glutin_winit::{ApiPreference, DisplayBuilder, GlWindow};
use raw_window_handle::HasWindowHandle;
use winit::event_loop::{ActiveEventLoop, EventLoop};
use winit::window::{Window, WindowAttributes};

/// The window with a GL 3.3 core context current on its sRGB surface. Whatever holds
/// these holds its GL objects before them, so that they drop first, while the context is
/// current (see [`crate::gl_name`]).
pub struct GlWindowParts {
    pub gl: Arc<glow::Context>,
    // The context and surface go before the window they draw into.
    pub surface: Surface<WindowSurface>,
    pub context: CurrentContext,
    pub window: Window,
}

/// A context current on this thread, released from it when dropped, so that another
/// context (or a window) can be made current here afterwards, and names dropped later
/// delete nothing.
pub struct CurrentContext {
    context: PossiblyCurrentContext,
    gl: Arc<glow::Context>,
}

impl std::ops::Deref for CurrentContext {
    type Target = PossiblyCurrentContext;

    fn deref(&self) -> &PossiblyCurrentContext {
        &self.context
    }
}

impl Drop for CurrentContext {
    fn drop(&mut self) {
        crate::gl_name::released(&self.gl);
        let _ = self.context.make_not_current_in_place();
    }
}

/// Opens the window through `api` (EGL, or the platform's own GL first) and makes its
/// GL context current on this thread.
pub fn create_window(
    event_loop: &ActiveEventLoop,
    attributes: WindowAttributes,
    api: ApiPreference,
) -> Result<GlWindowParts> {
    let built = display_builder(attributes, api).build(event_loop, template(), pick_config);
    with_context(built)
}

/// The window and its GL config, on an event loop that is not running (headless's
/// hidden window); `with_context` makes its context.
pub fn build_window(
    event_loop: &EventLoop<()>,
    attributes: WindowAttributes,
    api: ApiPreference,
) -> Built {
    display_builder(attributes, api).build(event_loop, template(), pick_config)
}

pub type Built = Result<(Option<Window>, Config), Box<dyn std::error::Error>>;

fn display_builder(attributes: WindowAttributes, api: ApiPreference) -> DisplayBuilder {
    DisplayBuilder::new()
        .with_preference(api)
        .with_window_attributes(Some(attributes))
}

fn template() -> ConfigTemplateBuilder {
    // No alpha channel: the window is opaque, and llvmpipe writes such a buffer faster.
    ConfigTemplateBuilder::new()
        .with_depth_size(24)
        .with_alpha_size(0)
}

/// Makes the window's GL context and surface, current on this thread.
pub fn with_context(built: Built) -> Result<GlWindowParts> {
    let (window, config) = built.map_err(|e| anyhow!("cannot create an OpenGL window: {e}"))?;
    let window = window.ok_or_else(|| anyhow!("no window was created"))?;
    let display = config.display();
    let handle = window.window_handle().ok().map(|h| h.as_raw());
    let context_attributes = ContextAttributesBuilder::new()
        .with_context_api(ContextApi::OpenGl(Some(Version::new(3, 3))))
        .with_profile(GlProfile::Core)
        .build(handle);
    let surface_attributes =
        window.build_surface_attributes(SurfaceAttributesBuilder::new().with_srgb(Some(true)))?;
    // SAFETY: the raw window handle in both attribute sets is `window`'s, and `window`
    // outlives the context and surface (they are dropped first, see `GlWindowParts`).
    let surface = unsafe { display.create_window_surface(&config, &surface_attributes)? };
    // SAFETY: as above; the attributes name `window`'s handle.
    let context = match unsafe { display.create_context(&config, &context_attributes) } {
        Ok(context) => context,
        Err(error) => {
            // A driver older than 3.3 says only "BadFBConfig": ask it for a legacy
            // context (2.1 asks for no profile; the driver gives its newest), and name
            // the version it gives.
            let any = ContextAttributesBuilder::new()
                .with_context_api(ContextApi::OpenGl(Some(Version::new(2, 1))))
                .build(handle);
            // SAFETY: as above.
            let version = unsafe { display.create_context(&config, &any) }
                .ok()
                .and_then(|context| context.make_current(&surface).ok())
                .map(|_current| {
                    // SAFETY: that context is current on this thread while it is read.
                    let gl = unsafe {
                        glow::Context::from_loader_function_cstr(|n| display.get_proc_address(n))
                    };
                    // SAFETY: as above.
                    unsafe { glow::HasContext::get_parameter_string(&gl, glow::VERSION) }
                });
            return Err(match version.and_then(|v| OldGl::of(&v)) {
                Some(old) => anyhow!(old),
                None => anyhow!("cannot create an OpenGL 3.3 core context: {error}"),
            });
        }
    };
    let context = context.make_current(&surface)?;
    let _ = surface.set_swap_interval(&context, SwapInterval::Wait(NonZeroU32::MIN));
    // SAFETY: the context is current on this thread, and the loader is its display's.
    let gl = Arc::new(unsafe {
        glow::Context::from_loader_function_cstr(|name| display.get_proc_address(name))
    });
    crate::gl_name::made_current(&gl);
    Ok(GlWindowParts {
        context: CurrentContext {
            context,
            gl: Arc::clone(&gl),
        },
        gl,
        surface,
        window,
    })
}

/// The driver's OpenGL is older than the lab's 3.3 core profile: the version it gives.
#[derive(Debug)]
pub struct OldGl(String);

impl OldGl {
    /// From `GL_VERSION` ("3.0 Mesa 22.3.6"): one when that is older than 3.3.
    pub fn of(version: &str) -> Option<OldGl> {
        let number = version.split_whitespace().find(|w| w.contains('.'))?;
        let mut parts = number.split('.').map(|p| p.parse::<u32>().ok());
        let (major, minor) = (parts.next()??, parts.next()?.unwrap_or(0));
        ((major, minor) < (3, 3)).then(|| OldGl(version.trim().to_string()))
    }
}

impl std::fmt::Display for OldGl {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        let number = self.0.split_whitespace().next().unwrap_or(&self.0);
        write!(
            f,
            "the lab needs OpenGL 3.3 core, and the driver gives {number} (\"{}\"): ",
            self.0
        )?;
        match std::env::var("MESA_GL_VERSION_OVERRIDE") {
            Ok(value) => write!(
                f,
                "MESA_GL_VERSION_OVERRIDE={value} asks Mesa for that version; unset it"
            ),
            Err(_) => f.write_str(
                "update the graphics driver (on Linux, Mesa), or use a machine whose GPU \
                 has OpenGL 3.3",
            ),
        }
    }
}

impl std::error::Error for OldGl {}

/// Why no window opens, named by the variable it came from, and what to do. winit uses
/// Wayland whenever `WAYLAND_DISPLAY` (or `WAYLAND_SOCKET`) is set, never falling back
/// to X, so that is the display named then; its socket is in `XDG_RUNTIME_DIR`.
pub fn cannot_open_display(cause: &str) -> String {
    let set = |name: &str| std::env::var(name).ok().filter(|v| !v.is_empty());
    // "os error at /…/winit-0.30/src/…/mod.rs:788: Failed to open connection to X server"
    let cause = match cause.split_once(".rs:") {
        Some((_, rest)) => rest.split_once(": ").map_or(rest, |(_, c)| c),
        None => cause,
    };
    let cause = cause.trim_end_matches('.');
    let instead = "or render without a display: --screenshot out.png";
    let wayland = set("WAYLAND_DISPLAY");
    if wayland.is_none() && set("WAYLAND_SOCKET").is_some() {
        return format!(
            "cannot reach the Wayland compositor through the socket WAYLAND_SOCKET names \
             ({cause}).\nUnset WAYLAND_SOCKET to use X (DISPLAY), {instead}"
        );
    }
    let Some(wayland) = wayland else {
        let display = set("DISPLAY").unwrap_or_default();
        return format!(
            "cannot open display {display}: {cause}.\n\
             Is an X server running there? Run under one with xvfb-run -a …, {instead}"
        );
    };
    let unset = "or unset WAYLAND_DISPLAY to use X (DISPLAY)";
    if std::path::Path::new(&wayland).is_absolute() {
        return format!(
            "cannot reach the Wayland socket {wayland} that WAYLAND_DISPLAY names ({cause}).\n\
             Is a Wayland compositor running there? Fix WAYLAND_DISPLAY, {unset}, {instead}"
        );
    }
    match set("XDG_RUNTIME_DIR") {
        None => format!(
            "cannot reach the Wayland socket {wayland} that WAYLAND_DISPLAY names: \
             XDG_RUNTIME_DIR, the folder it is looked for in, is not set ({cause}).\n\
             Set XDG_RUNTIME_DIR (usually /run/user/$(id -u)), {unset}, {instead}"
        ),
        Some(runtime) => format!(
            "cannot reach the Wayland socket {} that WAYLAND_DISPLAY={wayland} names in \
             XDG_RUNTIME_DIR ({cause}).\n\
             Is a Wayland compositor running? Fix WAYLAND_DISPLAY, {unset}, {instead}",
            std::path::Path::new(&runtime).join(&wayland).display()
        ),
    }
}

/// An sRGB-capable config, so `FRAMEBUFFER_SRGB` encodes exactly once.
pub fn pick_config(configs: Box<dyn Iterator<Item = Config> + '_>) -> Config {
    let configs: Vec<Config> = configs.collect();
    let srgb = configs
        .iter()
        .filter(|c| c.srgb_capable())
        .min_by_key(|c| (c.num_samples(), c.alpha_size())); // no MSAA (the lab has none), no alpha
    match srgb {
        Some(config) => config.clone(),
        None => {
            eprintln!("warning: no sRGB-capable framebuffer; colours will look too dark");
            configs.into_iter().next().expect("at least one GL config")
        }
    }
}
