//! The lab in a window: winit + glutin, OpenGL 3.3 core, an sRGB-capable framebuffer.

use std::num::NonZeroU32;
use std::sync::Arc;
use std::time::{Duration, Instant};

use anyhow::{bail, Result};
use glutin::prelude::*;
use glutin::surface::{Surface, WindowSurface};
use winit::application::ApplicationHandler;
use winit::dpi::PhysicalPosition;
use winit::event::{ElementState, MouseButton, WindowEvent};
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop};
use winit::window::{Window, WindowId};

use crate::ui::UiState;
use lab_check::exercise::live::LiveCheck;
use lab_render::lab::{Lab, Polled, Preparing};
use lab_render::marks::FrameMarks;
use lab_render::reload::POLL_INTERVAL;
use lab_render::step::Step;
use lab_scene::cli::Options;
use lab_scene::files;
use lab_scene::settings::CameraSettings;

mod actions;
use lab_render::gl_setup;
mod frame;
mod keys;
mod open;
mod panel;
mod panel_cache;
pub mod pinned;
mod redraw;
use frame::register_thumbnails;
pub use gl_setup::{create_window, GlWindowParts};
use open::open;
use panel::Egui;
use redraw::Redraw;

/// Opens the window and runs the step until it is closed.
pub fn run(step: Step, options: Options) -> Result<()> {
    if std::env::var_os("DISPLAY").is_none() && std::env::var_os("WAYLAND_DISPLAY").is_none() {
        bail!(
            "no display (neither DISPLAY nor WAYLAND_DISPLAY is set), so no window can open.\n\
             To render without a display: --screenshot out.png (or run under xvfb-run)"
        );
    }
    if let Some(path) = &options.window_capture {
        files::image_format(path)?; // before any work, and before any file is made
    }
    let mut builder = EventLoop::builder();
    // Tests open a window from a test thread; X11 and Wayland allow that.
    #[cfg(all(unix, not(target_os = "macos")))]
    winit::platform::x11::EventLoopBuilderExtX11::with_any_thread(&mut builder, true);
    // winit's error names its own source file; a panic in it would be a crash.
    let built = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| builder.build()));
    let event_loop = match built {
        Ok(Ok(event_loop)) => event_loop,
        Ok(Err(e)) => bail!("{}", gl_setup::cannot_open_display(&e.to_string())),
        Err(_) => bail!(
            "{}",
            gl_setup::cannot_open_display("the window library failed")
        ),
    };
    let redraw = Redraw::new(event_loop.create_proxy());
    // The model, settings and cube map are read while the window and its context are made.
    let prepared = (!options.exercise).then(|| Preparing::start_for_window(step.clone(), &options));
    let mut app = App {
        step,
        prepared,
        options,
        running: None,
        error: None,
        frames: 0,
        redraw,
    };
    event_loop.run_app(&mut app)?;
    match app.error {
        Some(error) => Err(error),
        None => Ok(()),
    }
}

struct App {
    step: Step,
    /// [`Lab::prepare`], running since before the event loop started.
    prepared: Option<Preparing>,
    options: Options,
    running: Option<Running>,
    error: Option<anyhow::Error>,
    frames: u64,
    redraw: Redraw,
}

/// Fields drop in order: everything that holds GL objects comes before `gl`, the
/// context and the window (at the end), so that it drops while the context is current.
struct Running {
    egui: Egui,
    ui: UiState,
    lab: Lab,
    last_frame: Instant,
    cursor: PhysicalPosition<f64>,
    /// The button dragging the camera, if a drag started over the 3D view.
    dragging: Option<MouseButton>,
    /// Where the left button went down over the 3D view: a release near it is a click.
    pressed_at: Option<PhysicalPosition<f64>>,
    /// The pinned pixel and its values.
    pixel: pinned::Pixel,
    redraw: Redraw,
    /// The camera the window opened with, for the reset key.
    start_camera: CameraSettings,
    /// The light's animation speeds (yaw, pitch) while it is stopped by its key.
    paused_light: Option<(f32, f32)>,
    marks: FrameMarks,
    /// `--exercise`: the check of each good save.
    exercise: Option<LiveCheck>,
    /// The last settings that passed `Settings::validate`.
    good_settings: lab_scene::settings::Settings,
    /// While a figure is shown: the student's own settings and edits, for "none".
    own: Option<actions::Own>,
    /// Set by the quit dialog: close after this frame.
    quit: bool,
    /// The fragment shader the window opened with (in exercise mode, the exercise file).
    start_shader: std::path::PathBuf,
    /// The program whose NaN and infinite pixels were last counted.
    counted_program: Option<glow::Program>,
    /// After a save, no count before this: see [`NAN_COUNT_AFTER_SAVE`].
    count_not_before: Option<Instant>,
    gl: Arc<glow::Context>,
    // The context and surface go before the window they draw into; the context leaves
    // this thread with no current context as it drops.
    surface: Surface<WindowSurface>,
    context: lab_render::gl_setup::CurrentContext,
    window: Window,
}

/// How long after a save the window waits before counting the new program's NaN pixels.
/// The count draws a float frame, for which llvmpipe compiles every variant of the
/// program again on this thread; done at once, it held up a save that came soon after,
/// which waited for it before it was even read.
const NAN_COUNT_AFTER_SAVE: Duration = Duration::from_secs(2);

impl ApplicationHandler for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.running.is_some() {
            return;
        }
        let prepared = self.prepared.take();
        match open(
            event_loop,
            self.step.clone(),
            prepared,
            &self.options,
            &self.redraw,
        ) {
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
        let response = running.egui.on_window_event(&running.window, &event);
        if !matches!(event, WindowEvent::RedrawRequested) {
            self.redraw.request(Duration::ZERO);
        }
        match event {
            WindowEvent::CloseRequested => running.quit_asked(event_loop),
            // The window's keys (F12 is the panel's Screenshot button); no key a student
            // types into the panel's text fields.
            WindowEvent::KeyboardInput { event, .. }
                if event.state == ElementState::Pressed
                    && !running.egui.egui_ctx.egui_wants_keyboard_input()
                    && running.key(&event) =>
            {
                running.quit_asked(event_loop)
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
                let over_view = running.cursor.x as f32 >= running.panel_pixels();
                match state {
                    ElementState::Pressed if over_view && !response.consumed => {
                        running.dragging = Some(button);
                        running.pressed_at =
                            (button == MouseButton::Left).then_some(running.cursor);
                    }
                    ElementState::Released if running.dragging == Some(button) => {
                        running.dragging = None;
                        running.released(button);
                    }
                    _ => {}
                }
            }
            WindowEvent::CursorMoved { position, .. } => {
                let (dx, dy) = (
                    (position.x - running.cursor.x) as f32,
                    (position.y - running.cursor.y) as f32,
                );
                running.cursor = position;
                let settings = &mut running.lab.settings;
                match running.dragging {
                    Some(MouseButton::Left) => settings.camera.orbit(dx, dy),
                    Some(MouseButton::Right) => settings.zoom_camera(dy),
                    _ => {}
                }
            }
            WindowEvent::MouseWheel { delta, .. }
                if running.cursor.x as f32 >= running.panel_pixels() && !response.consumed =>
            {
                running.wheel(delta)
            }
            WindowEvent::RedrawRequested => {
                self.frames += 1;
                // `--frames N` ends on a frame drawn with the complete cube map, so that
                // a saved picture never shows the stand-in.
                let loading = running.lab.environment.is_loading();
                let last = !loading && self.options.frames.is_some_and(|n| self.frames >= n);
                let capture = if last {
                    self.options.window_capture.as_deref()
                } else {
                    None
                };
                if let Err(error) = running.draw(capture) {
                    self.error = Some(error);
                    event_loop.exit();
                }
                if last || running.quit {
                    event_loop.exit();
                }
            }
            _ => {}
        }
    }

    fn about_to_wait(&mut self, event_loop: &ActiveEventLoop) {
        let Some(running) = &mut self.running else {
            return;
        };
        // A saved shader is built here, so that it is drawn at once.
        if let Some(outcome) = running.lab.check_shaders(&running.gl) {
            running.count_not_before = Some(Instant::now() + NAN_COUNT_AFTER_SAVE);
            running.reloaded(&outcome);
            self.redraw.request(Duration::ZERO);
        }
        // The cube map's faces, one per turn of the loop, after the first frame: input
        // is handled between them, and the frame after the last one draws with it.
        if self.frames > 0 {
            match running.lab.poll_environment(&running.gl) {
                Ok(Polled::Idle) => {}
                Ok(Polled::Face) => self.redraw.wake(),
                Ok(Polled::Done) => self.redraw.request(Duration::ZERO),
                Err(error) => {
                    self.error = Some(error);
                    event_loop.exit();
                    return;
                }
            }
        }
        let light = &running.lab.settings.light;
        let animating = light.yaw_speed != 0.0 || light.pitch_speed != 0.0;
        let now = Instant::now();
        // `--frames N` draws on and on up to N; then only when something asks (the last
        // face of the cube map does).
        let counting = self.options.frames.is_some_and(|n| self.frames < n);
        if counting || animating || self.redraw.take_due(now) {
            running.window.request_redraw();
            event_loop.set_control_flow(ControlFlow::Wait);
        } else {
            // Wake for the next request, or for the shader files' fallback look.
            let look = now + POLL_INTERVAL;
            let until = self.redraw.next().map_or(look, |at| at.min(look));
            event_loop.set_control_flow(ControlFlow::WaitUntil(until));
        }
    }

    fn exiting(&mut self, _event_loop: &ActiveEventLoop) {
        if let Some(mut running) = self.running.take() {
            running.egui.destroy();
            // Its GL objects are deleted as it drops, then the context is released.
            drop(running);
        }
    }
}
