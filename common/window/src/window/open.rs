//! Opening the window: its first size, which fits the screen, its GL context, the panel
//! and the lab.

use std::sync::Arc;
use std::time::{Duration, Instant};

use anyhow::Result;
use glutin_winit::ApiPreference;
use winit::dpi::{LogicalSize, PhysicalPosition, PhysicalSize};
use winit::event_loop::ActiveEventLoop;
use winit::window::Window;

use super::redraw::Redraw;
use super::{create_window, pinned, register_thumbnails, Egui, GlWindowParts, Running};
use crate::ui::{UiState, PANEL_WIDTH};
use lab_check::exercise::live::LiveCheck;
use lab_render::lab::{Lab, Preparing};
use lab_render::marks::FrameMarks;
use lab_render::step::Step;
use lab_scene::cli::Options;

/// Room left around the window on the screen, logical pixels: a task bar, the title bar.
const MARGIN: [f64; 2] = [48.0, 96.0];

/// The screen's size in pixels and its scale factor, less [`MARGIN`]: winit gives a
/// monitor's whole size, not its work area, so the margin stands for the panels on it.
fn work_area(event_loop: &ActiveEventLoop) -> Option<(PhysicalSize<u32>, f64)> {
    let monitor =
        (event_loop.primary_monitor()).or_else(|| event_loop.available_monitors().next())?;
    let (size, scale) = (monitor.size(), monitor.scale_factor());
    let width = (f64::from(size.width) - MARGIN[0] * scale).max(1.0);
    let height = (f64::from(size.height) - MARGIN[1] * scale).max(1.0);
    Some((PhysicalSize::new(width as u32, height as u32), scale))
}

/// The lab's window size (logical), made smaller where the screen's work area has no
/// room for it at its scale factor.
pub(super) fn first_size(screen: Option<(PhysicalSize<u32>, f64)>) -> LogicalSize<f64> {
    let [width, height] = lab_scene::settings::DEFAULT_SIZE;
    let lab = LogicalSize::new(f64::from(width), f64::from(height));
    match screen {
        Some((area, scale)) => fit(lab, area.to_logical(scale)),
        None => lab,
    }
}

/// `wanted` no larger than `room`, each side on its own.
fn fit(wanted: LogicalSize<f64>, room: LogicalSize<f64>) -> LogicalSize<f64> {
    LogicalSize::new(wanted.width.min(room.width), wanted.height.min(room.height))
}

pub(super) fn open(
    event_loop: &ActiveEventLoop,
    step: Step,
    prepared: Option<Preparing>,
    options: &Options,
    redraw: &Redraw,
) -> Result<Running> {
    // --size is the window's, in logical pixels, so the panel keeps its share at any
    // scale factor; a settings file's size is the 3D view's in pixels, beside the panel.
    // Without either, the lab's size where the screen has room for it.
    let screen = work_area(event_loop);
    let size = match options.size {
        Some(size) => LogicalSize::new(f64::from(size.width), f64::from(size.height)),
        None => first_size(screen),
    };
    let attributes = Window::default_attributes()
        .with_title(format!("Shading Lab — {}", step.title))
        .with_inner_size(size)
        .with_resizable(true);
    // GLX first where there is one (X11), EGL otherwise: with Mesa without a GPU, EGL's
    // X11 path sends each frame through the X server's socket, GLX through shared memory,
    // which makes the buffer swap several times cheaper.
    let GlWindowParts {
        gl,
        surface,
        context,
        window,
    } = create_window(event_loop, attributes, ApiPreference::FallbackEgl)?;
    // The panel first: meanwhile the cube map's faces go on decoding on their threads.
    let mut egui = Egui::new(event_loop, gl.clone(), window.scale_factor() as f32)?;
    // The colour picker's numbers as linear fractions, the values the fields beside it
    // show × 255 (its default is sRGB-encoded bytes, which the lab's "33" is not).
    // A scroll bar a student sees and can grab, not egui's hairline that floats.
    (egui.egui_ctx).all_styles_mut(|style| {
        style.visuals.numeric_color_space = egui::style::NumericColorSpace::Linear;
        style.spacing.scroll = egui::style::ScrollStyle::solid();
    });
    let on_repaint = redraw.clone();
    (egui.egui_ctx).set_request_repaint_callback(move |info| on_repaint.request(info.delay));
    let on_face = redraw.clone();
    let mut lab = match prepared {
        Some(preparing) => preparing.finish_while_loading(&gl, Arc::new(move || on_face.wake()))?,
        None if options.exercise => lab_check::exercise::open_lab(&gl, step, options)?,
        None => Lab::new(&gl, step, options)?,
    };
    let on_save = redraw.clone();
    (lab.reloader).watch_and_wake(Some(Arc::new(move || on_save.request(Duration::ZERO))));
    if options.settings.is_some() && options.size.is_none() {
        let [width, height] = lab.settings.size;
        let panel = (PANEL_WIDTH as f64 * window.scale_factor()).round() as u32;
        let wanted = LogicalSize::new(f64::from(width + panel), f64::from(height));
        let fitted = match screen {
            Some((area, _)) => fit(wanted, area.to_logical(1.0)),
            None => wanted,
        };
        let _ = window.request_inner_size(PhysicalSize::new(fitted.width, fitted.height));
    }
    let start_shader = lab.fragment_shader().to_path_buf();
    let on_check = redraw.clone();
    let exercise = options.exercise.then(|| {
        let wake = Arc::new(move || on_check.request(Duration::ZERO));
        LiveCheck::new(lab.step.clone(), &start_shader, wake)
    });
    let mut ui = UiState::new(&lab);
    if options.exercise {
        ui.hide_answers(&lab);
    }
    register_thumbnails(&mut egui, &mut ui, &lab);
    Ok(Running {
        start_camera: lab.settings.camera.clone(),
        paused_light: None,
        good_settings: lab.settings.clone(),
        egui,
        ui,
        lab,
        gl,
        surface,
        context,
        window,
        last_frame: Instant::now(),
        cursor: PhysicalPosition::new(0.0, 0.0),
        dragging: None,
        pressed_at: None,
        pixel: pinned::Pixel::default(),
        redraw: redraw.clone(),
        marks: FrameMarks::default(),
        exercise,
        own: None,
        quit: false,
        start_shader,
        counted_program: None,
        count_not_before: None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_lab_size_where_it_fits_and_the_screen_where_it_does_not() {
        let laptop = Some((PhysicalSize::new(1920 - 48, 1080 - 96), 1.0));
        assert_eq!(first_size(laptop), LogicalSize::new(960.0, 640.0));
        // A 1280×720 screen at scale factor 2 has 640×360 logical pixels, less the margin.
        let small = Some((PhysicalSize::new(1280 - 96, 720 - 192), 2.0));
        assert_eq!(first_size(small), LogicalSize::new(592.0, 264.0));
        assert_eq!(first_size(None), LogicalSize::new(960.0, 640.0));
    }
}
