//! Shader reload latency: a fragment shader file is written, and the lab, rendering
//! frame after frame as the window does, is timed until a frame drawn with the new
//! program is finished (its centre pixel changes colour).

use std::fs;
use std::path::Path;
use std::time::{Duration, Instant};

use anyhow::{bail, Result};
use common::glow::{self, HasContext};
use common::headless::{HeadlessContext, RenderTarget, TargetFormat};
use common::{Lab, Options};

use crate::stats::Summary;

pub struct ReloadResult {
    /// File written → first frame with the new program finished, ms.
    pub latency: Summary,
    /// Of which `check_shaders` (read, compile, link) when it built the new program, ms.
    pub build: Summary,
    /// Frames drawn while waiting (the old program still drawing).
    pub frames_waited: Summary,
}

pub fn measure(context: &HeadlessContext, folder: &Path, edits: usize) -> Result<ReloadResult> {
    let gl = &context.gl;
    let step = tests::step(9);
    let original = fs::read_to_string(&step.fragment_shader)?;
    let dir = folder.join("reload");
    fs::create_dir_all(&dir)?;
    let shader = dir.join("fragment.glsl");
    fs::write(&shader, &original)?;
    let options = Options {
        fragment_shader: Some(shader.clone()),
        ..Options::with_size(crate::frame::WIDTH, crate::frame::HEIGHT)
    };
    let mut lab = Lab::new(gl, step, &options)?;
    lab.reloader.watch();
    let target = RenderTarget::new(
        gl,
        crate::frame::WIDTH,
        crate::frame::HEIGHT,
        TargetFormat::Srgb8,
    )?;
    let closing = original.rfind('}').expect("a shader ends with }");
    // Every edit is new text, as a real one is, so Mesa's shader cache cannot serve it.
    let nonce = std::process::id();

    let (mut latency, mut build, mut waited) = (Vec::new(), Vec::new(), Vec::new());
    for edit in 0..edits {
        let magenta = edit % 2 == 0;
        let change = if magenta {
            "    fragmentColor = vec4(1.0, 0.0, 1.0, 1.0);\n"
        } else {
            ""
        };
        let text = format!(
            "{}{change}    // bench edit {nonce}-{edit}\n{}",
            &original[..closing],
            &original[closing..]
        );
        let start = Instant::now();
        fs::write(&shader, text)?;
        let mut frames = 0;
        loop {
            let before = Instant::now();
            if let Some(common::reload::Reload::Loaded(_)) = lab.check_shaders(gl) {
                build.push(before.elapsed().as_secs_f64() * 1000.0);
            }
            target.bind(gl);
            lab.render(gl, target.viewport());
            if is_magenta(gl, &target) == magenta {
                break;
            }
            frames += 1;
            if start.elapsed() > Duration::from_secs(10) {
                bail!("edit {edit} did not show within 10 s: {:?}", lab.messages);
            }
        }
        latency.push(start.elapsed().as_secs_f64() * 1000.0);
        waited.push(frames as f64);
        lab.messages.clear();
    }
    target.delete(gl);
    lab.delete(gl);
    Ok(ReloadResult {
        latency: Summary::of(&latency),
        build: Summary::of(&build),
        frames_waited: Summary::of(&waited),
    })
}

/// Reads the centre pixel (which waits for the frame to finish).
fn is_magenta(gl: &glow::Context, target: &RenderTarget) -> bool {
    let mut pixel = [0u8; 4];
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
    pixel[0] > 200 && pixel[1] < 50 && pixel[2] > 200
}
