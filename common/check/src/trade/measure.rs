//! A frame drawn with the picks, its error against the f64 reference and its cost:
//! what `--stats --trade …` prints, the panel shows and `cargo xtask tradeoffs` reports.

use std::sync::Arc;
use std::time::Instant;

use anyhow::{Context as _, Result};
use glow::HasContext;

use super::error::{Codes, ImageError};
use super::target::{self, ColourFormat, Target};
use lab_render::gl_name::GlName;
use lab_render::lab::Lab;
use lab_scene::obj::ObjData;
use lab_scene::settings::Settings;
use lab_scene::trade::{Selection, Trade};

/// Per axis: the edges' reference has 4 × 4 samples a pixel.
pub const SUPERSAMPLING: u32 = 4;

/// The target format a pick draws into: the lab's sRGB framebuffer, or a linear one
/// where the shader encodes (or nothing does).
pub fn colour_format(selection: &Selection) -> ColourFormat {
    match selection.get(Trade::Encoding) {
        "srgb" => ColourFormat::Srgb8,
        _ => ColourFormat::Unorm8,
    }
}

/// A frame drawn with the lab's picks, as the screen's codes, and the MSAA samples GL
/// gave (0 for a single-sampled frame).
pub struct MeasuredFrame {
    pub codes: Codes,
    pub samples: i32,
}

/// Draws one frame of `lab` with its picks at `size`, multisampled where picked.
pub fn render(
    gl: &Arc<glow::Context>,
    lab: &mut Lab,
    [width, height]: [u32; 2],
) -> Result<MeasuredFrame> {
    let format = colour_format(&lab.trade.selection);
    let wanted = lab.trade.selection.samples();
    let single = Target::new(gl, width, height, format, 0)?;
    let mut samples = 0;
    if wanted > 1 {
        let (max_samples, _) = super::target::limits(gl);
        let asked = wanted.min(max_samples.max(1));
        let msaa = Target::new(gl, width, height, format, asked)
            .with_context(|| format!("MSAA {wanted}x is not available here"))?;
        msaa.bind(gl);
        lab.render(gl, msaa.viewport());
        msaa.resolve_into(gl, &single);
        samples = msaa.samples;
    } else {
        single.bind(gl);
        lab.render(gl, single.viewport());
    }
    let bytes: Vec<u8> = single.read_codes(gl).into_iter().flatten().collect();
    if lab.trade.error.is_some() && !lab.trade.suspended {
        // The lab's variants were drawn instead: not the frame that was asked for.
        anyhow::bail!(
            "--trade {}: not drawn, for the reason above; nothing was written",
            lab.trade.selection
        );
    }
    // SAFETY: binds the default framebuffer again, which always exists.
    unsafe { gl.bind_framebuffer(glow::FRAMEBUFFER, None) };
    Ok(MeasuredFrame {
        codes: Codes::from_bytes(width, height, &bytes),
        samples,
    })
}

/// Runs `f` with the lab's own variants in use; the picks' program stays built, unused,
/// so that going back to the picks recompiles nothing.
pub fn with_lab_variants<T>(lab: &mut Lab, f: impl FnOnce(&mut Lab) -> T) -> T {
    let picks = std::mem::take(&mut lab.trade.selection);
    lab.trade.suspended = true;
    let out = f(lab);
    lab.trade.suspended = false;
    lab.trade.selection = picks;
    out
}

/// `--screenshot`: the frame as the screen shows it, with the picks.
pub fn screenshot(
    gl: &Arc<glow::Context>,
    lab: &mut Lab,
    size: [u32; 2],
) -> Result<image::RgbImage> {
    let [width, height] = size;
    if lab.trade.selection.is_lab() {
        return lab_render::headless::render_srgb(gl, lab, width, height);
    }
    let frame = render(gl, lab, size)?;
    let bytes = frame.codes.codes.iter().flat_map(|p| p.map(|c| c as u8));
    image::RgbImage::from_raw(width, height, bytes.collect())
        .context("the frame's size does not match its pixels")
}

/// The f64 reference of a view: its codes (exactly encoded, rounded, as an ideal 8-bit
/// target stores them) and the pixels whose value does not depend on how an edge is
/// resolved. It needs no GL: it may run on another thread.
pub struct Reference {
    pub codes: Codes,
    pub interior: Vec<bool>,
}

impl Reference {
    pub fn render(
        data: &ObjData,
        settings: &Settings,
        step: usize,
        [width, height]: [u32; 2],
    ) -> Result<Reference> {
        let chunks = crate::probe::reference_chunks(data);
        let model = reference::Model {
            vertices: &data.vertices,
            indices: &data.indices,
            chunks: &chunks,
            aabb_min: data.aabb_min,
            aabb_max: data.aabb_max,
        };
        let view = crate::probe::reference_view(data, settings);
        let scene = reference::Scene::with_normal_transform(&model, &view, width, height, None)?;
        let image = reference::render(&scene, step, reference::Formulas::Lab);
        let count = (width * height) as usize;
        let linear: Vec<[f64; 3]> = (0..count).map(|i| image.colour(i).to_array()).collect();
        Ok(Reference {
            codes: Codes::from_linear_rounded(width, height, &linear),
            interior: reference::interior_mask(&scene),
        })
    }

    /// The pixels near a silhouette, crease or depth step.
    pub fn edges(&self) -> Vec<bool> {
        self.interior.iter().map(|&i| !i).collect()
    }
}

/// The edges' reference: the lab's own frame (with the lab's variants) at
/// [`SUPERSAMPLING`]² samples a pixel, box-filtered in linear light; the f64 reference
/// samples each pixel once, as a frame without anti-aliasing does.
pub fn supersampled(
    gl: &Arc<glow::Context>,
    lab: &mut Lab,
    [width, height]: [u32; 2],
) -> Result<Codes> {
    let (w, h) = (width * SUPERSAMPLING, height * SUPERSAMPLING);
    let target = Target::new(gl, w, h, ColourFormat::Float32, 0)
        .context("the supersampled frame for the edges' reference")?;
    target.bind(gl);
    lab.render(gl, target.viewport());
    let linear = target.read_linear(gl);
    // SAFETY: binds the default framebuffer again, which always exists.
    unsafe { gl.bind_framebuffer(glow::FRAMEBUFFER, None) };
    let mut sums = vec![[0.0f64; 3]; (width * height) as usize];
    for (i, p) in linear.iter().enumerate() {
        let (x, y) = (i as u32 % w / SUPERSAMPLING, i as u32 / w / SUPERSAMPLING);
        let sum = &mut sums[(y * width + x) as usize];
        for c in 0..3 {
            sum[c] += p[c].clamp(0.0, 1.0) as f64;
        }
    }
    let n = (SUPERSAMPLING * SUPERSAMPLING) as f64;
    let mean: Vec<[f64; 3]> = sums.iter().map(|s| s.map(|c| c / n)).collect();
    Ok(Codes::from_linear_rounded(width, height, &mean))
}

/// What a frame costs: the GPU's time (`GL_TIME_ELAPSED`) and the CPU's time of the
/// draw calls, medians over the frames timed.
#[derive(Clone, Copy, Debug, Default)]
pub struct Cost {
    pub gpu_ms: Option<f64>,
    pub cpu_ms: f64,
    pub frames: usize,
}

impl std::fmt::Display for Cost {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        let gpu = self
            .gpu_ms
            .map_or("unknown (no timer queries)".into(), |t| {
                format!("{t:.2} ms")
            });
        write!(
            f,
            "GPU {gpu}, CPU {:.2} ms a frame (medians of {} frames)",
            self.cpu_ms, self.frames
        )
    }
}

pub fn median(values: &mut [f64]) -> f64 {
    if values.is_empty() {
        return f64::NAN;
    }
    values.sort_by(f64::total_cmp);
    values[values.len() / 2]
}

/// Times `frames` frames of `lab` with its picks at `size`, each waited for.
pub fn cost(gl: &Arc<glow::Context>, lab: &mut Lab, size: [u32; 2], frames: usize) -> Result<Cost> {
    let [width, height] = size;
    let format = colour_format(&lab.trade.selection);
    let samples = lab.trade.selection.samples();
    // As `render` draws it: no more samples than GL has.
    let target = match samples {
        1 => Target::new(gl, width, height, format, 0)?,
        n => Target::new(
            gl,
            width,
            height,
            format,
            n.min(target::limits(gl).0.max(1)),
        )?,
    };
    let query = GlName::<glow::Query>::create(gl).ok();
    let (mut gpu, mut cpu) = (Vec::new(), Vec::new());
    for _ in 0..frames {
        target.bind(gl);
        let start = Instant::now();
        if let Some(q) = &query {
            // SAFETY: the query is ours and not running (each frame's ends below).
            unsafe { gl.begin_query(glow::TIME_ELAPSED, **q) };
        }
        lab.render(gl, target.viewport());
        if query.is_some() {
            // SAFETY: ends the query begun above, on this context.
            unsafe { gl.end_query(glow::TIME_ELAPSED) };
        }
        cpu.push(start.elapsed().as_secs_f64() * 1000.0);
        if let Some(q) = &query {
            // Headless, waiting is what is measured: the frame's whole GPU time.
            // SAFETY: the query is ours and has ended; reading its result waits for it.
            let ns = unsafe { gl.get_query_parameter_u32(**q, glow::QUERY_RESULT) };
            gpu.push(ns as f64 / 1e6);
        }
    }
    // SAFETY: binds the default framebuffer again, which always exists.
    unsafe { gl.bind_framebuffer(glow::FRAMEBUFFER, None) };
    Ok(Cost {
        gpu_ms: (!gpu.is_empty()).then(|| median(&mut gpu)),
        cpu_ms: median(&mut cpu),
        frames,
    })
}

/// The errors of a frame against a view's references.
#[derive(Clone, Copy, Debug)]
pub struct Errors {
    /// Every pixel against the f64 reference.
    pub all: ImageError,
    /// The edge pixels against the supersampled frame.
    pub edges: ImageError,
}

pub fn errors(frame: &MeasuredFrame, reference: &Reference, supersampled: &Codes) -> Errors {
    Errors {
        all: ImageError::between(&frame.codes, &reference.codes, None),
        edges: ImageError::between(&frame.codes, supersampled, Some(&reference.edges())),
    }
}

/// The error of the lab's view with its picks: the frame, the reference, the edges'.
pub fn measure_view(
    gl: &Arc<glow::Context>,
    lab: &mut Lab,
    size: [u32; 2],
) -> Result<(MeasuredFrame, Errors)> {
    let step = lab.step.number() as usize;
    let reference = Reference::render(&lab.model.data, &lab.settings, step, size)?;
    let frame = render(gl, lab, size)?;
    // The edges' reference is the lab's own shading, whatever is picked.
    let edges = with_lab_variants(lab, |lab| supersampled(gl, lab, size));
    let errors = errors(&frame, &reference, &edges?);
    Ok((frame, errors))
}

/// `--stats` with `--trade`: the picks, the error against the reference and the cost.
pub fn stats_text(gl: &Arc<glow::Context>, lab: &mut Lab, size: [u32; 2]) -> Result<String> {
    let (frame, errors) = measure_view(gl, lab, size)?;
    let cost = cost(gl, lab, size, 15)?;
    let mut text = format!("trade: {}\n", lab.trade.selection);
    let wanted = lab.trade.selection.samples();
    if wanted > 1 {
        text += &format!("msaa: {wanted} samples asked, {} given\n", frame.samples);
    }
    text += &format!(
        "error against the f64 reference, in 8-bit codes: {}\n",
        errors.all
    );
    text += &format!(
        "error on the edges, against the frame at {}x{} samples a pixel: {}\n",
        SUPERSAMPLING, SUPERSAMPLING, errors.edges
    );
    text += &format!("cost: {cost}\n");
    Ok(text)
}
