//! 3. Diffuse Lambertian reflection: Incoming light times the diffuse reflectance.

use common::{shader_path, Step};

pub fn step() -> Step {
    Step::new(
        "step03_lambert",
        "3. Diffuse Lambertian reflection",
        shader_path!("shaders/fragment.glsl"),
    )
    .after(step02_incoming::step)
}
