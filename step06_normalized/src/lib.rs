//! 6. Normalizing the Blinn-Phong BRDF: The highlight's brightness scales with its tightness.

use common::{shader_path, Step};

pub fn step() -> Step {
    Step::new(
        "step06_normalized",
        "6. Normalizing the Blinn-Phong BRDF",
        shader_path!("shaders/fragment.glsl"),
    )
    .after(step05_specular::step)
}
