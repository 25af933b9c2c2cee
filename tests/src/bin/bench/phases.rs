//! Where the start-up time goes: the pieces of `Lab::new` and the first frame, timed one
//! by one in a process that has no GL context yet (so loading the driver is counted),
//! each followed by `glFinish` so GL work is charged to the piece that caused it.
//! A profile by stopwatch, to read beside `perf`.

use std::path::Path;
use std::time::Instant;

use anyhow::Result;
use common::glow::{self, HasContext};
use common::headless::{HeadlessContext, RenderTarget, TargetFormat};
use common::light_sphere::LightSphere;
use common::model::Model;
use common::shader::load_program;
use common::texture::{self, ColourSpace};
use common::{lab, Lab, Options};

use crate::stats::thread_cpu_ns;

/// (what, ms) in the order they happen.
pub fn measure(cube_map: &Path) -> Result<Vec<(String, f64)>> {
    let mut phases = Vec::new();
    let mut clock = Instant::now();
    let mut lap = |what: &str, gl: Option<&glow::Context>| {
        if let Some(gl) = gl {
            unsafe { gl.finish() };
        }
        phases.push((what.to_string(), clock.elapsed().as_secs_f64() * 1000.0));
        clock = Instant::now();
    };
    let context = HeadlessContext::new()?;
    let gl = &context.gl;
    lap("EGL device context (loads the driver)", Some(gl));
    let model = Model::load(gl, &lab::default_model_path())?;
    lap("shader ball: OBJ + its texture", Some(gl));
    let step = tests::step(9);
    let program = load_program(gl, &lab::vertex_shader_path(), &step.fragment_shader)?;
    lap("step 9 program: compile + link", Some(gl));
    let cube = texture::load_cube_map(gl, cube_map)?;
    lap("cube map: `load_cube_map`, all of it", Some(gl));
    let light = LightSphere::new(gl)?;
    lap("light sphere", Some(gl));
    unsafe {
        gl.delete_texture(cube);
        program.delete(gl);
        model.delete(gl);
        light.delete(gl);
    }

    // The cube map's parts on their own (they overlap in `load_cube_map`).
    let faces = texture::read_cube_faces(cube_map)?;
    lap(
        "  of which: decoding the six faces (on a thread per core)",
        None,
    );
    let cpu = thread_cpu_ns();
    for face in faces {
        drop(texture::with_mip_levels(face, ColourSpace::Srgb));
    }
    let mips = (thread_cpu_ns() - cpu) as f64 / 1e6;
    lap(
        "  of which: making the mip levels (all six faces on one thread)",
        None,
    );
    phases.last_mut().unwrap().1 = mips; // CPU time, the same on a busy machine

    // The real thing, and the first frame.
    let options = Options {
        envmap: Some(cube_map.display().to_string()),
        ..Options::with_size(crate::frame::WIDTH, crate::frame::HEIGHT)
    };
    clock = Instant::now();
    let mut lab = Lab::new(gl, tests::step(9), &options)?;
    unsafe { gl.finish() };
    let all = clock.elapsed().as_secs_f64() * 1000.0;
    phases.push(("`Lab::new`: the above together".into(), all));
    clock = Instant::now();
    let target = RenderTarget::new(
        gl,
        crate::frame::WIDTH,
        crate::frame::HEIGHT,
        TargetFormat::Srgb8,
    )?;
    target.bind(gl);
    lab.render(gl, target.viewport());
    let mut lap = |what: &str, gl: Option<&glow::Context>| {
        if let Some(gl) = gl {
            unsafe { gl.finish() };
        }
        phases.push((what.to_string(), clock.elapsed().as_secs_f64() * 1000.0));
        clock = Instant::now();
    };
    lap(
        "first frame (llvmpipe compiles the shader variants)",
        Some(gl),
    );
    lab.render(gl, target.viewport());
    lap("second frame", Some(gl));
    let image = target.read_rgb8(gl);
    lap("read back (`--screenshot`)", None);
    image.save(cube_map.with_file_name("phases.png"))?;
    lap("PNG write (`--screenshot`)", None);
    lab.delete(gl);
    target.delete(gl);
    Ok(phases)
}
