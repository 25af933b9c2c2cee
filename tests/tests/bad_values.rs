//! Bad values never give a silently wrong picture: numbers that are not finite, models
//! far from unit size, corners without normals, unknown materials, flags that did
//! nothing; and every message names the file, line or key, and what was expected.

use std::fs;
use std::path::Path;

use clap::Parser as _;
use common::glam::Vec3;
use common::Options;
use lab_render::headless::HeadlessContext;
use lab_render::reload::{Reload, ShaderReloader};
use lab_render::Lab;
use lab_scene::obj::load_obj;
use lab_scene::settings::{self, CLEAR_COLOUR};
use tests::{render_float, scratch_dir, step, FloatImage};

fn model_options(path: &Path) -> Options {
    Options {
        model: Some(path.to_path_buf()),
        ..Options::with_size(64, 48)
    }
}

/// Pixels that are not the clear colour.
fn drawn(image: &FloatImage) -> usize {
    (0..image.width * image.height)
        .filter(|i| {
            let rgb = image.rgb(i % image.width, i / image.width);
            (rgb - CLEAR_COLOUR).abs().max_element() > 1e-3
        })
        .count()
}

fn cube(half: f32) -> String {
    let mut text = String::new();
    for i in 0..8 {
        let corner = [1, 2, 4].map(|bit| if i & bit == 0 { -half } else { half });
        text += &format!("v {} {} {}\n", corner[0], corner[1], corner[2]);
    }
    text + "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n"
}

#[test]
fn models_of_any_size_are_drawn() {
    let context = HeadlessContext::new().unwrap();
    let dir = scratch_dir("model_sizes");
    for half in [5e-4, 0.01, 1000.0, 5e4] {
        let path = dir.join(format!("cube{half}.obj"));
        fs::write(&path, cube(half)).unwrap();
        let mut lab = Lab::new(&context.gl, step(1), &model_options(&path)).unwrap();
        let image = render_float(&context, &mut lab, 64, 48).unwrap();
        assert!(
            drawn(&image) > 200,
            "a cube {} across: {} pixels",
            2.0 * half,
            drawn(&image)
        );
        assert_eq!(image.non_finite_count(), 0);
    }
    // The lab's own models keep the original's planes (and so their goldens).
    let models = fs::read_dir(lab_scene::assets::assets_dir().join("models")).unwrap();
    for path in models.map(|e| e.unwrap().path()) {
        if path.extension().is_some_and(|e| e == "obj") {
            let mut lab = Lab::new(&context.gl, step(1), &model_options(&path)).unwrap();
            let centre = lab.model.centre();
            let to_centre = (lab.settings.camera.position() - centre).length();
            let planes = settings::near_far(lab.model.radius(), to_centre);
            assert_eq!(
                planes,
                (settings::NEAR, settings::FAR),
                "{}",
                path.display()
            );
            render_float(&context, &mut lab, 8, 8).unwrap();
        }
    }
}

#[test]
fn numbers_that_are_not_finite_are_refused_or_left_out() {
    let cases: [&[&str]; 6] = [
        &["--camera-pitch", "nan"],
        &["--camera-pitch=-inf"],
        &["--camera-yaw", "inf"],
        &["--camera-distance", "inf"],
        &["--light-distance", "inf"],
        &["--light-yaw", "1e39"],
    ];
    for flags in cases {
        let error = Options::try_parse_from(["step"].iter().chain(flags)).unwrap_err();
        let error = error.to_string();
        assert!(
            error.contains("finite") || error.contains("too large"),
            "{flags:?}: {error}"
        );
    }
    let context = HeadlessContext::new().unwrap();
    for set in [
        "camera.yaw_deg=nan",
        "light.distance=inf",
        "camera.yaw_deg=-inf",
    ] {
        let options = Options {
            set: vec![set.to_string()],
            ..Options::with_size(64, 48)
        };
        let error = format!(
            "{:#}",
            Lab::new(&context.gl, step(1), &options).err().unwrap()
        );
        let key = set.split('=').next().unwrap();
        assert!(error.contains(key), "{error}");
    }
    // What the panel's check (and every other source's) names: the key.
    let material = lab_scene::obj::Material::with_defaults("gold");
    let mut settings = settings::Settings::for_model(Vec3::ZERO, Vec3::ONE, &[material]);
    assert_eq!(settings.validate(), Ok(()));
    settings.materials.get_mut("gold").unwrap().diffuse.y = f32::INFINITY;
    let error = settings.validate().unwrap_err();
    assert!(error.contains("materials.gold.diffuse"), "{error}");

    // In a model: the line is named, and the frame has no NaN.
    let dir = scratch_dir("non_finite_obj");
    let path = dir.join("inf.obj");
    let text = "v 0 0 0\nv inf 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 nan\nvt nan 0\nf 1/1/1 3/1/1 4/1/1\nf 2/1/1 3/1/1 4/1/1\n";
    fs::write(&path, text).unwrap();
    let data = load_obj(&path).unwrap();
    let warnings = data.warnings.join("\n");
    assert!(warnings.contains("inf.obj:2:"), "{warnings}");
    assert_eq!(
        data.triangle_count(),
        1,
        "the triangle on `v inf` is left out"
    );
    assert!(data
        .vertices
        .iter()
        .all(|v| v.normal.is_finite() && v.tex_coord.is_finite()));
    let mut lab = Lab::new(&context.gl, step(5), &model_options(&path)).unwrap();
    let image = render_float(&context, &mut lab, 64, 48).unwrap();
    assert_eq!(image.non_finite_count(), 0);
}

#[test]
fn corners_without_normals_boms_and_unknown_materials() {
    let dir = scratch_dir("missing_data");
    let quad = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\n";
    let path = dir.join("mixed.obj");
    fs::write(&path, format!("{quad}f 1//1 2//1 3//1\nf 1 3 4\n")).unwrap();
    let data = load_obj(&path).unwrap();
    for v in &data.vertices {
        assert!((v.normal.length() - 1.0).abs() < 1e-5, "{}", v.normal);
        assert!(v.normal.dot(Vec3::Z) > 0.99, "{}", v.normal);
    }
    // A byte-order mark before the first line, in the OBJ and in its MTL.
    fs::write(dir.join("m.mtl"), "\u{feff}newmtl gold\nKd 1 0.8 0\n").unwrap();
    let text = format!("mtllib m.mtl\nusemtl gold\n{quad}f 1 2 3\nusemtl glod\nf 1 3 4\n");
    let plain = dir.join("plain.obj");
    fs::write(&plain, &text).unwrap();
    let bom = dir.join("bom.obj");
    fs::write(&bom, format!("\u{feff}{text}")).unwrap();
    let (a, b) = (load_obj(&plain).unwrap(), load_obj(&bom).unwrap());
    assert_eq!(a.vertices, b.vertices);
    assert_eq!(a.materials, b.materials);
    assert_eq!(a.materials[0].diffuse, Vec3::new(1.0, 0.8, 0.0));
    let warnings = b.warnings.join("\n");
    assert!(
        warnings.contains("bom.obj:9:") && warnings.contains("did you mean `gold`"),
        "{warnings}"
    );
}

#[test]
fn set_model_loads_the_model_it_names() {
    let context = HeadlessContext::new().unwrap();
    let dir = scratch_dir("set_model");
    let path = dir.join("cube.obj");
    fs::write(&path, cube(1.0)).unwrap();
    let options = Options {
        set: vec![format!("model={:?}", path.display().to_string())],
        ..Options::with_size(64, 48)
    };
    let lab = Lab::new(&context.gl, step(1), &options).unwrap();
    assert_eq!(lab.model.data.path, path);
    assert_eq!(lab.model.data.triangle_count(), 12);
    let options = Options {
        set: vec!["model=no/such.obj".to_string()],
        ..Options::with_size(64, 48)
    };
    let error = format!(
        "{:#}",
        Lab::new(&context.gl, step(1), &options).err().unwrap()
    );
    assert!(error.contains("no/such.obj"), "{error}");
}

#[test]
fn messages_name_the_file_line_or_key() {
    let dir = scratch_dir("messages");
    let check = |error: anyhow::Error, wanted: &[&str]| {
        let error = format!("{error:#}");
        for w in wanted {
            assert!(error.contains(w), "`{w}` not in: {error}");
        }
    };
    let obj = dir.join("binary.obj");
    fs::write(&obj, b"v 0 0 0\nv 1 0 0\no caf\x00\nv 0 1 0\nf 1 2 3\n").unwrap();
    check(load_obj(&obj).unwrap_err(), &["binary.obj:3:", "UTF-8"]);
    let obj = dir.join("index.obj");
    fs::write(&obj, "v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2\nf 1 2 9\n").unwrap();
    check(
        load_obj(&obj).unwrap_err(),
        &["index.obj:5:", "9", "3 `v` lines"],
    );
    let shader = dir.join("binary.glsl");
    fs::write(&shader, b"\x00\xff\xfe\x00").unwrap();
    check(
        lab_render::shader::read_source(&shader).unwrap_err(),
        &["binary.glsl:1:", "UTF-8"],
    );
    let png = dir.join("broken.png");
    fs::write(&png, b"\x89PNG\r\n\x1a\nnot really").unwrap();
    let error = format!("{:#}", lab_render::texture::read_rgba(&png).unwrap_err());
    assert!(error.contains("broken.png"), "{error}");
    let cause = error.rsplit(": ").nth(1).unwrap_or_default();
    assert_eq!(
        error.matches(cause).count(),
        1,
        "the cause is given once: {error}"
    );

    let defaults = settings::Settings::for_model(Vec3::ZERO, Vec3::ONE, &[]);
    for (set, key) in [
        ("size=[1]", "`size`"),
        ("size=[-5, 4]", "`size`"),
        ("size=[0, 4]", "`size`"),
        (
            "light.colour_and_intensity=[1, 2]",
            "`light.colour_and_intensity`",
        ),
        (
            "ambient_colour_and_intensity=\"red\"",
            "`ambient_colour_and_intensity`",
        ),
    ] {
        check(
            lab_scene::settings_file::set(&defaults, set).unwrap_err(),
            &[key],
        );
    }
    let context = HeadlessContext::new().unwrap();
    let large = lab_render::headless::RenderTarget::new(
        &context.gl,
        16384,
        16384,
        lab_render::headless::TargetFormat::Float32,
    );
    if let Err(e) = large {
        check(e, &["16384x16384", "too large"]);
    }
}

/// With no X server at the display named, the window says so, without winit's source
/// path: the student's program (`lab_step`, as step 1), run with `DISPLAY=:999`.
#[test]
fn a_display_that_does_not_open_is_named_with_a_hint() {
    let output = std::process::Command::new(env!("CARGO_BIN_EXE_lab_step"))
        .env("SHADING_LAB_TEST_STEP", "1")
        .env("DISPLAY", ":999")
        .env_remove("WAYLAND_DISPLAY")
        .env_remove("WAYLAND_SOCKET")
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    let lines: Vec<&str> = stderr.lines().collect();
    // The cause is the X library's words (not a source path), then the advice.
    let [first, advice] = lines[..] else {
        panic!("not two lines:\n{stderr}");
    };
    let cause = first.strip_prefix("error: cannot open display :999: ");
    assert!(
        cause.is_some_and(|c| !c.is_empty() && !c.contains(".rs:")),
        "{stderr}"
    );
    assert_eq!(
        advice,
        "Is an X server running there? Run under one with xvfb-run -a …, or render without \
         a display: --screenshot out.png"
    );
}

#[test]
fn hot_reload_reports_bad_saves_and_waits_for_new_files() {
    let context = HeadlessContext::new().unwrap();
    let dir = scratch_dir("reload_bad");
    let fragment = dir.join("fragment.glsl");
    let good = fs::read_to_string(step(1).fragment_shader).unwrap();
    fs::write(&fragment, &good).unwrap();
    let vertex = lab_render::shader::vertex_shader_path();
    let mut program = lab_testkit::load_program(&context.gl, &vertex, &fragment).unwrap();
    let mut reloader = ShaderReloader::new(&vertex, &fragment, None);
    assert!(matches!(
        reloader.reload_if_changed(&context.gl, &mut program),
        Some(Reload::Loaded(_))
    ));
    fs::write(&fragment, b"\xff\xfe not text").unwrap();
    match reloader.reload_if_changed(&context.gl, &mut program) {
        Some(Reload::Failed(message)) => assert!(message.contains("UTF-8"), "{message}"),
        other => panic!("a save that is not UTF-8: {other:?}"),
    }
    // Deleted, then made again: empty until written, which is no error.
    fs::remove_file(&fragment).unwrap();
    assert_eq!(reloader.reload_if_changed(&context.gl, &mut program), None);
    fs::write(&fragment, "").unwrap();
    assert_eq!(reloader.reload_if_changed(&context.gl, &mut program), None);
    fs::write(&fragment, format!("{good}\n")).unwrap();
    assert!(matches!(
        reloader.reload_if_changed(&context.gl, &mut program),
        Some(Reload::Loaded(_))
    ));
    assert_eq!(reloader.error, None);
}
