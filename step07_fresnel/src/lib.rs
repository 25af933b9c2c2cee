//! 7. Fresnel reflection: Schlick's Fresnel term on the specular reflectance.

use common::{shader_path, Step};

pub fn step() -> Step {
    Step::new(
        "step07_fresnel",
        "7. Fresnel reflection",
        shader_path!("shaders/fragment.glsl"),
    )
    .after(step06_normalized::step)
}
