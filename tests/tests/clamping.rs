//! One rule for a value, whichever way it arrives (a flag, `--set`, a settings file, an
//! MTL file): the panel's range, with a warning naming the flag, key or file and line,
//! and a frame with no NaN. Values from a model are blamed on the model, not on "the
//! command line".

use std::fs;

use common::Options;
use lab_render::headless::HeadlessContext;
use lab_render::Lab;
use lab_scene::settings::{self, Settings, CLEAR_COLOUR};
use tests::{render_float, scratch_dir, step, FloatImage};

fn options(set: &[&str]) -> Options {
    Options {
        set: set.iter().map(|s| s.to_string()).collect(),
        ..Options::with_size(64, 48)
    }
}

/// Pixels brighter than the clear colour: the model is lit, not black.
fn lit(image: &FloatImage) -> usize {
    (0..image.width * image.height)
        .filter(|i| {
            let rgb = image.rgb(i % image.width, i / image.width);
            rgb.max_element() > CLEAR_COLOUR.max_element() + 0.05
        })
        .count()
}

/// The value a case reads back from the settings.
type Value = fn(&Settings) -> f32;

fn joined(lab: &Lab) -> String {
    lab.messages.join("\n")
}

/// Each `--set` value on steps 5 and 6: read back as the panel's range makes it, with
/// a warning naming the flag and the key, and a frame with no NaN.
fn assert_clamped_with_a_warning(cases: &[(&str, Value, f32)]) {
    let context = HeadlessContext::new().unwrap();
    for &(set, value, expected) in cases {
        for step_number in [5, 6] {
            let mut lab = Lab::new(&context.gl, step(step_number), &options(&[set])).unwrap();
            assert_eq!(value(&lab.settings), expected, "--set {set}");
            let messages = joined(&lab);
            let key = set
                .split('=')
                .next()
                .unwrap()
                .replace("material.", "materials.");
            assert!(
                messages.contains(&format!("--set {set}"))
                    && messages.contains(&format!("`{key}`")),
                "--set {set}: {messages}"
            );
            let image = render_float(&context, &mut lab, 64, 48).unwrap();
            assert_eq!(
                image.non_finite_count(),
                0,
                "--set {set} on step {step_number}"
            );
        }
    }
}

#[test]
fn material_values_the_panel_never_allows_are_clamped_with_a_warning_naming_the_source() {
    // What a student types, and what the panel's range makes of it.
    assert_clamped_with_a_warning(&[
        (
            "material.main_sphere.specular_exponent=-1e15",
            |s| s.materials["main_sphere"].specular_exponent,
            0.0,
        ),
        (
            "material.main_sphere.specular_exponent=1e9",
            |s| s.materials["main_sphere"].specular_exponent,
            settings::MAX_SPECULAR_EXPONENT,
        ),
        (
            "material.main_sphere.alpha=-1",
            |s| s.materials["main_sphere"].alpha,
            0.0,
        ),
        (
            "material.main_sphere.diffuse=[-1, 0.5, 0.5]",
            |s| s.materials["main_sphere"].diffuse.x,
            0.0,
        ),
    ]);
}

#[test]
fn light_and_camera_values_the_panel_never_allows_are_clamped_with_a_warning() {
    assert_clamped_with_a_warning(&[
        (
            "light.colour_and_intensity=[-5, -5, -5]",
            |s| s.light.colour_and_intensity.x,
            0.0,
        ),
        (
            "ambient_colour_and_intensity=[-1, -1, -1]",
            |s| s.ambient_colour_and_intensity.y,
            0.0,
        ),
        ("camera.pitch_deg=1e15", |s| s.camera.pitch_deg, 89.0),
        ("camera.distance=0.01", |s| s.camera.distance, 1.0),
    ]);
}

#[test]
fn a_negative_specular_exponent_clamped_to_zero_leaves_the_sphere_lit() {
    let context = HeadlessContext::new().unwrap();
    // A negative exponent turned step 6's sphere black: clamped to 0, it is lit.
    let mut lab = Lab::new(
        &context.gl,
        step(6),
        &options(&["material.main_sphere.specular_exponent=-3"]),
    )
    .unwrap();
    let image = render_float(&context, &mut lab, 64, 48).unwrap();
    assert!(lit(&image) > 100, "{} lit pixels", lit(&image));
}

#[test]
fn the_camera_flags_are_clamped_by_the_same_rule_and_say_so() {
    let context = HeadlessContext::new().unwrap();
    let flags = Options {
        camera_pitch: Some(100.0),
        camera_distance: Some(0.01),
        ..Options::with_size(64, 48)
    };
    let lab = Lab::new(&context.gl, step(5), &flags).unwrap();
    assert_eq!(
        (lab.settings.camera.pitch_deg, lab.settings.camera.distance),
        (89.0, 1.0)
    );
    let messages = joined(&lab);
    assert!(
        messages.contains("--camera-pitch 100") && messages.contains("--camera-distance 0.01"),
        "{messages}"
    );
}

#[test]
fn a_settings_file_and_an_mtl_are_clamped_by_the_same_rule_naming_file_and_line() {
    let context = HeadlessContext::new().unwrap();
    let dir = scratch_dir("clamping_files");
    let file = dir.join("wild.toml");
    fs::write(&file, "[camera]\npitch_deg = 500\n[light]\ndistance = -3\n").unwrap();
    let from_file = Options {
        settings: Some(file),
        ..Options::with_size(64, 48)
    };
    let lab = Lab::new(&context.gl, step(5), &from_file).unwrap();
    assert_eq!(
        (lab.settings.camera.pitch_deg, lab.settings.light.distance),
        (89.0, 0.0)
    );
    let messages = joined(&lab);
    assert!(
        messages.contains("wild.toml") && messages.contains("`light.distance`"),
        "{messages}"
    );

    // What Blender and friends write: out-of-range numbers in an MTL.
    fs::write(
        dir.join("wild.mtl"),
        "newmtl m\nNs 1e30\nKe 1e30 0 0\nKd -1 0.5 0.5\nd -1\nnewmtl n\nNs -10\nTr 0.25\n",
    )
    .unwrap();
    let obj = dir.join("wild.obj");
    let triangle = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
    fs::write(
        &obj,
        format!("mtllib wild.mtl\n{triangle}usemtl m\nf 1 2 3\nusemtl n\nf 1 3 2\n"),
    )
    .unwrap();
    let model = Options {
        model: Some(obj.clone()),
        ..Options::with_size(64, 48)
    };
    let mut lab = Lab::new(&context.gl, step(9), &model).unwrap();
    let m = &lab.settings.materials["m"];
    assert_eq!(m.specular_exponent, settings::MAX_SPECULAR_EXPONENT);
    assert_eq!(
        (m.emissive.x, m.diffuse.x, m.alpha),
        (settings::LARGEST_VALUE, 0.0, 0.0)
    );
    let n = &lab.settings.materials["n"];
    assert_eq!(
        (n.specular_exponent, n.alpha),
        (0.0, 0.75),
        "`Tr 0.25` is `d 0.75`"
    );
    let messages = joined(&lab);
    for line in [":2:", ":3:", ":4:", ":5:", ":7:"] {
        assert!(
            messages.contains(&format!("wild.mtl{line}")),
            "{line} in {messages}"
        );
    }
    assert!(!messages.contains("command line"), "{messages}");
    let image = render_float(&context, &mut lab, 64, 48).unwrap();
    assert_eq!(image.non_finite_count(), 0);
}

#[test]
fn a_model_that_cannot_be_viewed_says_why_naming_the_file() {
    let context = HeadlessContext::new().unwrap();
    let dir = scratch_dir("clamping_sizes");
    let cases = [
        (
            "point.obj",
            "v 1 2 3\nv 1 2 3\nv 1 2 3\nf 1 2 3\n",
            "a single point",
        ),
        (
            "tiny.obj",
            "v 0 0 0\nv 1e-40 0 0\nv 0 1e-40 0\nf 1 2 3\n",
            "a single point",
        ),
        (
            "huge.obj",
            "v 0 0 0\nv 5.7e14 0 0\nv 0 5.7e14 0\nf 1 2 3\n",
            "too large to view",
        ),
        (
            "far.obj",
            "v 9e14 0 0\nv 9e14 1 0\nv 9e14 0 1\nf 1 2 3\n",
            "too large to view",
        ),
    ];
    for (name, text, why) in cases {
        let path = dir.join(name);
        fs::write(&path, text).unwrap();
        let options = Options {
            model: Some(path.clone()),
            ..Options::with_size(64, 48)
        };
        let error = format!(
            "{:#}",
            Lab::new(&context.gl, step(1), &options).err().unwrap()
        );
        assert!(
            error.contains(name) && error.contains(why),
            "{name}: {error}"
        );
        assert!(
            !error.contains("command line") && !error.contains("camera.distance"),
            "{error}"
        );
    }
}

#[test]
fn set_reaches_a_material_with_a_dot_in_its_name_by_toml_quoting() {
    let context = HeadlessContext::new().unwrap();
    let dir = scratch_dir("clamping_quoted");
    fs::write(dir.join("b.mtl"), "newmtl Material.001\nKd 0.8 0.8 0.8\n").unwrap();
    let obj = dir.join("b.obj");
    fs::write(
        &obj,
        "mtllib b.mtl\nusemtl Material.001\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
    )
    .unwrap();
    let with = |set: &str| Options {
        model: Some(obj.clone()),
        set: vec![set.to_string()],
        ..Options::with_size(64, 48)
    };
    for set in [
        "materials.\"Material.001\".alpha=0.5",
        "material.'Material.001'.alpha = 0.5",
        "material . \"Material.001\" . alpha=0.5",
    ] {
        let lab = Lab::new(&context.gl, step(5), &with(set)).unwrap();
        assert_eq!(lab.settings.materials["Material.001"].alpha, 0.5, "{set}");
    }
    let error = format!(
        "{:#}",
        Lab::new(
            &context.gl,
            step(5),
            &with("material.Material.001.alpha=0.5")
        )
        .err()
        .unwrap()
    );
    assert!(
        error.contains("materials.\"Material.001\""),
        "the hint quotes it: {error}"
    );
    for (set, named) in [("version=3", "version"), ("figure=5", "--figure")] {
        let error = format!(
            "{:#}",
            Lab::new(&context.gl, step(5), &with(set)).err().unwrap()
        );
        assert!(error.contains(named), "--set {set}: {error}");
    }
}

#[test]
fn a_settings_files_environment_is_a_path_from_its_folder() {
    let dir = scratch_dir("clamping_envmap");
    let sky = dir.join("Sky");
    fs::create_dir_all(&sky).unwrap();
    let file = dir.join("env.toml");
    fs::write(&file, "environment = \"Sky\"\n").unwrap();
    let table = lab_scene::settings_file::read(&file).unwrap();
    assert_eq!(
        table["environment"].as_str(),
        Some(&*sky.display().to_string())
    );
    fs::write(&file, "environment = \"Debug\"\n").unwrap();
    let table = lab_scene::settings_file::read(&file).unwrap();
    assert_eq!(
        table["environment"].as_str(),
        Some("Debug"),
        "no such folder: bundled"
    );
}
