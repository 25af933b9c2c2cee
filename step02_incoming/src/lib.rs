//! 2. Incoming direct light: The light arriving at each point: the cosine of the angle to the light.

use common::{shader_path, Step};

pub fn step() -> Step {
    Step::new(
        "step02_incoming",
        "2. Incoming direct light",
        shader_path!("shaders/fragment.glsl"),
    )
    .after(step01_basic::step)
}
