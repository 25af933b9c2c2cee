//! Frame time per step at 960×640: the real `Lab::render` next to the bare loop that
//! makes the same GL calls with nothing else (the limit), interleaved frame by frame so
//! that load from other processes hits both alike.
//!
//! A frame is timed from the first GL call to the return of `glFinish`. llvmpipe
//! rasterises on its own threads and GL timer queries there time the CPU, not a GPU, so
//! `glFinish` after each frame is the honest way to charge a frame its full cost.

use std::sync::Arc;
use std::time::Instant;

use anyhow::Result;
use common::glow::{self, HasContext};
use common::Options;
use lab_render::headless::{HeadlessContext, RenderTarget, TargetFormat};
use lab_render::Lab;

use super::bare::BareFrame;
use super::stats::{thread_cpu_ns, Summary};

pub const WIDTH: u32 = 960;
pub const HEIGHT: u32 = 640;
const WARM_UP: usize = 20;

pub struct FrameResult {
    pub step: &'static str,
    /// Wall time of a frame, ms: `Lab::render` + `glFinish`.
    pub lab: Summary,
    /// The same for the bare loop.
    pub bare: Summary,
    /// This thread's CPU time per frame, µs (median), for each: their difference is the
    /// app's own work (the driver's work on this thread is in both).
    pub lab_cpu_us: f64,
    pub bare_cpu_us: f64,
    /// The bare loop drew exactly the lab's picture (a check that it is the same draw).
    pub same_picture: bool,
}

impl FrameResult {
    pub fn app_cpu_us(&self) -> f64 {
        self.lab_cpu_us - self.bare_cpu_us
    }

    /// How much slower the real frame is than the limit, in percent (median).
    pub fn overhead_percent(&self) -> f64 {
        (self.lab.median / self.bare.median - 1.0) * 100.0
    }
}

pub fn measure_step(context: &HeadlessContext, n: usize, frames: usize) -> Result<FrameResult> {
    let gl = &context.gl;
    let step = all_steps::step(n);
    let name = step.name;
    let mut lab = Lab::new(gl, step, &Options::with_size(WIDTH, HEIGHT))?;
    lab.messages.clear();
    let target = RenderTarget::new(gl, WIDTH, HEIGHT, TargetFormat::Srgb8)?;
    let viewport = target.viewport();
    target.bind(gl);
    lab.render(gl, viewport);
    let lab_picture = target.read_rgb8(gl);
    let bare = BareFrame::new(gl, &lab, viewport)?;
    target.bind(gl);
    bare.draw(gl);
    let same_picture = target.read_rgb8(gl) == lab_picture;

    let mut lab_wall = Vec::new();
    let mut bare_wall = Vec::new();
    let mut lab_cpu = Vec::new();
    let mut bare_cpu = Vec::new();
    target.bind(gl);
    for frame in 0..WARM_UP + frames {
        let (wall, cpu) = timed(gl, || lab.render(gl, viewport));
        let (bare_w, bare_c) = timed(gl, || bare.draw(gl));
        if frame >= WARM_UP {
            lab_wall.push(wall);
            lab_cpu.push(cpu);
            bare_wall.push(bare_w);
            bare_cpu.push(bare_c);
        }
    }
    Ok(FrameResult {
        step: name,
        lab: Summary::of(&lab_wall),
        bare: Summary::of(&bare_wall),
        lab_cpu_us: Summary::of(&lab_cpu).median,
        bare_cpu_us: Summary::of(&bare_cpu).median,
        same_picture,
    })
}

/// The frame time of step `n` with these options (a scene of the user's), without the
/// bare loop (which replays only simple draws); and the scene's triangle count.
pub fn measure_lab(
    context: &HeadlessContext,
    n: usize,
    options: &Options,
    frames: usize,
) -> Result<(Summary, usize)> {
    let gl = &context.gl;
    let mut lab = Lab::new(gl, all_steps::step(n), options)?;
    lab.messages.clear();
    let triangles = lab.model.data.indices.len() / 3;
    let target = RenderTarget::new(gl, WIDTH, HEIGHT, TargetFormat::Srgb8)?;
    let viewport = target.viewport();
    target.bind(gl);
    let mut wall = Vec::new();
    for frame in 0..WARM_UP + frames {
        let (ms, _) = timed(gl, || lab.render(gl, viewport));
        if frame >= WARM_UP {
            wall.push(ms);
        }
    }
    Ok((Summary::of(&wall), triangles))
}

/// Wall ms of `draw` + `glFinish`, and this thread's CPU µs over the same span.
fn timed(gl: &Arc<glow::Context>, draw: impl FnOnce()) -> (f64, f64) {
    let cpu_before = thread_cpu_ns();
    let start = Instant::now();
    draw();
    // SAFETY: glFinish takes no arguments; the context is current on this thread.
    unsafe { gl.finish() };
    let wall = start.elapsed().as_secs_f64() * 1000.0;
    let cpu = (thread_cpu_ns() - cpu_before) as f64 / 1000.0;
    (wall, cpu)
}
