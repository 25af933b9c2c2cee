//! Where the start-up time goes: the pieces of `Lab::new` and the first frame, timed one
//! by one in a process that has no GL context yet (so loading the driver is counted),
//! each followed by `glFinish` so GL work is charged to the piece that caused it.
//! A profile by stopwatch, to read beside `perf`.

use std::path::Path;
use std::time::Instant;

use anyhow::Result;
use common::glow::{self, HasContext};
use common::Options;
use lab_render::headless::{HeadlessContext, RenderTarget, TargetFormat};
use lab_render::light_sphere::LightSphere;
use lab_render::model::Model;
use lab_render::texture::{self, ColourSpace};
use lab_render::Lab;
use lab_testkit::load_program;

use super::frame::{HEIGHT, WIDTH};
use super::stats::thread_cpu_ns;

struct Stopwatch {
    phases: Vec<(String, f64)>,
    clock: Instant,
}

impl Stopwatch {
    /// Ends a piece: waits for the GL work it queued (if given), notes its time.
    fn lap(&mut self, what: &str, gl: Option<&glow::Context>) {
        if let Some(gl) = gl {
            // SAFETY: glFinish takes no arguments; the context is current on this thread.
            unsafe { gl.finish() };
        }
        let ms = self.clock.elapsed().as_secs_f64() * 1000.0;
        self.phases.push((what.to_string(), ms));
        self.clock = Instant::now();
    }
}

/// (what, ms) in the order they happen.
pub fn measure(cube_map: &Path) -> Result<Vec<(String, f64)>> {
    let mut watch = Stopwatch {
        phases: Vec::new(),
        clock: Instant::now(),
    };
    let context = HeadlessContext::new()?;
    let gl = &context.gl;
    watch.lap("EGL device context (loads the driver)", Some(gl));
    let model = Model::load(gl, &lab_scene::assets::default_model_path())?;
    watch.lap("shader ball: OBJ + its texture", Some(gl));
    let step = all_steps::step(9);
    let program = load_program(
        gl,
        &lab_render::shader::vertex_shader_path(),
        &step.fragment_shader,
    )?;
    watch.lap("step 9 program: compile + link", Some(gl));
    let cube = texture::load_cube_map(gl, cube_map)?;
    watch.lap("cube map: `load_cube_map`, all of it", Some(gl));

    // The cube map's parts on their own (they overlap in `load_cube_map`).
    let faces = lab_render::texture::read_cube_faces(cube_map)?;
    watch.lap(
        "  of which: decoding the six faces (a thread per core)",
        None,
    );
    let cpu = thread_cpu_ns();
    for face in faces {
        drop(texture::with_mip_levels(face, ColourSpace::Srgb));
    }
    watch.lap(
        "  of which: the mip levels (six faces on one thread, CPU ms)",
        None,
    );
    watch.phases.last_mut().unwrap().1 = (thread_cpu_ns() - cpu) as f64 / 1e6;
    let light = LightSphere::new(gl)?;
    watch.lap("light sphere", Some(gl));
    drop((cube, program, model, light));

    // The real thing, and the first frame.
    let options = Options {
        envmap: Some(cube_map.display().to_string()),
        ..Options::with_size(WIDTH, HEIGHT)
    };
    watch.clock = Instant::now();
    let mut lab = Lab::new(gl, all_steps::step(9), &options)?;
    watch.lap("`Lab::new`: the above together", Some(gl));
    let target = RenderTarget::new(gl, WIDTH, HEIGHT, TargetFormat::Srgb8)?;
    target.bind(gl);
    lab.render(gl, target.viewport());
    watch.lap(
        "first frame (llvmpipe compiles the shader variants)",
        Some(gl),
    );
    lab.render(gl, target.viewport());
    watch.lap("second frame", Some(gl));
    let image = target.read_rgb8(gl);
    watch.lap("read back (`--screenshot`)", None);
    image.save(cube_map.with_file_name("phases.png"))?;
    watch.lap("PNG write (`--screenshot`)", None);
    Ok(watch.phases)
}
