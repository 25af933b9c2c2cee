//! 8. Mirror reflection: Reflections of the environment cube map, in world space.

use common::glam::Mat3;
use common::glow;
use common::{shader_path, Frame, Step, TU_ENV_MAP};

pub fn step() -> Step {
    Step {
        set_uniforms: bind_environment_map,
        ..Step::new(
            "step08_envmap",
            "8. Mirror reflection",
            shader_path!("shaders/fragment.glsl"),
        )
        .after(step07_fresnel::step)
    }
}

/// §8: the cube map on its own texture unit, and the rotation from view space back to
/// the world space the environment is defined in.
fn bind_environment_map(frame: &mut Frame) {
    frame.set_uniform("environmentCubeTexture", TU_ENV_MAP as i32);
    frame.bind_texture(TU_ENV_MAP, glow::TEXTURE_CUBE_MAP, frame.environment_map);
    let view_to_world = Mat3::from_mat4(frame.world_to_view).inverse();
    frame.set_uniform("viewToWorldRotationTransform", view_to_world);
}
