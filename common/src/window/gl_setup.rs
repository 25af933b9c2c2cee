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

/// The window with a GL 3.3 core context current on its sRGB surface.
pub struct GlWindowParts {
    pub gl: Arc<glow::Context>,
    // The context and surface go before the window they draw into.
    pub surface: Surface<WindowSurface>,
    pub context: PossiblyCurrentContext,
    pub window: Window,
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
pub(crate) fn build_window(
    event_loop: &EventLoop<()>,
    attributes: WindowAttributes,
    api: ApiPreference,
) -> Built {
    display_builder(attributes, api).build(event_loop, template(), pick_config)
}

pub(crate) type Built = Result<(Option<Window>, Config), Box<dyn std::error::Error>>;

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
pub(crate) fn with_context(built: Built) -> Result<GlWindowParts> {
    let (window, config) = built.map_err(|e| anyhow!("cannot create an OpenGL window: {e}"))?;
    let window = window.ok_or_else(|| anyhow!("no window was created"))?;
    let display = config.display();
    let context_attributes = ContextAttributesBuilder::new()
        .with_context_api(ContextApi::OpenGl(Some(Version::new(3, 3))))
        .with_profile(GlProfile::Core)
        .build(window.window_handle().ok().map(|h| h.as_raw()));
    let surface_attributes =
        window.build_surface_attributes(SurfaceAttributesBuilder::new().with_srgb(Some(true)))?;
    // SAFETY: the raw window handle in both attribute sets is `window`'s, and `window`
    // outlives the context and surface (they are dropped first, see `GlWindowParts`).
    let context = unsafe { display.create_context(&config, &context_attributes)? };
    let surface = unsafe { display.create_window_surface(&config, &surface_attributes)? };
    let context = context.make_current(&surface)?;
    let _ = surface.set_swap_interval(&context, SwapInterval::Wait(NonZeroU32::MIN));
    // SAFETY: the context is current on this thread, and the loader is its display's.
    let gl =
        unsafe { glow::Context::from_loader_function_cstr(|name| display.get_proc_address(name)) };
    Ok(GlWindowParts {
        gl: Arc::new(gl),
        surface,
        context,
        window,
    })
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
