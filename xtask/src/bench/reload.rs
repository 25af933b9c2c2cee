//! Shader reload latency: the step 9 fragment shader file is written with a small real
//! edit, and the lab, rendering frame after frame as the window does, is timed until a
//! frame drawn with the new program is finished (its centre pixel changes as the edit
//! says).
//!
//! Each edit keeps the whole shader alive and is new code, not only a new comment: the
//! last line adds N·2⁻⁴⁰ to the colour (edit N, invisible) and every other edit also
//! swaps the colour channels, which shows. An edit that replaced the
//! colour with a constant would let the compiler drop the lighting and time a trivial
//! shader; one that only changed a comment could be served by llvmpipe's cache.

use std::fs;
use std::path::Path;
use std::sync::Arc;
use std::time::{Duration, Instant};

use anyhow::{bail, Result};
use common::glow::{self, HasContext};
use common::Options;
use lab_render::headless::{HeadlessContext, RenderTarget, TargetFormat};
use lab_render::reload::Reload;
use lab_render::Lab;

use super::frame::{HEIGHT, WIDTH};
use super::stats::Summary;

pub struct ReloadResult {
    /// File written → first frame with the new program finished, ms.
    pub latency: Summary,
    /// Of which `check_shaders` (read, compile, link) when it built the new program, ms.
    pub build: Summary,
    /// Of which the first frame with the new program (llvmpipe compiles it to machine
    /// code at its first draw), ms.
    pub first_frame: Summary,
    /// Frames drawn while waiting (the old program still drawing).
    pub frames_waited: Summary,
}

pub fn measure(context: &HeadlessContext, folder: &Path, edits: usize) -> Result<ReloadResult> {
    let gl = &context.gl;
    let step = all_steps::step(9);
    let original = fs::read_to_string(&step.fragment_shader)?;
    let dir = folder.join("reload");
    fs::create_dir_all(&dir)?;
    let shader = dir.join("fragment.glsl");
    fs::write(&shader, &original)?;
    let options = Options {
        fragment_shader: Some(shader.clone()),
        ..Options::with_size(WIDTH, HEIGHT)
    };
    let mut lab = Lab::new(gl, step, &options)?;
    lab.reloader.watch();
    let target = RenderTarget::new(gl, WIDTH, HEIGHT, TargetFormat::Srgb8)?;
    target.bind(gl);
    lab.render(gl, target.viewport());
    let plain = centre_pixel(gl, &target);
    let swapped = [plain[1], plain[2], plain[0]];
    if plain == swapped {
        bail!("the centre pixel {plain:?} is grey: a channel swap would not show");
    }
    let first_step = first_step();

    let (mut latency, mut build, mut first_frame, mut waited) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for edit in 0..edits {
        let (text, swap) = edited(&original, first_step + edit);
        let want = if swap { swapped } else { plain };
        std::thread::sleep(PAUSE);
        let start = Instant::now();
        fs::write(&shader, text)?;
        let mut frames = 0;
        loop {
            let before = Instant::now();
            let rebuilt = matches!(lab.check_shaders(gl), Some(Reload::Loaded(_)));
            let built = Instant::now();
            target.bind(gl);
            lab.render(gl, target.viewport());
            let pixel = centre_pixel(gl, &target);
            if rebuilt {
                build.push((built - before).as_secs_f64() * 1000.0);
                first_frame.push(built.elapsed().as_secs_f64() * 1000.0);
            }
            if near(pixel, want) && !near(pixel, if swap { plain } else { swapped }) {
                break;
            }
            frames += 1;
            if start.elapsed() > Duration::from_secs(10) {
                bail!("edit {edit} did not show within 10 s: {pixel:?} not {want:?} (before {plain:?}): {:?}", lab.messages);
            }
        }
        latency.push(start.elapsed().as_secs_f64() * 1000.0);
        waited.push(frames as f64);
        lab.messages.clear();
    }
    Ok(ReloadResult {
        latency: Summary::of(&latency),
        build: Summary::of(&build),
        first_frame: Summary::of(&first_frame),
        frames_waited: Summary::of(&waited),
    })
}

/// The pause before each save, as between a student's saves: each is timed from a lab
/// that has settled (Mesa writes the last compile to its disk cache on a thread of its
/// own meanwhile, and the two cores are all there is).
pub const PAUSE: Duration = Duration::from_millis(250);

/// Where a run's edits start: a number picked afresh each run, so that no earlier run's
/// compiled code (Mesa keeps it on disk) can serve an edit. Runs use a few dozen each.
pub fn first_step() -> usize {
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.subsec_nanos() as usize);
    (1 << 22) + (nanos ^ std::process::id() as usize) % (1 << 21)
}

/// Edit `n` (below 2²³) of the shader: n·2⁻⁴⁰ added to the colour, which no 8-bit or
/// float comparison here can see but makes new code for every `n`, and, for even `n`,
/// the colour channels swapped (`true`), which shows.
pub fn edited(original: &str, n: usize) -> (String, bool) {
    let closing = original.rfind('}').expect("a shader ends with }");
    let swap = n.is_multiple_of(2);
    let tiny = n as f64 / (1u64 << 40) as f64;
    let swizzle = if swap { ".gbr" } else { "" };
    let text = format!(
        "{}    fragmentColor.rgb = fragmentColor.rgb{swizzle} + vec3({tiny:.9e});\n{}",
        &original[..closing],
        &original[closing..]
    );
    (text, swap)
}

fn near(a: [u8; 3], b: [u8; 3]) -> bool {
    a.iter().zip(b).all(|(x, y)| x.abs_diff(y) <= 2)
}

/// The centre pixel's sRGB codes (reading it waits for the frame to finish).
fn centre_pixel(gl: &Arc<glow::Context>, target: &RenderTarget) -> [u8; 3] {
    let mut pixel = [0u8; 4];
    // SAFETY: `pixel` has room for the one RGBA8 pixel read, inside the bound target.
    unsafe {
        gl.read_pixels(
            target.width as i32 / 2,
            target.height as i32 / 2,
            1,
            1,
            glow::RGBA,
            glow::UNSIGNED_BYTE,
            glow::PixelPackData::Slice(Some(&mut pixel)),
        );
    }
    [pixel[0], pixel[1], pixel[2]]
}
