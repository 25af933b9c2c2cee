//! The child processes of the window-frame section: the same view headless, or drawn by
//! the bare loop in a window made with the window's own GL setup. Each prints `frame
//! done` after each frame, as the step binary does.

use std::path::PathBuf;

use anyhow::Result;
use common::glow::HasContext;
use common::Options;
use glutin::prelude::*;
use glutin_winit::ApiPreference;
use lab_render::gl_setup::{create_window, GlWindowParts};
use lab_render::headless::{HeadlessContext, RenderTarget, TargetFormat};
use lab_render::Lab;
use lab_window::ui::PANEL_WIDTH;
use winit::application::ApplicationHandler;
use winit::dpi::PhysicalSize;
use winit::event::WindowEvent;
use winit::event_loop::{ActiveEventLoop, EventLoop};
use winit::window::{Window, WindowId};

use super::bare::BareFrame;
use super::frame::{HEIGHT, WIDTH};

/// `xtask bench --window-frame-child KIND STEP FRAMES [STEP OPTIONS]`.
#[derive(clap::Args)]
pub struct Arguments {
    kind: ChildKind,
    step: usize,
    frames: usize,
    #[arg(long)]
    model: Option<PathBuf>,
    #[arg(long)]
    envmap: Option<String>,
}

/// The same view headless, or the bare loop in a window (as the lab's window asks for
/// its GL, or with EGL).
#[derive(Clone, Copy, clap::ValueEnum)]
enum ChildKind {
    Headless,
    Bare,
    BareEgl,
}

pub fn child(arguments: Arguments) -> Result<()> {
    let Arguments {
        kind, step, frames, ..
    } = arguments;
    let mut options = Options::with_size(WIDTH, HEIGHT);
    options.model = arguments.model;
    options.envmap = arguments.envmap;
    let api = match kind {
        ChildKind::Headless => return headless(step, frames, &options),
        ChildKind::Bare => ApiPreference::FallbackEgl, // what the window asks for
        ChildKind::BareEgl => ApiPreference::PreferEgl,
    };
    let mut app = BareApp {
        step,
        frames,
        options,
        api,
        running: None,
        error: None,
    };
    EventLoop::new()?.run_app(&mut app)?;
    app.error.map_or(Ok(()), Err)
}

fn headless(step: usize, frames: usize, options: &Options) -> Result<()> {
    let context = HeadlessContext::new()?;
    let gl = &context.gl;
    let mut lab = Lab::new(gl, all_steps::step(step), options)?;
    let target = RenderTarget::new(gl, WIDTH, HEIGHT, TargetFormat::Srgb8)?;
    target.bind(gl);
    for _ in 0..frames {
        lab.render(gl, target.viewport());
        // SAFETY: glFinish takes no arguments; the context is current on this thread.
        unsafe { gl.finish() };
        eprintln!("frame done");
    }
    Ok(())
}

struct BareApp {
    step: usize,
    frames: usize,
    options: Options,
    api: ApiPreference,
    /// The window's parts last: a tuple drops in order, and the lab's and the bare
    /// frame's GL objects go while the context is current.
    running: Option<(Lab, BareFrame, GlWindowParts)>,
    error: Option<anyhow::Error>,
}

impl BareApp {
    fn open(&self, event_loop: &ActiveEventLoop) -> Result<(Lab, BareFrame, GlWindowParts)> {
        let panel = PANEL_WIDTH as u32;
        let size = PhysicalSize::new(panel + WIDTH, HEIGHT);
        let attributes = Window::default_attributes().with_inner_size(size);
        let parts = create_window(event_loop, attributes, self.api)?;
        let mut lab = Lab::new(&parts.gl, all_steps::step(self.step), &self.options)?;
        let viewport = [panel as i32, 0, WIDTH as i32, HEIGHT as i32];
        lab.render(&parts.gl, viewport); // sets the uniforms the bare frame reads back
        let bare = BareFrame::new(&parts.gl, &lab, viewport)?;
        Ok((lab, bare, parts))
    }
}

impl ApplicationHandler for BareApp {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.running.is_none() {
            match self.open(event_loop) {
                Ok(running) => {
                    running.2.window.request_redraw();
                    self.running = Some(running);
                }
                Err(error) => {
                    self.error = Some(error);
                    event_loop.exit();
                }
            }
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _: WindowId, event: WindowEvent) {
        let Some((_, bare, parts)) = &self.running else {
            return;
        };
        if let WindowEvent::RedrawRequested = event {
            bare.draw(&parts.gl);
            if let Err(e) = parts.surface.swap_buffers(&parts.context) {
                self.error = Some(e.into());
            }
            eprintln!("frame done");
            self.frames = self.frames.saturating_sub(1);
            if self.frames == 0 || self.error.is_some() {
                event_loop.exit();
            } else {
                parts.window.request_redraw();
            }
        }
    }

    fn exiting(&mut self, _: &ActiveEventLoop) {
        // The GL objects are deleted, then the context released, as this drops.
        self.running = None;
    }
}
