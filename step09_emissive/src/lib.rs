//! 9. Emissive materials: Emitted light added; the inner sphere glows.

use common::glam::{Mat3, Vec3};
use common::glow;
use common::{shader_path, Frame, Settings, Step, TU_ENV_MAP};

pub fn step() -> Step {
    Step {
        set_uniforms: bind_environment_map,
        adjust_defaults: glowing_inner_sphere,
        ..Step::new(
            "step09_emissive",
            "9. Emissive materials",
            shader_path!("shaders/fragment.glsl"),
        )
        .after(step08_envmap::step)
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

/// §9: give the inner sphere an emissive colour, as in the lab's picture.
fn glowing_inner_sphere(settings: &mut Settings) {
    if let Some(inner_sphere) = settings.materials.get_mut("inner_sphere") {
        inner_sphere.emissive = Vec3::new(0.9, 0.45, 0.1);
    }
}
