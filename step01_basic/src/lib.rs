//! 1. The basic shader setup: The fragment colour is the material's diffuse reflectance.

use common::{shader_path, Step};

pub fn step() -> Step {
    Step::new(
        "step01_basic",
        "1. The basic shader setup",
        shader_path!("shaders/fragment.glsl"),
    )
}
