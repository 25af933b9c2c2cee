//! Settings: a saved file loads back to the same scene, partial files and `--set` change
//! only what they name, and mistakes are errors that name the key.

use std::fs;

use common::Options;
use lab_render::headless::HeadlessContext;
use lab_render::Lab;
use lab_scene::settings_file;
use tests::{render_srgb, scratch_dir, step};

#[test]
fn saved_settings_load_back_to_the_same_scene_and_pixels() {
    let context = HeadlessContext::new().unwrap();
    let dir = scratch_dir("settings_round_trip");
    let mut lab = Lab::new(&context.gl, step(9), &Options::with_size(96, 64)).unwrap();
    // A scene as a student might leave it.
    lab.settings.camera.yaw_deg = 40.0;
    lab.settings.light.pitch_deg = -20.0;
    lab.settings.light.yaw_speed = 15.0;
    lab.settings.ambient_colour_and_intensity = common::glam::Vec3::new(0.0, 0.2, 0.0);
    lab.settings
        .materials
        .get_mut("main_sphere")
        .unwrap()
        .specular_exponent = 300.0;
    lab.set_environment(&context.gl, "Debug").unwrap();
    let path = dir.join("scene.toml");
    settings_file::save(&lab.settings, &path).unwrap();
    let expected = render_srgb(&context, &mut lab, 96, 64).unwrap();

    let options = Options {
        settings: Some(path.clone()),
        ..Options::default()
    };
    let mut loaded = Lab::new(&context.gl, step(9), &options).unwrap();
    assert_eq!(loaded.settings, lab.settings);
    assert_eq!(
        render_srgb(&context, &mut loaded, 96, 64).unwrap(),
        expected,
        "same settings, same pixels"
    );
    let text = fs::read_to_string(&path).unwrap();
    assert!(
        text.contains("[materials.main_sphere]") && text.contains("environment = \"Debug\""),
        "{text}"
    );
}

#[test]
fn a_partial_file_and_set_change_only_what_they_name() {
    let context = HeadlessContext::new().unwrap();
    let dir = scratch_dir("settings_partial");
    let path = dir.join("partial.toml");
    fs::write(
        &path,
        "[camera]\nyaw_deg = 10\n\n[materials.inner_sphere]\nemissive = [0, 0, 1]\n",
    )
    .unwrap();
    let defaults = Lab::new(&context.gl, step(5), &Options::default())
        .unwrap()
        .settings;
    let options = Options {
        settings: Some(path),
        set: vec![
            "light.distance=0".into(),
            "material.main_sphere.specular_exponent=0".into(),
        ],
        ..Options::default()
    };
    let settings = Lab::new(&context.gl, step(5), &options).unwrap().settings;
    let mut expected = defaults.clone();
    expected.camera.yaw_deg = 10.0;
    expected.materials.get_mut("inner_sphere").unwrap().emissive = common::glam::Vec3::Z;
    expected.light.distance = 0.0;
    expected
        .materials
        .get_mut("main_sphere")
        .unwrap()
        .specular_exponent = 0.0;
    assert_eq!(settings, expected);
}

#[test]
fn mistakes_are_errors_that_name_the_key() {
    let context = HeadlessContext::new().unwrap();
    let dir = scratch_dir("settings_errors");
    let path = dir.join("typo.toml");
    fs::write(&path, "[light]\nditance = 2\n").unwrap();
    let cases = [
        (
            Options {
                settings: Some(path.clone()),
                ..Options::default()
            },
            "light.ditance",
        ),
        (
            Options {
                set: vec!["camera.yaw_deg=abc".into()],
                ..Options::default()
            },
            "camera.yaw_deg",
        ),
        (
            Options {
                set: vec!["material.gold.alpha=1".into()],
                ..Options::default()
            },
            "gold",
        ),
        (
            Options {
                set: vec!["size=[0, 10]".into()],
                ..Options::default()
            },
            "size 0x10",
        ),
        (
            Options {
                settings: Some(dir.join("missing.toml")),
                ..Options::default()
            },
            "missing.toml",
        ),
    ];
    for (options, named) in cases {
        let error = Lab::new(&context.gl, step(5), &options)
            .err()
            .expect("must fail");
        let message = format!("{error:#}");
        assert!(message.contains(named), "`{named}` not named in: {message}");
    }
}
