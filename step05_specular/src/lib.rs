//! 5. Specular lighting, part 1: A Blinn-Phong highlight from the half vector.

use common::{shader_path, Step};

pub fn step() -> Step {
    Step::new(
        "step05_specular",
        "5. Specular lighting, part 1",
        shader_path!("shaders/fragment.glsl"),
    )
    .after(step04_ambient::step)
}
