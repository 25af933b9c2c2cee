//! Property tests over the OBJ, MTL and settings readers: random files made of the
//! formats' pieces, bad numbers and indices, stray bytes. Whatever comes in, a reader
//! returns (no panic), an error names its input, and what it accepts is drawable: every
//! index in range, every used number finite, normals that the shader can normalize.
//! The case counts keep `cargo test` quick.

use std::fs;
use std::path::Path;

use common::glam::Vec3;
use lab_scene::obj::{load_obj, ObjData};
use lab_scene::settings::Settings;
use lab_scene::settings_file;
use proptest::prelude::*;
use tests::scratch_dir;

fn config() -> ProptestConfig {
    ProptestConfig {
        cases: 96,
        max_shrink_iters: 200,
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

/// A number as a file might hold it, good or bad.
fn number() -> impl Strategy<Value = String> {
    prop_oneof![
        4 => (-4i32..5).prop_map(|n| n.to_string()),
        3 => (-2.0f32..2.0).prop_map(|f| f.to_string()),
        1 => prop::sample::select(vec![
            "nan", "inf", "-inf", "1e39", "-3e38", "1e-45", "x", "", "1,5", "0x10", "--1",
        ])
        .prop_map(String::from),
    ]
}

fn numbers(count: std::ops::Range<usize>) -> impl Strategy<Value = String> {
    prop::collection::vec(number(), count).prop_map(|n| n.join(" "))
}

fn corner() -> impl Strategy<Value = String> {
    let index = || prop_oneof![(-6i32..10).prop_map(|i| i.to_string()), Just(String::new())];
    (index(), index(), index(), 0..4usize).prop_map(|(v, t, n, shape)| match shape {
        0 => v,
        1 => format!("{v}/{t}"),
        2 => format!("{v}//{n}"),
        _ => format!("{v}/{t}/{n}"),
    })
}

fn obj_line() -> impl Strategy<Value = String> {
    prop_oneof![
        6 => numbers(2..5).prop_map(|n| format!("v {n}")),
        2 => numbers(1..4).prop_map(|n| format!("vt {n}")),
        2 => numbers(2..4).prop_map(|n| format!("vn {n}")),
        6 => prop::collection::vec(corner(), 0..6).prop_map(|c| format!("f {}", c.join(" "))),
        1 => prop::sample::select(vec!["usemtl red", "usemtl blue", "usemtl nosuch", "usemtl"])
            .prop_map(String::from),
        1 => prop::sample::select(vec![
            "mtllib lib.mtl", "mtllib missing.mtl", "mtllib /dev/zero", "mtllib lib.mtl lib2.mtl",
            "mtllib missing.mtl lib2.mtl",
        ])
        .prop_map(String::from),
        1 => prop::collection::vec(corner(), 0..5).prop_map(|c| format!("l {}", c.join(" "))),
        1 => prop::sample::select(vec!["o a", "g", "s 1", "l 1 2", "# comment", "", "\u{feff}v 0 0 0"])
            .prop_map(String::from),
        1 => "\\PC{0,12}",
    ]
}

fn mtl_line() -> impl Strategy<Value = String> {
    let colour = prop::sample::select(vec!["Kd", "Ks", "Ke", "Ka", "Tf"]);
    let single = prop::sample::select(vec!["Ns", "d", "Ni", "Tr", "illum"]);
    let map = prop::sample::select(vec!["map_Kd", "map_Ks", "map_d", "map_Bump", "bump"]);
    let option = prop::sample::select(vec![
        "",
        "-s",
        "-o",
        "-t",
        "-clamp",
        "-clamp on",
        "-bm",
        "-blendu off",
        "-mm 0",
        "-imfchan",
        "-texres 512",
        "-cc on",
        "-boost",
    ]);
    prop_oneof![
        4 => (colour, numbers(0..5)).prop_map(|(k, n)| format!("{k} {n}")),
        3 => (single, numbers(0..3)).prop_map(|(k, n)| format!("{k} {n}")),
        1 => (map.clone(), prop::sample::select(vec!["", "missing.png", "/dev/zero"]))
            .prop_map(|(k, f)| format!("{k} {f}")),
        2 => (map, option, numbers(0..4), prop::sample::select(vec!["", "t.png", "my t.png"]))
            .prop_map(|(k, o, n, f)| format!("{k} {o} {n} {f}")),
        2 => prop::sample::select(vec!["newmtl red", "newmtl blue", "newmtl", "# c", ""])
            .prop_map(String::from),
        1 => "\\PC{0,12}",
    ]
}

fn lines(line: impl Strategy<Value = String>, count: usize) -> impl Strategy<Value = String> {
    prop::collection::vec(line, 0..count).prop_map(|l| l.join("\n"))
}

/// What an accepted model must be, to draw without NaN or an out-of-range index.
fn check_model(data: &ObjData, path: &Path) {
    let count = data.vertices.len() as u32;
    assert!(
        data.indices.iter().all(|&i| i < count),
        "index out of range"
    );
    assert_eq!(data.indices.len() % 3, 0);
    for &i in &data.indices {
        let v = data.vertices[i as usize];
        assert!(v.position.is_finite(), "drawn position {}", v.position);
        // A file's `vn` is drawn as written (the shader normalizes, as the lab's): it
        // must be one the shader can normalize; the loader's own normals are unit.
        let length_squared = v.normal.length_squared();
        assert!(
            v.normal.is_finite() && (1e-30..=1e30).contains(&length_squared),
            "normal {}",
            v.normal
        );
        assert!(
            v.tex_coord.is_finite(),
            "texture coordinate {}",
            v.tex_coord
        );
    }
    assert!(data.aabb_min.is_finite() && data.aabb_max.is_finite());
    for m in &data.materials {
        let values = [m.diffuse, m.specular, m.emissive, m.ambient];
        assert!(values.iter().all(|v| v.is_finite()), "material {m:?}");
        assert!(
            m.specular_exponent.is_finite() && m.alpha.is_finite(),
            "{m:?}"
        );
    }
    let name = path.file_name().unwrap().to_string_lossy().into_owned();
    for warning in &data.warnings {
        assert!(
            warning.contains(".obj") || warning.contains(".mtl") || warning.contains("/dev/zero"),
            "{warning}"
        );
    }
    let _ = name;
}

fn read_model(path: &Path, obj: &str) {
    fs::write(path, obj).unwrap();
    match load_obj(path) {
        Ok(data) => check_model(&data, path),
        Err(e) => {
            let message = format!("{e:#}");
            assert!(message.contains(&*path.to_string_lossy()), "{message}");
        }
    }
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn any_obj_file_is_read_or_refused_by_name(obj in lines(obj_line(), 40)) {
        let dir = scratch_dir("fuzz_obj");
        fs::write(dir.join("lib.mtl"), "newmtl red\nKd 1 0 0\nnewmtl blue\nKd 0 0 1\n").unwrap();
        read_model(&dir.join("random.obj"), &obj);
    }

    /// Files that parse, with numbers that are not finite among good ones: what is
    /// drawn is finite and the lines are named.
    #[test]
    fn parseable_obj_files_draw_only_finite_values(
        data in lines(parseable_obj_line(), 30),
        extra in numbers_parseable(3),
    ) {
        let dir = scratch_dir("fuzz_obj_parseable");
        let obj = format!("v 0 0 0\nv 1 0 0\nv 0 1 0\nv {extra}\nvt 0 0\nvn 0 0 1\n{data}\nf 1 2 3 4\n");
        read_model(&dir.join("parseable.obj"), &obj);
    }

    /// A bad line costs its own value only: the library's materials are all there.
    #[test]
    fn any_mtl_file_gives_its_materials_finite(mtl in lines(mtl_line(), 20)) {
        let dir = scratch_dir("fuzz_mtl");
        fs::write(dir.join("lib.mtl"), format!("newmtl red\n{mtl}")).unwrap();
        let obj = "mtllib lib.mtl\nusemtl red\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nusemtl blue\nf 1 3 2\n";
        let path = dir.join("model.obj");
        read_model(&path, obj);
        let data = load_obj(&path).unwrap();
        assert!(data.materials.iter().any(|m| m.name == "red"), "{:?}", data.warnings);
    }

    /// What other tools and old editors add to a file: Latin-1 bytes, CR-only line
    /// ends, backslash continuations, stray NULs, anywhere.
    #[test]
    fn obj_and_mtl_bytes_from_other_tools_are_read_or_refused_by_name(
        obj in lines(parseable_obj_line(), 20),
        mtl in lines(mtl_line(), 12),
        inserts in prop::collection::vec((any::<prop::sample::Index>(), odd_bytes()), 0..6),
    ) {
        let dir = scratch_dir("fuzz_odd_bytes");
        let obj = format!("mtllib lib.mtl\nusemtl red\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\n{obj}\nf 1 2 3\n");
        let mut obj = obj.into_bytes();
        let mut mtl = format!("newmtl red\n{mtl}").into_bytes();
        for (k, (at, bytes)) in inserts.iter().enumerate() {
            let target = if k % 2 == 0 { &mut obj } else { &mut mtl };
            let at = at.index(target.len() + 1);
            target.splice(at..at, bytes.iter().copied());
        }
        fs::write(dir.join("lib.mtl"), &mtl).unwrap();
        fs::write(dir.join("lib2.mtl"), "newmtl blue\nKd 0 0 1\n").unwrap();
        let path = dir.join("odd.obj");
        fs::write(&path, &obj).unwrap();
        match load_obj(&path) {
            Ok(data) => check_model(&data, &path),
            Err(e) => assert!(format!("{e:#}").contains("odd.obj"), "{e:#}"),
        }
    }

    #[test]
    fn any_bytes_as_an_obj_are_read_or_refused(bytes in prop::collection::vec(any::<u8>(), 0..200)) {
        let dir = scratch_dir("fuzz_bytes");
        let path = dir.join("bytes.obj");
        fs::write(&path, &bytes).unwrap();
        match load_obj(&path) {
            Ok(data) => check_model(&data, &path),
            Err(e) => assert!(format!("{e:#}").contains("bytes.obj")),
        }
    }

    #[test]
    fn any_settings_are_drawable_or_an_error_naming_the_source(
        text in lines(settings_line(), 12),
        assignment in settings_line(),
    ) {
        let dir = scratch_dir("fuzz_settings");
        let path = dir.join("random.toml");
        fs::write(&path, &text).unwrap();
        let materials = ["default", "Material.001"].map(lab_scene::obj::Material::with_defaults);
        let defaults = Settings::for_model(Vec3::splat(-1.0), Vec3::ONE, &materials);
        // Accepted settings are drawable and within every range (clamped, with a
        // warning naming the source for each value that was not).
        let accepted = |mut settings: Settings, warnings: &[String], source: &str| {
            assert!(settings.validate().is_ok());
            assert!(settings.clamp_all().is_empty(), "left out of range");
            assert!(warnings.iter().all(|w| w.contains(source)), "{warnings:?}");
        };
        let mut warnings = Vec::new();
        match settings_file::read(&path) {
            Ok(table) => match settings_file::merge_noting(&defaults, &table, "random.toml", &mut warnings) {
                Ok(settings) => accepted(settings, &warnings, "random.toml"),
                Err(e) => assert!(format!("{e:#}").contains("random.toml"), "{e:#}"),
            },
            Err(e) => assert!(format!("{e:#}").contains("random.toml"), "{e:#}"),
        }
        let mut warnings = Vec::new();
        match settings_file::set_noting(&defaults, &assignment, &mut warnings) {
            Ok(settings) => accepted(settings, &warnings, "--set"),
            Err(e) => assert!(format!("{e:#}").contains("--set"), "{e:#}"),
        }
    }
}

/// A number that parses, finite or not.
fn parseable_number() -> impl Strategy<Value = String> {
    prop_oneof![
        6 => (-2.0f32..2.0).prop_map(|f| f.to_string()),
        1 => prop::sample::select(vec!["nan", "inf", "-inf", "1e39"]).prop_map(String::from),
    ]
}

fn numbers_parseable(count: usize) -> impl Strategy<Value = String> {
    prop::collection::vec(parseable_number(), count).prop_map(|n| n.join(" "))
}

fn parseable_obj_line() -> impl Strategy<Value = String> {
    let corner = (1..5i32, 0..3usize).prop_map(|(v, shape)| match shape {
        0 => v.to_string(),
        1 => format!("{v}//1"),
        _ => format!("-{v}"),
    });
    prop_oneof![
        3 => numbers_parseable(3).prop_map(|n| format!("v {n}")),
        1 => numbers_parseable(2).prop_map(|n| format!("vt {n}")),
        1 => numbers_parseable(3).prop_map(|n| format!("vn {n}")),
        4 => prop::collection::vec(corner, 3..8).prop_map(|c| format!("f {}", c.join(" "))),
        1 => Just("o next".to_string()),
    ]
}

/// Bytes that other tools and editors put in text files.
fn odd_bytes() -> impl Strategy<Value = Vec<u8>> {
    prop::sample::select(vec![
        b"\xe9".to_vec(),
        b"# caf\xe9\n".to_vec(),
        b"\r".to_vec(),
        b" \\\n".to_vec(),
        b"\\".to_vec(),
        b"\x00".to_vec(),
        b"\xff\xfe".to_vec(),
        b"\xef\xbb\xbf".to_vec(),
    ])
}

fn settings_line() -> impl Strategy<Value = String> {
    let key = prop::sample::select(vec![
        "materials.\"Material.001\".alpha",
        "material.'default'.specular_exponent",
        "\"camera\".pitch_deg",
        "materials.\"unclosed.alpha",
        "camera.pitch_deg",
        "light.yaw_speed",
        "size",
        "environment",
        "camera.distance",
        "camera.yaw_deg",
        "light.distance",
        "light.pitch_speed",
        "light.colour_and_intensity",
        "ambient_colour_and_intensity",
        "materials.default.alpha",
        "material.default.diffuse",
        "camera",
        "nosuch",
        "light.nosuch",
        "model",
        "fragment_shader",
        "camera..distance",
    ]);
    let value = prop_oneof![
        number(),
        prop::sample::select(vec!["-1e15", "1e15", "-3", "1e9", "-0.5", "500"])
            .prop_map(String::from),
        prop::collection::vec(number(), 0..4).prop_map(|n| format!("[{}]", n.join(", "))),
        Just("\"Sky\"".to_string()),
        Just("{ distance = 2 }".to_string()),
        Just("nan".to_string()),
        Just("[960, 640]".to_string()),
        "\\PC{0,8}",
    ];
    (key, value).prop_map(|(k, v)| format!("{k} = {v}"))
}
