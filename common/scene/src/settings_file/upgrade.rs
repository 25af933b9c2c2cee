//! Reading a version 1 settings file as the view it showed when it was saved.

use toml::{Table, Value};

use super::VERSION;
use crate::settings::orbit_offset;

/// The keys every file that *Save settings* or *Screenshot* wrote has.
const SAVED_KEYS: [&str; 6] = [
    "size",
    "camera",
    "light",
    "ambient_colour_and_intensity",
    "environment",
    "materials",
];

/// Converts a version 1 file (`version = 1`, or a complete saved file with no
/// `version`: only *Save settings* wrote those) to the current conventions, so that it
/// shows the view it showed when it was saved. A file written by hand with no `version`
/// is taken as it stands: the lab's numbers mean what the lab says. `centre` is the
/// model's centre. Returns a note for the user when it converted something.
pub fn upgrade(table: &mut Table, centre: glam::Vec3, source: &str) -> Option<String> {
    let old = match table.remove("version") {
        Some(Value::Integer(1)) => true,
        Some(_) => false,
        None => SAVED_KEYS.iter().all(|key| table.contains_key(*key)),
    };
    if !old {
        return None;
    }
    let mut changes = Vec::new();
    let number = |t: &Table, key: &str| {
        t.get(key)
            .and_then(|v| v.as_float().or(v.as_integer().map(|i| i as f64)))
    };
    if let Some(Value::Table(light)) = table.get_mut("light") {
        // The old Y rotation was the lab's about −yaw; the light kept its centre.
        for key in ["yaw_deg", "yaw_speed"] {
            if let Some(value) = number(light, key) {
                light.insert(key.into(), Value::Float(-value));
                changes.push(format!("light {key} {value} → {}", -value));
            }
        }
    }
    if let Some(Value::Table(camera)) = table.get_mut("camera") {
        if let (Some(yaw), Some(pitch), Some(distance)) = (
            number(camera, "yaw_deg"),
            number(camera, "pitch_deg"),
            number(camera, "distance"),
        ) {
            // The same camera position, now measured from the origin.
            let eye = centre + orbit_offset(-yaw as f32, pitch as f32, distance as f32);
            let new_distance = eye.length().max(1e-6);
            let new_pitch = (-eye.y / new_distance).clamp(-1.0, 1.0).asin().to_degrees();
            let new_yaw = (-eye.x).atan2(eye.z).to_degrees();
            camera.insert("yaw_deg".into(), Value::Float(new_yaw as f64));
            camera.insert("pitch_deg".into(), Value::Float(new_pitch as f64));
            camera.insert("distance".into(), Value::Float(new_distance as f64));
            changes.push(format!(
                "camera yaw {yaw:.1}° pitch {pitch:.1}° distance {distance:.3} → \
                 yaw {new_yaw:.1}° pitch {new_pitch:.1}° distance {new_distance:.3}"
            ));
        }
    }
    Some(format!(
        "note: {source} was saved before Shading Lab followed the lab's camera and light \
         conventions; converted so that it shows the same view ({}). Save it again to \
         update the file, or add `version = {VERSION}` to read its numbers as they stand.",
        changes.join("; ")
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::settings::Settings;
    use crate::settings_file::merge;
    use glam::{Mat3, Vec3};

    const CENTRE: Vec3 = Vec3::new(0.3, 1.1, -0.2);

    /// A complete file as *Save settings* wrote it before version 2.
    fn old_save() -> Table {
        let text = "size = [960, 640]\nambient_colour_and_intensity = [0.1, 0.1, 0.1]\n\
                    environment = \"Sky\"\n[materials]\n\
                    [camera]\nyaw_deg = -25.0\npitch_deg = -35.0\ndistance = 5.4\n\
                    [light]\nyaw_deg = 25.0\nyaw_speed = 10.0\npitch_deg = -75.0\n\
                    pitch_speed = 0.0\ndistance = 3.0\ncolour_and_intensity = [0.9, 0.9, 0.6]\n";
        toml::from_str(text).unwrap()
    }

    /// Where version 1 put an orbit: glam's rotations, about the centre.
    fn old_orbit(yaw: f32, pitch: f32, distance: f32) -> Vec3 {
        CENTRE
            + Mat3::from_rotation_y(yaw.to_radians())
                * Mat3::from_rotation_x(pitch.to_radians())
                * Vec3::new(0.0, 0.0, distance)
    }

    #[test]
    fn an_old_save_is_converted_to_show_the_same_view() {
        let mut table = old_save();
        let note = upgrade(&mut table, CENTRE, "old.toml").expect("converted");
        assert!(
            note.contains("old.toml") && note.contains("version = 2"),
            "{note}"
        );
        let defaults = Settings::for_model(Vec3::ZERO, Vec3::ONE, &[]);
        let settings = merge(&defaults, &table, "old.toml").unwrap();
        let eye = settings.camera.position();
        assert!(
            (eye - old_orbit(-25.0, -35.0, 5.4)).length() < 1e-4,
            "{eye}"
        );
        let light = settings.light.position(CENTRE);
        assert!(
            (light - old_orbit(25.0, -75.0, 3.0)).length() < 1e-4,
            "{light}"
        );
        assert_eq!(settings.light.yaw_speed, -10.0);
    }

    #[test]
    fn files_of_this_version_and_hand_written_ones_are_read_as_they_stand() {
        let mut current = old_save();
        current.insert("version".into(), Value::Integer(VERSION));
        assert!(upgrade(&mut current, CENTRE, "new.toml").is_none());
        assert_eq!(current["camera"]["yaw_deg"].as_float(), Some(-25.0));
        let mut by_hand: Table = toml::from_str("[camera]\nyaw_deg = -25\n").unwrap();
        assert!(upgrade(&mut by_hand, CENTRE, "hand.toml").is_none());
        let mut marked_old: Table = toml::from_str("version = 1\n[light]\nyaw_deg = 25\n").unwrap();
        assert!(upgrade(&mut marked_old, CENTRE, "marked.toml").is_some());
        assert_eq!(marked_old["light"]["yaw_deg"].as_float(), Some(-25.0));
    }
}
