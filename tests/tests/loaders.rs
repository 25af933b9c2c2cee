//! Bad and unusual input: each gives a clear message naming the file, or a documented
//! fallback with a warning, and never a panic.

use std::fs;
use std::path::Path;

use common::Options;
use lab_render::headless::HeadlessContext;
use lab_render::model::Model;
use lab_render::texture;
use lab_render::Lab;
use lab_scene::obj::load_obj;
use lab_testkit::load_program;
use tests::{render_float, scratch_dir, step};

fn write(path: &Path, text: &str) {
    fs::write(path, text).unwrap();
}

const CUBE_WITHOUT_NORMALS: &str = "\
v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1
f 5 6 7 8\nf 2 1 4 3\nf 1 5 8 4\nf 6 2 3 7\nf 8 7 3 4\nf 1 2 6 5\n";

#[test]
fn obj_without_normals_gets_smooth_outward_unit_normals() {
    let dir = scratch_dir("no_normals");
    let path = dir.join("cube.obj");
    write(&path, CUBE_WITHOUT_NORMALS);
    let data = load_obj(&path).unwrap();
    assert_eq!(data.triangle_count(), 12, "six quads make twelve triangles");
    for v in &data.vertices {
        assert!(
            (v.normal.length() - 1.0).abs() < 1e-5,
            "normal {} is not unit length",
            v.normal
        );
        // Smooth normals at a cube's corner point along the diagonal, outwards.
        assert!(
            v.normal.dot(v.position.normalize()) > 0.99,
            "normal {} at {}",
            v.normal,
            v.position
        );
    }
    assert_eq!(data.centre(), common::glam::Vec3::ZERO);
}

#[test]
fn n_gons_are_fanned_into_triangles() {
    let dir = scratch_dir("ngon");
    let path = dir.join("hexagon.obj");
    let mut text = String::new();
    for k in 0..6 {
        let angle = k as f32 * std::f32::consts::TAU / 6.0;
        text += &format!("v {} {} 0\n", angle.cos(), angle.sin());
    }
    text += "vn 0 0 1\nf 1//1 2//1 3//1 4//1 5//1 6//1\n";
    write(&path, &text);
    let data = load_obj(&path).unwrap();
    assert_eq!(data.triangle_count(), 4);
    assert!(
        data.vertices
            .iter()
            .all(|v| v.normal == common::glam::Vec3::Z),
        "file normals are kept"
    );
}

#[test]
fn negative_indices_count_back_from_the_last_vertex() {
    let dir = scratch_dir("negative");
    let positive = dir.join("positive.obj");
    let negative = dir.join("negative.obj");
    let vertices = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\n";
    write(&positive, &format!("{vertices}f 1 2 3\nf 2 4 3\n"));
    write(&negative, &format!("{vertices}f -4 -3 -2\nf -3 -1 -2\n"));
    let (a, b) = (load_obj(&positive).unwrap(), load_obj(&negative).unwrap());
    let corners = |d: &lab_scene::obj::ObjData| {
        d.indices
            .iter()
            .map(|&i| d.vertices[i as usize].position)
            .collect::<Vec<_>>()
    };
    assert_eq!(corners(&a), corners(&b));
}

#[test]
fn missing_mtl_warns_and_uses_the_default_material() {
    let dir = scratch_dir("missing_mtl");
    let path = dir.join("model.obj");
    write(
        &path,
        &format!("mtllib nowhere.mtl\nusemtl gold\n{CUBE_WITHOUT_NORMALS}"),
    );
    let data = load_obj(&path).unwrap();
    assert_eq!(data.warnings.len(), 1, "{:?}", data.warnings);
    assert!(
        data.warnings[0].contains("model.obj"),
        "{}",
        data.warnings[0]
    );
    let material = &data.materials[data.chunks[0].material];
    assert_eq!(material.diffuse, common::glam::Vec3::splat(0.5));
    assert_eq!(material.specular_exponent, 22.0);
}

#[test]
fn missing_model_is_an_error_naming_the_path() {
    let error = load_obj(Path::new("/no/such/model.obj")).unwrap_err();
    assert!(
        format!("{error:#}").contains("/no/such/model.obj"),
        "{error:#}"
    );
    let context = HeadlessContext::new().unwrap();
    let options = Options {
        model: Some("/no/such/model.obj".into()),
        ..Options::with_size(8, 8)
    };
    let error = Lab::new(&context.gl, step(1), &options)
        .err()
        .expect("a missing model must fail");
    assert!(format!("{error:#}").contains("/no/such/model.obj"));
}

/// A one-material cube whose MTL names a diffuse texture file.
fn textured_cube(dir: &Path, texture_name: &str) -> std::path::PathBuf {
    write(
        &dir.join("cube.mtl"),
        &format!("newmtl red\nKd 0 0 0\nmap_Kd {texture_name}\n"),
    );
    let path = dir.join("cube.obj");
    write(
        &path,
        &format!("mtllib cube.mtl\nusemtl red\n{CUBE_WITHOUT_NORMALS}"),
    );
    path
}

#[test]
fn missing_or_corrupt_texture_warns_and_uses_the_default() {
    let context = HeadlessContext::new().unwrap();
    for (case, setup) in [
        ("missing", None),
        ("corrupt", Some(b"\x89PNG\r\n\x1a\nnot really".as_slice())),
    ] {
        let dir = scratch_dir(&format!("texture_{case}"));
        if let Some(bytes) = setup {
            fs::write(dir.join("red.png"), bytes).unwrap();
        }
        let model = Model::load(&context.gl, &textured_cube(&dir, "red.png")).unwrap();
        let warnings = &model.data.warnings;
        assert_eq!(warnings.len(), 1, "{case}: {warnings:?}");
        assert!(
            warnings[0].contains("red.png") && warnings[0].contains("default"),
            "{}",
            warnings[0]
        );
        // The lab's loader: a texture's colour of 0 becomes 1, so the default white shows.
        assert_eq!(model.materials()[0].diffuse, common::glam::Vec3::ONE);
        // And the scene still renders, white instead of textured.
        let options = Options {
            model: Some(dir.join("cube.obj")),
            ..Options::with_size(32, 32)
        };
        let mut lab = Lab::new(&context.gl, step(1), &options).unwrap();
        let image = render_float(&context, &mut lab, 32, 32).unwrap();
        assert_eq!(
            image.rgb(16, 16),
            common::glam::Vec3::ONE,
            "{case}: the cube is not the default white"
        );
    }
}

#[test]
fn a_texture_is_read_as_srgb_and_decoded_to_linear() {
    let context = HeadlessContext::new().unwrap();
    let dir = scratch_dir("texture_srgb");
    // sRGB code 188 is linear 0.5 (0.50289).
    image::RgbImage::from_pixel(4, 4, image::Rgb([188, 188, 188]))
        .save(dir.join("grey.png"))
        .unwrap();
    let options = Options {
        model: Some(textured_cube(&dir, "grey.png")),
        ..Options::with_size(32, 32)
    };
    let mut lab = Lab::new(&context.gl, step(1), &options).unwrap();
    assert!(lab.messages.is_empty(), "{:?}", lab.messages);
    let value = render_float(&context, &mut lab, 32, 32)
        .unwrap()
        .rgb(16, 16);
    assert!(
        (value.x - 0.50289).abs() < 2e-3,
        "sRGB 188 sampled as {value}, want linear 0.503"
    );
}

#[test]
fn missing_or_corrupt_cube_map_face_is_an_error_naming_the_file() {
    let context = HeadlessContext::new().unwrap();
    let dir = scratch_dir("cube_faces");
    for face in texture::CUBE_FACES {
        image::RgbImage::new(4, 4)
            .save(dir.join(format!("{face}.png")))
            .unwrap();
    }
    fs::remove_file(dir.join("negy.png")).unwrap();
    let error = texture::load_cube_map(&context.gl, &dir).unwrap_err();
    assert!(format!("{error:#}").contains("negy"), "{error:#}");
    fs::write(dir.join("negy.png"), b"garbage").unwrap();
    let error = texture::load_cube_map(&context.gl, &dir).unwrap_err();
    assert!(format!("{error:#}").contains("negy.png"), "{error:#}");
    let error = texture::load_cube_map(&context.gl, Path::new("/no/such/envmap")).unwrap_err();
    assert!(
        format!("{error:#}").contains("/no/such/envmap"),
        "{error:#}"
    );
}

#[test]
fn shader_syntax_error_names_the_file_and_line() {
    let context = HeadlessContext::new().unwrap();
    let dir = scratch_dir("bad_shader");
    let path = dir.join("broken.glsl");
    write(
        &path,
        "#version 330\nout vec4 fragmentColor;\nvoid main()\n{\n    fragmentColor = vec4(1.0)\n}\n",
    );
    let error = load_program(
        &context.gl,
        &lab_render::shader::vertex_shader_path(),
        &path,
    )
    .err()
    .expect("must fail");
    let message = format!("{error:#}");
    // The missing semicolon is reported on line 5 or, by some compilers, line 6.
    let named = message.contains(&format!("{}:5:", path.display()))
        || message.contains(&format!("{}:6:", path.display()));
    assert!(named, "{message}");
}

#[test]
fn a_misspelt_uniform_is_reported_with_the_name_meant() {
    let context = HeadlessContext::new().unwrap();
    let dir = scratch_dir("typo");
    let path = dir.join("typo.glsl");
    write(
        &path,
        "#version 330\nuniform vec3 lightColorAndIntensity;\nout vec4 fragmentColor;\n\
         void main() { fragmentColor = vec4(lightColorAndIntensity, 1.0); }\n",
    );
    let options = Options {
        fragment_shader: Some(path),
        ..Options::with_size(8, 8)
    };
    let mut lab = Lab::new(&context.gl, step(2), &options).unwrap();
    render_float(&context, &mut lab, 8, 8).unwrap();
    let reports: Vec<&String> = lab
        .messages
        .iter()
        .filter(|m| m.contains("lightColorAndIntensity"))
        .collect();
    assert_eq!(reports.len(), 1, "{:?}", lab.messages);
    assert!(
        reports[0].contains("did you mean `lightColourAndIntensity`"),
        "{}",
        reports[0]
    );
    // Reported once, not every frame.
    lab.messages.clear();
    render_float(&context, &mut lab, 8, 8).unwrap();
    assert!(lab.messages.is_empty(), "{:?}", lab.messages);
}
