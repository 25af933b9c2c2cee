//! For the workspace's tests and tools (`xtask`), not for a step: the benchmark's frame
//! marks and the pieces the tests and the bench take apart. A step needs none of this.

mod watch;

pub use watch::{watch_from_environment, widget_lines};

use std::path::Path;
use std::sync::Arc;

use anyhow::Result;

use lab_render::model::Model;
use lab_render::reload::ShaderReloader;
use lab_render::shader::{build_program, read_source, Program};

/// llvmpipe's quicker, less optimised shader compiles (LLVM -O0, 128-bit vectors): a
/// saved shader shows sooner and every frame costs more. The window keeps the driver's
/// defaults; a student may set these (README), and the bench and a test use them. Other
/// drivers ignore both; llvmpipe reads them once, when it loads.
pub const QUICK_SHADER_COMPILES: [(&str, &str); 2] =
    [("GALLIVM_PERF", "nopt"), ("LP_NATIVE_VECTOR_WIDTH", "128")];

/// The light sphere's vertex and fragment shader sources, for the bench's bare loop.
pub const LIGHT_SPHERE_SHADERS: [&str; 2] = [
    lab_render::light_sphere::VERTEX_SHADER,
    lab_render::light_sphere::FRAGMENT_SHADER,
];

/// The panel's width in logical pixels, left of the 3D view.
pub use lab_window::ui::PANEL_WIDTH;
/// The window's pinned pixel: its reference thread and its GPU read, for the tests
/// and the bench's `probe` rows.
pub use lab_window::window::pinned::{Answer, GpuPixel, ReferenceWorker, Request};
/// The window's GL setup (the same config, context and swap interval), for the bench's
/// bare window loop; `glutin_winit::ApiPreference::PreferEgl` asks for EGL even on X11.
pub use lab_window::window::{create_window, GlWindowParts};
pub use {glutin, glutin_winit, winit};

/// The six faces of a cube-map folder, decoded and checked, without GL.
pub fn read_cube_faces(folder: &Path) -> Result<Vec<image::RgbaImage>> {
    lab_render::texture::read_cube_faces(folder)
}

/// Builds a program from a vertex and a fragment shader file.
pub fn load_program(gl: &Arc<glow::Context>, vertex: &Path, fragment: &Path) -> Result<Program> {
    let vertex_source = read_source(vertex)?;
    let fragment_source = read_source(fragment)?;
    build_program(gl, (vertex, &vertex_source), (fragment, &fragment_source))
}

/// How many builds the reloader has tried (a failing text is tried once).
pub fn reload_attempts(reloader: &ShaderReloader) -> usize {
    reloader.attempts
}

/// The vertex array a model's chunks draw from, for replaying its draws.
pub fn vertex_array(model: &Model) -> glow::VertexArray {
    *model.mesh.vertex_array
}

/// Where exercise mode keeps its files: what the lab itself calls in `common::exercise`,
/// for the tests of it.
pub mod exercise {
    use std::path::{Path, PathBuf};

    use anyhow::Result;

    use lab_render::Step;

    /// The environment variable that moves the exercises folder.
    pub const EXERCISES_VARIABLE: &str = lab_check::exercise::EXERCISES_VARIABLE;

    /// Where a step's exercise file is.
    pub fn exercise_path(step: &Step) -> PathBuf {
        lab_check::exercise::exercise_path(step)
    }

    /// The lab's template shader, where step 1's exercise starts.
    pub fn template_path() -> PathBuf {
        lab_check::exercise::template_path()
    }

    /// `--exercise` with the exercise file at `path`: made unless it exists.
    pub fn start_at(step: &Step, path: &Path) -> Result<()> {
        lab_check::exercise::start_at(step, path)
    }

    /// The report folder `--check` writes into when none is given.
    pub fn default_report_dir(step: &Step, shader: &Path) -> PathBuf {
        lab_check::exercise::default_report_dir(step, shader)
    }
}
