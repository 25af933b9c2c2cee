//! 4. Ambient light: A constant ambient light lifts the side away from the light.

use common::{shader_path, Step};

pub fn step() -> Step {
    Step::new(
        "step04_ambient",
        "4. Ambient light",
        shader_path!("shaders/fragment.glsl"),
    )
    .after(step03_lambert::step)
}
