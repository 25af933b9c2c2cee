//! The child's side of the check: builds the student's shader with the step's setup,
//! says `ready`, then renders each view into the folder the parent reads.

use std::path::Path;
use std::sync::Arc;

use anyhow::Result;

use super::super::check::{self, CHECK_SIZE};
use super::super::{views, worst_pixel};
use super::{frame_name, EXIT_COMPILE, EXIT_UNWRITABLE};
use lab_render::headless::{render_frame, HeadlessContext, TargetFormat};
use lab_render::lab::Lab;
use lab_render::step::Step;
use lab_scene::cli::Options;
use lab_scene::files;

/// The child's side: renders `shader` with the step's setup on every view into `dir`.
/// Returns the process's exit status.
pub fn serve(step: Step, shader: &Path, dir: &Path) -> i32 {
    let context = match HeadlessContext::new() {
        Ok(context) => context,
        Err(e) => {
            eprintln!("{e:#}");
            return 1;
        }
    };
    let gl = &context.gl;
    let options = Options {
        fragment_shader: Some(shader.to_path_buf()),
        ..Options::with_size(CHECK_SIZE[0], CHECK_SIZE[1])
    };
    // Before the lab builds it: a second build of the same source may come from the
    // driver's cache, with no log.
    for warning in compiler_warnings(gl, shader) {
        println!("warning {warning}");
    }
    let mut lab = match Lab::new(gl, step.clone(), &options) {
        Ok(lab) => lab,
        Err(e) => {
            eprintln!("{e:#}");
            return EXIT_COMPILE;
        }
    };
    // The driver compiles the shader's machine code at its first draw into each kind of
    // target: one pixel of each here, under the start-up's cap, so that a view's cap
    // measures its render and not the compiler on a busy machine.
    for format in [TargetFormat::Srgb8, TargetFormat::Float32] {
        drop(render_frame(gl, &mut lab, 1, 1, format));
    }
    println!("ready");
    let result = (|| -> Result<()> {
        let views = views::list(&step, &lab.defaults())?;
        for (i, view) in views.iter().enumerate() {
            let mut rendered = check::render_keeping_linear(
                gl,
                &mut lab,
                std::slice::from_ref(view),
                &mut [None],
            )?;
            let frame = rendered.frames.remove(0).remove(0);
            files::save_image(&frame, &dir.join(frame_name(i)))?;
            worst_pixel::write_linear(
                &rendered.linear[0][0],
                &dir.join(worst_pixel::linear_name(i)),
            )?;
            println!("view {i} {}", rendered.non_finite[0][0]);
        }
        Ok(())
    })();
    match result {
        Ok(()) => 0,
        Err(e) => {
            eprintln!("{e:#}");
            match e.downcast_ref::<files::WriteError>() {
                Some(_) => EXIT_UNWRITABLE,
                None => 1,
            }
        }
    }
}

/// The driver's warnings on compiling the fragment shader at `path` (the lab's build
/// keeps only errors), each `file:line: …`.
fn compiler_warnings(gl: &Arc<glow::Context>, path: &Path) -> Vec<String> {
    use glow::HasContext;
    let Ok(source) = lab_render::shader::read_source(path) else {
        return Vec::new();
    };
    // SAFETY: making a shader object on the current context has no other precondition.
    let Ok(shader) = (unsafe { gl.create_shader(glow::FRAGMENT_SHADER) }) else {
        return Vec::new();
    };
    // SAFETY: `shader` was made just above, and is deleted here once its log is read.
    let log = unsafe {
        gl.shader_source(shader, &source);
        gl.compile_shader(shader);
        let log = gl.get_shader_info_log(shader);
        gl.delete_shader(shader);
        log
    };
    (lab_render::shader::with_file_names(path, &log).lines())
        .filter(|line| line.contains("warning"))
        .map(str::to_string)
        .collect()
}
