//! `bench --edit-count [PIECE]`: one step 9 shader edit's first frame, then 20 frames,
//! each in a function of its own, for counting instructions under callgrind (steady
//! where wall times on a shared machine are not):
//!
//! ```sh
//! LP_NUM_THREADS=0 valgrind --tool=callgrind --smc-check=all \
//!     --toggle-collect=bench_first_frame_after_edit target/release/xtask bench --edit-count
//! ```
//!
//! (`--toggle-collect=bench_frames_after_edit` for the frames after it.) PIECE takes a
//! piece out of the shader to see what it costs to compile: `no-cube-map`, `no-2d-maps`,
//! `no-maps`, `no-pow`, or `texcoord` (a shader that only writes its texture coordinate).
//! `LP_NUM_THREADS=0` rasterises on the calling thread, so that callgrind, which runs one
//! thread at a time, counts the same work every run.

use std::sync::Arc;

use anyhow::{bail, Result};
use common::glow::{self, HasContext};
use common::Options;
use lab_render::headless::{HeadlessContext, RenderTarget, TargetFormat};
use lab_render::reload::Reload;
use lab_render::Lab;

#[inline(never)]
#[no_mangle]
pub fn bench_first_frame_after_edit(lab: &mut Lab, gl: &Arc<glow::Context>, target: &RenderTarget) {
    lab.render(gl, target.viewport());
    // SAFETY: glFinish takes no arguments; the context is current on this thread.
    unsafe { gl.finish() };
}

#[inline(never)]
#[no_mangle]
pub fn bench_frames_after_edit(lab: &mut Lab, gl: &Arc<glow::Context>, target: &RenderTarget) {
    for _ in 0..20 {
        lab.render(gl, target.viewport());
        // SAFETY: glFinish takes no arguments; the context is current on this thread.
        unsafe { gl.finish() };
    }
}

/// The replacements that take `piece` out of the step 9 shader.
fn without(piece: &str) -> Result<Vec<(&'static str, &'static str)>> {
    let cube_map = (
        "texture(environmentCubeTexture, worldSpaceReflectionDir).xyz",
        "worldSpaceReflectionDir",
    );
    let diffuse = ("texture(diffuse_texture, v2f_texCoord).xyz", "vec3(0.7)");
    let specular = ("texture(specular_texture, v2f_texCoord).xyz", "vec3(0.7)");
    Ok(match piece {
        "" => vec![],
        "no-cube-map" => vec![cube_map],
        "no-2d-maps" => vec![diffuse, specular],
        "no-maps" => vec![cube_map, diffuse, specular],
        "no-pow" => vec![
            (
                "pow(max(0.0, 1.0 - cosAngle), 5.0)",
                "max(0.0, 1.0 - cosAngle)",
            ),
            (
                "pow(cosHalfNormal, material_specular_exponent)",
                "cosHalfNormal",
            ),
        ],
        "texcoord" => vec![(
            "fragmentColor = vec4(outgoingLight, material_alpha);",
            "fragmentColor = vec4(v2f_texCoord, 0.0, 1.0);",
        )],
        _ => bail!("unknown piece {piece:?}: no-cube-map, no-2d-maps, no-maps, no-pow or texcoord"),
    })
}

pub fn run(piece: &str) -> Result<()> {
    let context = HeadlessContext::new()?;
    let gl = &context.gl;
    let step = all_steps::step(9);
    let mut shader = std::fs::read_to_string(&step.fragment_shader)?;
    for (from, to) in without(piece)? {
        if !shader.contains(from) {
            bail!("the step 9 shader no longer has `{from}`: update edit_count.rs");
        }
        shader = shader.replace(from, to);
    }
    let mut lab = Lab::new(gl, step, &Options::with_size(480, 320))?;
    let target = RenderTarget::new(gl, 480, 320, TargetFormat::Srgb8)?;
    target.bind(gl);
    lab.render(gl, target.viewport());
    // SAFETY: glFinish takes no arguments; the context is current on this thread.
    unsafe { gl.finish() };
    // New code every run, so Mesa's cache cannot serve it.
    let (edited, _) = super::reload::edited(&shader, super::reload::first_step());
    let path = std::env::temp_dir().join(format!("bench-edit-{}.glsl", std::process::id()));
    std::fs::write(&path, edited)?;
    let outcome = lab.set_fragment_shader(gl, &path);
    let _ = std::fs::remove_file(&path);
    if !matches!(outcome, Some(Reload::Loaded(_))) {
        bail!("the edited shader did not build: {:?}", lab.messages);
    }
    bench_first_frame_after_edit(&mut lab, gl, &target);
    bench_frames_after_edit(&mut lab, gl, &target);
    Ok(())
}
