//! An f64 rasterizer with GL's conventions: the lab's camera (orbit, look-at, 45°
//! perspective) built here from the settings' numbers, pixel centres at (x + ½, y + ½),
//! back faces (clockwise on screen) culled, triangles clipped against the near and far
//! planes in clip space, GL's fill rule where a pixel centre lies on an edge, depth test
//! LEQUAL, and perspective-correct interpolation. [`cover`] says which triangle a pixel
//! centre sees, and which others the GPU may draw there instead.

use glam::{DMat3, DMat4, DVec2, DVec3, DVec4};

mod cover;
pub use cover::{candidates_at, hit_at, perspective_weights, rasterize, Candidates, Coverage, Hit};

/// `RotY(yaw)·RotX(pitch)·(0, 0, distance)` with the lab's own rotations (docs/conventions.md):
/// RotY has rows [cos, 0, −sin], [0, 1, 0], [sin, 0, cos]; RotX rows [1, 0, 0],
/// [0, cos, −sin], [0, sin, cos]. The camera sits at this offset from the world origin,
/// the light at this offset from the model's centre.
pub fn orbit_offset(yaw_deg: f64, pitch_deg: f64, distance: f64) -> DVec3 {
    let (yaw, pitch) = (yaw_deg.to_radians(), pitch_deg.to_radians());
    // RotX(pitch)·(0, 0, d) = (0, −d sin pitch, d cos pitch); then RotY(yaw).
    let (y, z) = (-distance * pitch.sin(), distance * pitch.cos());
    DVec3::new(-z * yaw.sin(), y, z * yaw.cos())
}

/// A right-handed look-at: the eye at the origin looking down −z, y up.
pub fn look_at(eye: DVec3, target: DVec3, up: DVec3) -> DMat4 {
    let forward = (target - eye).normalize();
    let side = forward.cross(up).normalize();
    let up = side.cross(forward);
    let rotation = DMat3::from_cols(side, up, -forward).transpose();
    let translation = -(rotation * eye);
    DMat4::from_cols(
        rotation.x_axis.extend(0.0),
        rotation.y_axis.extend(0.0),
        rotation.z_axis.extend(0.0),
        translation.extend(1.0),
    )
}

/// GL's perspective projection (clip z in [−w, w]).
pub fn perspective(fov_y_deg: f64, aspect: f64, near: f64, far: f64) -> DMat4 {
    let f = 1.0 / (fov_y_deg.to_radians() * 0.5).tan();
    DMat4::from_cols(
        DVec4::new(f / aspect, 0.0, 0.0, 0.0),
        DVec4::new(0.0, f, 0.0, 0.0),
        DVec4::new(0.0, 0.0, (far + near) / (near - far), -1.0),
        DVec4::new(0.0, 0.0, 2.0 * far * near / (near - far), 0.0),
    )
}

/// The inverse transpose of a matrix's upper 3×3: how it transforms normals.
pub fn normal_matrix(model_to_view: DMat4) -> DMat3 {
    DMat3::from_mat4(model_to_view).inverse().transpose()
}

/// A vertex after the vertex shader and the viewport transform, kept in homogeneous
/// form: a vertex behind the eye has no window position, but it still bounds the part
/// of its triangle in front of the eye.
#[derive(Clone, Copy, Debug)]
pub struct ScreenVertex {
    /// (x_window·w, y_window·w, w), window x to the right and y downwards (row 0 at the
    /// top) in pixels, w the clip w: the clip position under the viewport transform,
    /// before the division by w.
    pub homogeneous: DVec3,
    /// Clip z: the depth is z / w, clipped to [−1, 1].
    pub clip_z: f64,
}

impl ScreenVertex {
    /// A clip-space position in a `width`×`height` viewport.
    pub fn from_clip(clip: DVec4, width: u32, height: u32) -> ScreenVertex {
        let (half_width, half_height) = (width as f64 * 0.5, height as f64 * 0.5);
        ScreenVertex {
            homogeneous: DVec3::new(
                (clip.x + clip.w) * half_width,
                (clip.w - clip.y) * half_height,
                clip.w,
            ),
            clip_z: clip.z,
        }
    }

    /// The window position, if the vertex is in front of the eye's plane.
    pub fn window(&self) -> Option<DVec2> {
        let h = self.homogeneous;
        (h.z > 0.0).then(|| DVec2::new(h.x, h.y) / h.z)
    }
}
