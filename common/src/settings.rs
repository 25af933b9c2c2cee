//! The scene state a student changes: camera, light, ambient, environment, materials.
//! Defaults are the original program's; distances are scaled to the model.

use std::collections::BTreeMap;
use std::path::PathBuf;

use glam::{Mat3, Mat4, Vec3};
use serde::{Deserialize, Serialize};
use toml::Value;

use crate::obj::Material;

mod ranges;
pub use ranges::{clamp, clamp_to, range_of, Clamped, MAX_SPECULAR_EXPONENT, NEAREST_CAMERA};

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
    /// The model's size ([`crate::obj::bounding_radius`]), which the camera's nearest
    /// distance follows; not a setting, so not saved.
    #[serde(skip)]
    pub model_radius: f32,
}

/// A key as TOML writes it: bare when it can be, else quoted (`"Material.001"`).
pub fn quoted_key(name: &str) -> String {
    let bare = |c: char| c.is_ascii_alphanumeric() || c == '_' || c == '-';
    if !name.is_empty() && name.chars().all(bare) {
        name.to_string()
    } else {
        Value::String(name.to_string()).to_string()
    }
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
            model_radius: half_diagonal,
        }
    }

    /// Advances the light animation by `seconds`.
    pub fn animate(&mut self, seconds: f32) {
        self.light.yaw_deg = (self.light.yaw_deg + self.light.yaw_speed * seconds) % 360.0;
        self.light.pitch_deg = (self.light.pitch_deg + self.light.pitch_speed * seconds) % 360.0;
    }
}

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

    pub fn world_to_view(&self, target: Vec3) -> Mat4 {
        glam::camera::rh::view::look_at_mat4(self.position(), target, Vec3::Y)
    }

    /// Left-drag, in the original's directions: right increases yaw, down increases
    /// pitch. Degrees per pixel, so the speed does not depend on the frame rate.
    pub fn orbit(&mut self, dx_pixels: f32, dy_pixels: f32) {
        const DEG_PER_PIXEL: f32 = 0.3;
        self.yaw_deg += dx_pixels * DEG_PER_PIXEL;
        self.pitch_deg = (self.pitch_deg + dy_pixels * DEG_PER_PIXEL).clamp(-89.0, 89.0);
    }

    /// Right-drag: dragging down moves away; never closer than 1 (see
    /// [`Settings::zoom_camera`] for a model smaller than that).
    pub fn zoom(&mut self, dy_pixels: f32) {
        self.distance = (self.distance * (1.0 + dy_pixels * 0.005)).max(1.0);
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

/// The largest distance or value a setting may have: beyond it the frame's arithmetic
/// overflows to infinity and draws nothing.
pub const LARGEST_VALUE: f32 = 1e15;

impl Settings {
    /// The first setting that cannot be drawn, by its key: a number that is not finite
    /// or is beyond [`LARGEST_VALUE`], or a camera distance that is not above 0.
    pub fn check(&self) -> Result<(), String> {
        self.check_finite()?;
        for (key, value) in self.numbers() {
            if value.abs() > LARGEST_VALUE {
                return Err(format!(
                    "`{key}` = {value} is too large: at most {LARGEST_VALUE:e} in size"
                ));
            }
        }
        if self.camera.distance <= 0.0 {
            return Err(format!(
                "`camera.distance` must be above 0, not {}: the camera cannot be at the centre",
                self.camera.distance
            ));
        }
        Ok(())
    }

    /// The first setting that is not a finite number, by its key (no range can be
    /// clamped to for those).
    pub fn check_finite(&self) -> Result<(), String> {
        match self.numbers().into_iter().find(|(_, v)| !v.is_finite()) {
            Some((key, value)) => Err(format!("`{key}` must be a finite number, not {value}")),
            None => Ok(()),
        }
    }

    /// Every number setting with its key, a colour's components each with the colour's.
    fn numbers(&self) -> Vec<(String, f32)> {
        let c = &self.camera;
        let l = &self.light;
        let numbers = vec![
            ("camera.yaw_deg", c.yaw_deg),
            ("camera.pitch_deg", c.pitch_deg),
            ("camera.distance", c.distance),
            ("light.yaw_deg", l.yaw_deg),
            ("light.yaw_speed", l.yaw_speed),
            ("light.pitch_deg", l.pitch_deg),
            ("light.pitch_speed", l.pitch_speed),
            ("light.distance", l.distance),
        ];
        let mut keys = Vec::new();
        let colours = [
            (
                "light.colour_and_intensity".to_string(),
                l.colour_and_intensity,
            ),
            (
                "ambient_colour_and_intensity".to_string(),
                self.ambient_colour_and_intensity,
            ),
        ];
        let mut vectors: Vec<(String, Vec3)> = colours.to_vec();
        for (name, m) in &self.materials {
            let name = quoted_key(name);
            vectors.push((format!("materials.{name}.diffuse"), m.diffuse));
            vectors.push((format!("materials.{name}.specular"), m.specular));
            vectors.push((format!("materials.{name}.emissive"), m.emissive));
            keys.push((
                format!("materials.{name}.specular_exponent"),
                m.specular_exponent,
            ));
            keys.push((format!("materials.{name}.alpha"), m.alpha));
        }
        for (key, v) in &vectors {
            keys.extend([v.x, v.y, v.z].map(|c| (key.clone(), c)));
        }
        let mut numbers: Vec<(String, f32)> = numbers
            .into_iter()
            .map(|(k, v)| (k.to_string(), v))
            .collect();
        numbers.extend(keys);
        numbers
    }
}

#[cfg(test)]
// The original program's numbers are quoted with the digits it printed.
#[allow(clippy::excessive_precision)]
mod tests {
    use super::*;
    use glam::Vec4;

    // The numbers the original program computes for the lab's house (docs/conventions.md).
    const CENTRE: Vec3 = Vec3::new(0.0, 5.18284, 0.3108755);

    fn assert_near(got: Vec3, want: Vec3) {
        assert!(
            (got - want).abs().max_element() < 1e-4,
            "got {got}, want {want}"
        );
    }

    #[test]
    fn lab_rotations_are_the_original_ones() {
        let y = lab_rotation_y(30.0);
        let (s, c) = 30f32.to_radians().sin_cos();
        assert_near(y.row(0), Vec3::new(c, 0.0, -s));
        assert_near(y.row(2), Vec3::new(s, 0.0, c));
        let x = lab_rotation_x(30.0);
        assert_near(x.row(1), Vec3::new(0.0, c, -s));
        assert_near(x.row(2), Vec3::new(0.0, s, c));
    }

    #[test]
    fn camera_is_where_the_original_puts_it() {
        let camera = CameraSettings {
            yaw_deg: -25.0,
            pitch_deg: -35.0,
            distance: 56.178_757,
        };
        assert_near(
            camera.position(),
            Vec3::new(19.448446, 32.222811, 41.707327),
        );
        let view = camera.world_to_view(CENTRE);
        let rows = [
            Vec4::new(0.905090, 0.0, -0.425220, 0.132190),
            Vec4::new(-0.216401, 0.860817, -0.460614, -4.318281),
            Vec4::new(0.366036, 0.508915, 0.779117, -56.012389),
            Vec4::new(0.0, 0.0, 0.0, 1.0),
        ];
        for (i, want) in rows.into_iter().enumerate() {
            let got = view.row(i);
            assert!(
                (got - want).abs().max_element() < 1e-4,
                "row {i}: got {got}, want {want}"
            );
        }
    }

    #[test]
    fn light_is_where_the_original_puts_it() {
        let light = LightSettings {
            yaw_deg: 25.0,
            yaw_speed: 0.0,
            pitch_deg: -75.0,
            pitch_speed: 0.0,
            distance: 250.0,
            colour_and_intensity: Vec3::ONE,
        };
        assert_near(
            light.position(CENTRE),
            Vec3::new(-27.345414, 246.664297, 58.953305),
        );
    }

    #[test]
    fn dragging_right_and_down_increases_yaw_and_pitch() {
        let mut camera = CameraSettings {
            yaw_deg: -25.0,
            pitch_deg: -35.0,
            distance: 5.0,
        };
        camera.orbit(10.0, 20.0);
        assert_eq!((camera.yaw_deg, camera.pitch_deg), (-22.0, -29.0));
        camera.orbit(0.0, 1000.0);
        assert_eq!(camera.pitch_deg, 89.0);
    }
}
