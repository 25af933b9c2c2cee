//! The scene state a student changes: camera, light, ambient, environment, materials.
//! Defaults are the original program's; distances are scaled to the model.

use std::collections::BTreeMap;
use std::path::PathBuf;

use glam::{Mat3, Mat4, Vec3};
use serde::{Deserialize, Serialize};

use crate::obj::Material;

pub const CLEAR_COLOUR: Vec3 = Vec3::new(0.05, 0.1, 0.05);
pub const FIELD_OF_VIEW_DEG: f32 = 45.0;
pub const NEAR: f32 = 0.1;
pub const FAR: f32 = 1500.0;

/// The 3D view's size in pixels unless `--size` or a settings file says otherwise.
pub const DEFAULT_SIZE: [u32; 2] = [960, 640];
/// The largest width or height `--size` and a settings file may ask for.
pub const MAX_SIDE: u32 = 16384;

/// Whether a size is one a frame can be rendered at; the message says the range.
pub fn check_size([width, height]: [u32; 2]) -> Result<(), String> {
    let range = 1..=MAX_SIDE;
    if range.contains(&width) && range.contains(&height) {
        Ok(())
    } else {
        Err(format!(
            "size {width}x{height} is out of range: each side must be 1 to {MAX_SIDE}"
        ))
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CameraSettings {
    pub yaw_deg: f32,
    pub pitch_deg: f32,
    pub distance: f32,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LightSettings {
    pub yaw_deg: f32,
    /// Animation speed, degrees per second.
    pub yaw_speed: f32,
    pub pitch_deg: f32,
    pub pitch_speed: f32,
    pub distance: f32,
    pub colour_and_intensity: Vec3,
}

/// The material values a student can edit; textures stay as loaded.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MaterialSettings {
    pub diffuse: Vec3,
    pub specular: Vec3,
    pub emissive: Vec3,
    pub specular_exponent: f32,
    pub alpha: f32,
}

impl From<&Material> for MaterialSettings {
    fn from(m: &Material) -> Self {
        MaterialSettings {
            diffuse: m.diffuse,
            specular: m.specular,
            emissive: m.emissive,
            specular_exponent: m.specular_exponent,
            alpha: m.alpha,
        }
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Settings {
    /// The OBJ file; none means the bundled shader ball.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub model: Option<PathBuf>,
    /// The fragment shader file; none means the step's own.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fragment_shader: Option<PathBuf>,
    /// Width and height of the 3D view (the window adds the UI panel to its left).
    pub size: [u32; 2],
    pub camera: CameraSettings,
    pub light: LightSettings,
    pub ambient_colour_and_intensity: Vec3,
    /// A bundled cube map's name (`Sky`, `Debug`, `None`) or a folder path.
    pub environment: String,
    /// By material name.
    pub materials: BTreeMap<String, MaterialSettings>,
}

impl Settings {
    /// The original program's defaults for a model with this bounding box and materials.
    pub fn for_model(aabb_min: Vec3, aabb_max: Vec3, materials: &[Material]) -> Settings {
        let centre = (aabb_min + aabb_max) * 0.5;
        let half_diagonal = crate::obj::bounding_radius(aabb_min, aabb_max);
        Settings {
            model: None,
            fragment_shader: None,
            size: DEFAULT_SIZE,
            camera: CameraSettings {
                yaw_deg: -25.0,
                pitch_deg: -35.0,
                distance: 3.1 * (centre - aabb_min).length(),
            },
            light: LightSettings {
                yaw_deg: 25.0,
                yaw_speed: 0.0,
                pitch_deg: -75.0,
                pitch_speed: 0.0,
                distance: 1.3 * half_diagonal,
                colour_and_intensity: Vec3::new(0.9, 0.9, 0.6),
            },
            ambient_colour_and_intensity: Vec3::splat(0.1),
            environment: "Sky".to_string(),
            materials: materials
                .iter()
                .map(|m| (m.name.clone(), MaterialSettings::from(m)))
                .collect(),
        }
    }

    /// Advances the light animation by `seconds`.
    pub fn animate(&mut self, seconds: f32) {
        self.light.yaw_deg = (self.light.yaw_deg + self.light.yaw_speed * seconds) % 360.0;
        self.light.pitch_deg = (self.light.pitch_deg + self.light.pitch_speed * seconds) % 360.0;
    }
}

/// `target + RotY(yaw)·RotX(pitch)·(0, 0, distance)`: the orbit both camera and light use.
pub fn orbit_position(target: Vec3, yaw_deg: f32, pitch_deg: f32, distance: f32) -> Vec3 {
    let rotation =
        Mat3::from_rotation_y(yaw_deg.to_radians()) * Mat3::from_rotation_x(pitch_deg.to_radians());
    target + rotation * Vec3::new(0.0, 0.0, distance)
}

impl CameraSettings {
    pub fn position(&self, target: Vec3) -> Vec3 {
        orbit_position(target, self.yaw_deg, self.pitch_deg, self.distance)
    }

    pub fn world_to_view(&self, target: Vec3) -> Mat4 {
        glam::camera::rh::view::look_at_mat4(self.position(target), target, Vec3::Y)
    }

    /// Left-drag: degrees per pixel, so the speed does not depend on the frame rate.
    pub fn orbit(&mut self, dx_pixels: f32, dy_pixels: f32) {
        const DEG_PER_PIXEL: f32 = 0.3;
        self.yaw_deg -= dx_pixels * DEG_PER_PIXEL;
        self.pitch_deg = (self.pitch_deg - dy_pixels * DEG_PER_PIXEL).clamp(-89.0, 89.0);
    }

    /// Right-drag: dragging down moves away; never closer than 1.
    pub fn zoom(&mut self, dy_pixels: f32) {
        self.distance = (self.distance * (1.0 + dy_pixels * 0.005)).max(1.0);
    }
}

impl LightSettings {
    pub fn position(&self, target: Vec3) -> Vec3 {
        orbit_position(target, self.yaw_deg, self.pitch_deg, self.distance)
    }
}

/// Perspective of the original program: 45° vertical, near 0.1, far 1500.
pub fn view_to_clip(aspect: f32) -> Mat4 {
    glam::camera::rh::proj::opengl::perspective(FIELD_OF_VIEW_DEG.to_radians(), aspect, NEAR, FAR)
}
