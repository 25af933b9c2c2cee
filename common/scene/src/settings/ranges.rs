//! The rule of [`crate::limits`] for one scene: a camera may come as near as a small
//! model's own size.

use std::ops::RangeInclusive;

use super::Settings;
use crate::limits::{clamp_to, range_of, Clamped, LARGEST_VALUE, NEAREST_CAMERA};

impl Settings {
    /// The range of a setting for this model: [`range_of`], but a camera may come as
    /// near as the model's own size when that is less than [`NEAREST_CAMERA`], so that
    /// a model in millimetres can still fill the view.
    pub fn range(&self, key: &str) -> RangeInclusive<f32> {
        match key {
            "camera.distance" => self.nearest_camera()..=LARGEST_VALUE,
            _ => range_of(key),
        }
    }

    /// The camera's nearest distance to the origin for this model.
    pub fn nearest_camera(&self) -> f32 {
        match self.model_radius {
            r if r > 0.0 && r < NEAREST_CAMERA => r,
            _ => NEAREST_CAMERA,
        }
    }

    /// The window's right-drag (dragging down moves away) and its wheel (a notch is
    /// 20 px of drag): the one zoom, never nearer than this model's
    /// [`Settings::nearest_camera`], which for a model smaller than 1 is nearer than 1.
    pub fn zoom_camera(&mut self, dy_pixels: f32) {
        let nearest = self.nearest_camera();
        let camera = &mut self.camera;
        camera.distance = (camera.distance * (1.0 + dy_pixels * 0.005)).max(nearest);
    }

    /// `value` within the range of `key` for this model, for the panel and every other
    /// way a value arrives.
    pub fn clamp(&self, key: &str, value: f32) -> Clamped {
        clamp_to(key, value, self.range(key))
    }

    /// Brings every value into its range. Returns a warning for each value that was not
    /// in it, naming its key.
    pub fn clamp_all(&mut self) -> Vec<String> {
        let mut warnings = Vec::new();
        let ranges = self.clone();
        let mut fix = |key: &str, value: &mut f32| {
            let clamped = ranges.clamp(key, *value);
            *value = clamped.value;
            warnings.extend(clamped.warning);
        };
        let c = &mut self.camera;
        fix("camera.yaw_deg", &mut c.yaw_deg);
        fix("camera.pitch_deg", &mut c.pitch_deg);
        fix("camera.distance", &mut c.distance);
        let l = &mut self.light;
        fix("light.yaw_deg", &mut l.yaw_deg);
        fix("light.yaw_speed", &mut l.yaw_speed);
        fix("light.pitch_deg", &mut l.pitch_deg);
        fix("light.pitch_speed", &mut l.pitch_speed);
        fix("light.distance", &mut l.distance);
        for value in l.colour_and_intensity.as_mut() {
            fix("light.colour_and_intensity", value);
        }
        for value in self.ambient_colour_and_intensity.as_mut() {
            fix("ambient_colour_and_intensity", value);
        }
        for (name, m) in &mut self.materials {
            let key = |field: &str| format!("materials.{}.{field}", super::quoted_key(name));
            for (field, colour) in [
                ("diffuse", &mut m.diffuse),
                ("specular", &mut m.specular),
                ("emissive", &mut m.emissive),
            ] {
                for value in colour.as_mut() {
                    fix(&key(field), value);
                }
            }
            fix(&key("specular_exponent"), &mut m.specular_exponent);
            fix(&key("alpha"), &mut m.alpha);
        }
        warnings
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::limits::clamp;
    use crate::obj::Material;
    use glam::Vec3;

    #[test]
    fn values_outside_the_panels_ranges_are_clamped_with_the_key_named() {
        let material = Material::with_defaults("Material.001");
        let mut settings = Settings::for_model(Vec3::ZERO, Vec3::ONE, &[material]);
        settings.camera.pitch_deg = 1e15;
        settings.light.colour_and_intensity.x = -5.0;
        let m = settings.materials.get_mut("Material.001").unwrap();
        m.specular_exponent = -3.0;
        m.alpha = -1.0;
        let warnings = settings.clamp_all();
        assert_eq!(warnings.len(), 4, "{warnings:?}");
        assert_eq!(settings.camera.pitch_deg, 89.0);
        assert_eq!(settings.light.colour_and_intensity.x, 0.0);
        let m = &settings.materials["Material.001"];
        assert_eq!((m.specular_exponent, m.alpha), (0.0, 0.0));
        assert!(
            warnings[0].contains("`camera.pitch_deg`") && warnings[0].contains("clamped to 89"),
            "{warnings:?}"
        );
        assert!(
            warnings
                .iter()
                .any(|w| w.contains("materials.\"Material.001\".alpha")),
            "{warnings:?}"
        );
        assert!(settings.clamp_all().is_empty(), "clamped values stay");
    }

    #[test]
    fn a_small_model_lets_the_camera_come_nearer() {
        let tiny = Settings::for_model(Vec3::ZERO, Vec3::splat(1e-3), &[]);
        let clamped = tiny.clamp("camera.distance", 0.002);
        assert_eq!((clamped.value, clamped.warning), (0.002, None));
        let mut lab = Settings::for_model(Vec3::splat(-3.0), Vec3::splat(3.0), &[]);
        assert_eq!(lab.clamp("camera.distance", 0.01).value, 1.0);
        lab.zoom_camera(-1e6);
        assert_eq!(lab.camera.distance, 1.0);
        let mut tiny = tiny;
        tiny.camera.distance = 0.002;
        tiny.zoom_camera(-100.0);
        assert!(tiny.camera.distance < 0.002 && tiny.camera.distance >= tiny.nearest_camera());
        assert!(clamp("camera.distance", f32::NAN).value.is_nan());
    }

    /// The start distance is the model's own (3.1 × its radius), so a model in
    /// millimetres opens as large as the lab's do; its range keeps it there.
    #[test]
    fn a_small_model_starts_at_its_own_distance_and_a_notch_brings_it_nearer() {
        let mut cube = Settings::for_model(Vec3::splat(-0.005), Vec3::splat(0.005), &[]);
        let start = cube.camera.distance;
        assert!((start - 3.1 * 0.005 * 3f32.sqrt()).abs() < 1e-6, "{start}");
        assert!(cube.clamp_all().is_empty());
        assert_eq!(cube.camera.distance, start, "nothing moves it to 1");
        cube.zoom_camera(-20.0);
        assert!((cube.camera.distance - 0.9 * start).abs() < 1e-7);
        cube.zoom_camera(1e6);
        assert!(cube.camera.distance > start);
    }
}
