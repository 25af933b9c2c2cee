//! The camera's and the light's maths, as the original program's (docs/conventions.md):
//! the lab's own rotations, the orbit about the origin, the perspective and its planes.

use glam::{Mat3, Mat4, Vec3};

use crate::limits::range_of;
use crate::settings::{CameraSettings, LightSettings};

pub const FIELD_OF_VIEW_DEG: f32 = 45.0;
pub const NEAR: f32 = 0.1;
pub const FAR: f32 = 1500.0;

/// The lab's rotation about Y (`make_rotation_y` in the original `lab_utils.py`): rows
/// [cos a, 0, −sin a], [0, 1, 0], [sin a, 0, cos a]. This is the inverse of glam's
/// `Mat3::from_rotation_y(a)`; glam's would show the lab's numbers mirrored left–right.
pub fn lab_rotation_y(angle_deg: f32) -> Mat3 {
    let (sin, cos) = angle_deg.to_radians().sin_cos();
    Mat3::from_cols(Vec3::new(cos, 0.0, sin), Vec3::Y, Vec3::new(-sin, 0.0, cos))
}

/// The lab's rotation about X (`make_rotation_x`): rows [1, 0, 0], [0, cos a, −sin a],
/// [0, sin a, cos a], which is glam's `Mat3::from_rotation_x(a)`.
pub fn lab_rotation_x(angle_deg: f32) -> Mat3 {
    Mat3::from_rotation_x(angle_deg.to_radians())
}

/// `RotY(yaw)·RotX(pitch)·(0, 0, distance)` with the lab's rotations: the offset that
/// both the camera and the light are placed at.
pub fn orbit_offset(yaw_deg: f32, pitch_deg: f32, distance: f32) -> Vec3 {
    lab_rotation_y(yaw_deg) * lab_rotation_x(pitch_deg) * Vec3::new(0.0, 0.0, distance)
}

impl CameraSettings {
    /// As in the original program, the camera orbits the world origin (not the model's
    /// centre) and looks at the centre.
    pub fn position(&self) -> Vec3 {
        orbit_offset(self.yaw_deg, self.pitch_deg, self.distance)
    }

    /// The near and far planes the lab draws a model of this centre and radius with
    /// ([`near_far`]); the reference is handed the same.
    pub fn planes(&self, centre: Vec3, radius: f32) -> (f32, f32) {
        near_far(radius, (self.position() - centre).length())
    }

    pub fn world_to_view(&self, target: Vec3) -> Mat4 {
        glam::camera::rh::view::look_at_mat4(self.position(), target, Vec3::Y)
    }

    /// Left-drag, in the original's directions: right increases yaw, down increases
    /// pitch. Degrees per pixel, so the speed does not depend on the frame rate. The
    /// pitch stays in its range ([`range_of`], the panel's and a file's too).
    pub fn orbit(&mut self, dx_pixels: f32, dy_pixels: f32) {
        const DEG_PER_PIXEL: f32 = 0.3;
        self.yaw_deg += dx_pixels * DEG_PER_PIXEL;
        let pitch = range_of("camera.pitch_deg");
        self.pitch_deg =
            (self.pitch_deg + dy_pixels * DEG_PER_PIXEL).clamp(*pitch.start(), *pitch.end());
    }
}

impl LightSettings {
    /// Unlike the camera, the light orbits the model's centre.
    pub fn position(&self, centre: Vec3) -> Vec3 {
        centre + orbit_offset(self.yaw_deg, self.pitch_deg, self.distance)
    }
}

/// Perspective of the original program: 45° vertical, near 0.1, far 1500.
pub fn view_to_clip(aspect: f32) -> Mat4 {
    view_to_clip_between(aspect, (NEAR, FAR))
}

/// The same perspective between other planes, those of [`near_far`].
pub fn view_to_clip_between(aspect: f32, (near, far): (f32, f32)) -> Mat4 {
    glam::camera::rh::proj::opengl::perspective(FIELD_OF_VIEW_DEG.to_radians(), aspect, near, far)
}

/// Near and far planes for a model of this radius whose centre is this far from the
/// camera: the
/// original's 0.1 and 1500 while the model's farthest point lies between 1 and 1500
/// (the lab's models), else planes scaled to the model with the same ratio, so that a
/// model in millimetres or kilometres is not clipped away whole.
pub fn near_far(model_radius: f32, centre_distance: f32) -> (f32, f32) {
    let farthest = centre_distance.abs() + model_radius.abs();
    if !farthest.is_finite() || farthest <= 0.0 || (1.0..=FAR).contains(&farthest) {
        return (NEAR, FAR);
    }
    let far = 2.0 * farthest;
    (far * (NEAR / FAR), far)
}
