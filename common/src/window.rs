//! The lab in a window: winit + glutin, OpenGL 3.3 core, an sRGB-capable framebuffer.

use std::num::NonZeroU32;
use std::time::Instant;

use anyhow::{anyhow, bail, Result};
use glutin::config::{Config, ConfigTemplateBuilder, GlConfig};
use glutin::context::{
    ContextApi, ContextAttributesBuilder, GlProfile, PossiblyCurrentContext, Version,
};
use glutin::display::GetGlDisplay;
use glutin::prelude::*;
use glutin::surface::{Surface, SwapInterval, WindowSurface};
use glutin_winit::{DisplayBuilder, GlWindow};
use raw_window_handle::HasWindowHandle;
use winit::application::ApplicationHandler;
use winit::dpi::{PhysicalPosition, PhysicalSize};
use winit::event::{ElementState, MouseButton, WindowEvent};
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop};
use winit::keyboard::{Key, NamedKey};
use winit::window::{Window, WindowId};

use crate::cli::Options;
use crate::lab::Lab;
use crate::step::Step;

/// Opens the window and runs the step until it is closed.
pub fn run(step: Step, options: Options) -> Result<()> {
    if std::env::var_os("DISPLAY").is_none() && std::env::var_os("WAYLAND_DISPLAY").is_none() {
        bail!(
            "no display (neither DISPLAY nor WAYLAND_DISPLAY is set), so no window can open.\n\
             To render without a display: --screenshot out.png (or run under xvfb-run)"
        );
    }
    let event_loop = EventLoop::new()?;
    event_loop.set_control_flow(ControlFlow::Poll);
    let mut app = App {
        step,
        options,
        running: None,
        error: None,
        frames: 0,
    };
    event_loop.run_app(&mut app)?;
    match app.error {
        Some(error) => Err(error),
        None => Ok(()),
    }
}

struct App {
    step: Step,
    options: Options,
    running: Option<Running>,
    error: Option<anyhow::Error>,
    frames: u64,
}

struct Running {
    // Field order is drop order: GL objects go before the context, the context before the window.
    lab: Lab,
    gl: glow::Context,
    surface: Surface<WindowSurface>,
    context: PossiblyCurrentContext,
    window: Window,
    last_frame: Instant,
    cursor: PhysicalPosition<f64>,
    left_down: bool,
    right_down: bool,
}

impl ApplicationHandler for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.running.is_some() {
            return;
        }
        match open(event_loop, self.step.clone(), &self.options) {
            Ok(running) => self.running = Some(running),
            Err(error) => {
                self.error = Some(error);
                event_loop.exit();
            }
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        let Some(running) = self.running.as_mut() else {
            return;
        };
        match event {
            WindowEvent::CloseRequested => event_loop.exit(),
            WindowEvent::KeyboardInput { event, .. }
                if event.state == ElementState::Pressed
                    && event.logical_key == Key::Named(NamedKey::Escape) =>
            {
                event_loop.exit()
            }
            WindowEvent::Resized(size) => {
                // A minimised window is 0×0: keep the old surface and draw nothing.
                if let (Some(w), Some(h)) =
                    (NonZeroU32::new(size.width), NonZeroU32::new(size.height))
                {
                    running.surface.resize(&running.context, w, h);
                }
            }
            WindowEvent::MouseInput { state, button, .. } => {
                let down = state == ElementState::Pressed;
                match button {
                    MouseButton::Left => running.left_down = down,
                    MouseButton::Right => running.right_down = down,
                    _ => {}
                }
            }
            WindowEvent::CursorMoved { position, .. } => {
                let (dx, dy) = (
                    (position.x - running.cursor.x) as f32,
                    (position.y - running.cursor.y) as f32,
                );
                running.cursor = position;
                let camera = &mut running.lab.settings.camera;
                if running.left_down {
                    camera.orbit(dx, dy);
                }
                if running.right_down {
                    camera.zoom(dy);
                }
            }
            WindowEvent::RedrawRequested => {
                running.draw();
                self.frames += 1;
                if self.options.frames.is_some_and(|n| self.frames >= n) {
                    event_loop.exit();
                }
            }
            _ => {}
        }
    }

    fn about_to_wait(&mut self, _event_loop: &ActiveEventLoop) {
        if let Some(running) = &self.running {
            running.window.request_redraw();
        }
    }

    fn exiting(&mut self, _event_loop: &ActiveEventLoop) {
        if let Some(running) = &self.running {
            running.lab.delete(&running.gl);
        }
    }
}

impl Running {
    fn draw(&mut self) {
        let now = Instant::now();
        self.lab.advance((now - self.last_frame).as_secs_f32());
        self.last_frame = now;
        let PhysicalSize { width, height } = self.window.inner_size();
        if width == 0 || height == 0 {
            return;
        }
        self.lab
            .render(&self.gl, [0, 0, width as i32, height as i32]);
        self.lab.print_messages();
        if let Err(e) = self.surface.swap_buffers(&self.context) {
            eprintln!("warning: swap buffers failed: {e}");
        }
    }
}

fn open(event_loop: &ActiveEventLoop, step: Step, options: &Options) -> Result<Running> {
    let size = options.size.unwrap_or_default();
    let attributes = Window::default_attributes()
        .with_title(format!("Shading Lab — {}", step.title))
        .with_inner_size(PhysicalSize::new(size.width, size.height))
        .with_resizable(true);
    let template = ConfigTemplateBuilder::new().with_depth_size(24);
    let (window, config) = DisplayBuilder::new()
        .with_window_attributes(Some(attributes))
        .build(event_loop, template, pick_config)
        .map_err(|e| anyhow!("cannot create an OpenGL window: {e}"))?;
    let window = window.ok_or_else(|| anyhow!("no window was created"))?;
    let display = config.display();
    let context_attributes = ContextAttributesBuilder::new()
        .with_context_api(ContextApi::OpenGl(Some(Version::new(3, 3))))
        .with_profile(GlProfile::Core)
        .build(window.window_handle().ok().map(|h| h.as_raw()));
    let surface_attributes = window.build_surface_attributes(
        glutin::surface::SurfaceAttributesBuilder::<WindowSurface>::new().with_srgb(Some(true)),
    )?;
    unsafe {
        let context = display.create_context(&config, &context_attributes)?;
        let surface = display.create_window_surface(&config, &surface_attributes)?;
        let context = context.make_current(&surface)?;
        let _ = surface.set_swap_interval(&context, SwapInterval::Wait(NonZeroU32::MIN));
        let gl = glow::Context::from_loader_function_cstr(|name| display.get_proc_address(name));
        let lab = Lab::new(&gl, step, options)?;
        if options.size.is_none() {
            // A settings file may name the size; the window grows to show it.
            let [width, height] = lab.settings.size;
            let _ = window.request_inner_size(PhysicalSize::new(width, height));
        }
        Ok(Running {
            lab,
            gl,
            surface,
            context,
            window,
            last_frame: Instant::now(),
            cursor: PhysicalPosition::new(0.0, 0.0),
            left_down: false,
            right_down: false,
        })
    }
}

/// An sRGB-capable config, so `FRAMEBUFFER_SRGB` encodes exactly once.
fn pick_config(configs: Box<dyn Iterator<Item = Config> + '_>) -> Config {
    let configs: Vec<Config> = configs.collect();
    let srgb = configs
        .iter()
        .filter(|c| c.srgb_capable())
        .min_by_key(|c| c.num_samples()); // no MSAA: the lab has none
    match srgb {
        Some(config) => config.clone(),
        None => {
            eprintln!("warning: no sRGB-capable framebuffer; colours will look too dark");
            configs.into_iter().next().expect("at least one GL config")
        }
    }
}
