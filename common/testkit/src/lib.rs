//! For the workspace's tests and tools (`xtask`), not for a step: the test hooks'
//! watchers, and the few helpers the tests and the bench share. The lab's own crates are
//! used directly; nothing here names them again.

mod watch;

pub use watch::{watch_from_environment, widget_lines};

use std::path::Path;
use std::sync::Arc;

use anyhow::Result;

use lab_render::shader::{build_program, read_source, Program};

/// llvmpipe's quicker, less optimised shader compiles (LLVM -O0, 128-bit vectors): a
/// saved shader shows sooner and every frame costs more. The window keeps the driver's
/// defaults; a student may set these (README), and the bench and a test use them. Other
/// drivers ignore both; llvmpipe reads them once, when it loads.
pub const QUICK_SHADER_COMPILES: [(&str, &str); 2] =
    [("GALLIVM_PERF", "nopt"), ("LP_NATIVE_VECTOR_WIDTH", "128")];

/// Builds a program from a vertex and a fragment shader file.
pub fn load_program(gl: &Arc<glow::Context>, vertex: &Path, fragment: &Path) -> Result<Program> {
    let vertex_source = read_source(vertex)?;
    let fragment_source = read_source(fragment)?;
    build_program(gl, (vertex, &vertex_source), (fragment, &fragment_source))
}
