//! The scene state a student changes: camera, light, ambient, environment, materials.
//! Defaults are the original program's; distances are scaled to the model.

use std::collections::BTreeMap;
use std::path::PathBuf;

use glam::Vec3;
use serde::{Deserialize, Serialize};

use crate::obj::Material;

mod ranges;
pub use crate::camera::{
    lab_rotation_x, lab_rotation_y, near_far, orbit_offset, view_to_clip, view_to_clip_between,
    FAR, FIELD_OF_VIEW_DEG, NEAR,
};
pub use crate::limits::{
    clamp, clamp_to, quoted_key, range_of, Clamped, LARGEST_VALUE, MAX_SPECULAR_EXPONENT,
    NEAREST_CAMERA,
};

pub const CLEAR_COLOUR: Vec3 = Vec3::new(0.05, 0.1, 0.05);

/// The 3D view's size in pixels unless `--size` or a settings file says otherwise.
pub const DEFAULT_SIZE: [u32; 2] = [960, 640];
/// The largest width or height `--size` and a settings file may ask for: what every
/// render at that size can do. A `--screenshot` also counts its NaN pixels on a float
/// frame (16 bytes a pixel on the driver, and again when read back), so the side is
/// where that frame is 1 GiB, not the driver's largest target, whose float frame would
/// be 4 GiB twice over.
pub const MAX_SIDE: u32 = 8192;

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
    /// The model's size (`obj::bounding_radius`), which the camera's nearest
    /// distance follows; not a setting, so not saved.
    #[serde(skip)]
    pub model_radius: f32,
}

impl Settings {
    /// The original program's defaults for a model with this bounding box and materials.
    pub fn for_model(aabb_min: Vec3, aabb_max: Vec3, materials: &[Material]) -> Settings {
        let half_diagonal = crate::obj::bounding_radius(aabb_min, aabb_max);
        Settings {
            model: None,
            fragment_shader: None,
            size: DEFAULT_SIZE,
            camera: CameraSettings {
                yaw_deg: -25.0,
                pitch_deg: -35.0,
                distance: crate::obj::start_distance(half_diagonal),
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

impl Settings {
    /// The first setting that cannot be drawn, by its key: a number that is not finite
    /// or is beyond [`LARGEST_VALUE`], or a camera distance that is not above 0.
    pub fn validate(&self) -> Result<(), String> {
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
