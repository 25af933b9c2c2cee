//! OBJ and MTL as real tools write them: map options, `Tr`, several libraries on one
//! `mtllib`, polylines, duplicate materials, non-convex polygons, Latin-1 names,
//! CR-only line ends and backslash continuations; models that would draw nothing; and
//! shaders that would crash the compiler or whose `#line` points past the file.

use std::fs;
use std::path::{Path, PathBuf};

use clap::Parser as _;
use common::glam::{Vec2, Vec3};
use common::Options;
use lab_render::headless::HeadlessContext;
use lab_render::shader;
use lab_render::Lab;
use lab_scene::obj::{load_obj, ObjData};
use lab_scene::settings::CLEAR_COLOUR;
use lab_testkit::load_program;
use tests::{render_float, scratch_dir};

const TRIANGLE: &str = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 0.5 0\nvt 0 0.25\n";

fn write(dir: &Path, name: &str, bytes: impl AsRef<[u8]>) -> PathBuf {
    let path = dir.join(name);
    fs::write(&path, bytes).unwrap();
    path
}

fn load(path: &Path) -> ObjData {
    load_obj(path).unwrap_or_else(|e| panic!("{e:#}"))
}

fn warnings(data: &ObjData) -> String {
    data.warnings.join("\n")
}

#[test]
fn map_options_are_read_off_the_file_name_and_applied_or_named() {
    let dir = scratch_dir("features_map_options");
    image::RgbImage::new(2, 2).save(dir.join("t.png")).unwrap();
    write(
        &dir,
        "m.mtl",
        "newmtl m\nmap_Kd -s 2 2 2 -o 0.5 0 0 t.png\nnewmtl c\nmap_Kd -clamp on -bm 1 t.png\n",
    );
    let obj = format!("mtllib m.mtl\n{TRIANGLE}usemtl m\nf 1/1 2/2 3/3\nusemtl c\nf 1/1 3/3 2/2\n");
    let data = load(&write(&dir, "m.obj", obj));
    for material in &data.materials {
        assert_eq!(
            material.diffuse_texture.as_deref(),
            Some(&*dir.join("t.png"))
        );
    }
    let chunk = &data.chunks[0];
    assert_eq!(data.materials[chunk.material].name, "m");
    let first = data.indices[chunk.first_index] as usize;
    assert_eq!(
        data.vertices[first + 1].tex_coord,
        Vec2::new(1.5, 0.0),
        "-s 2, -o 0.5"
    );
    let said = warnings(&data);
    assert!(
        said.contains("m.mtl:4:") && said.contains("-clamp on"),
        "{said}"
    );
    assert!(
        !said.contains("-bm 1"),
        "a default option is no news: {said}"
    );
}

#[test]
fn several_libraries_duplicates_polylines_and_tr_are_read_as_the_format_means() {
    let dir = scratch_dir("features_libraries");
    write(
        &dir,
        "a.mtl",
        "newmtl red\nKd 1 0 0\nnewmtl red\nKd 0.5 0 0\n",
    );
    write(&dir, "b.mtl", "newmtl glass\nTr 0.75\n");
    write(&dir, "my lib.mtl", "newmtl spaced\nKd 0 1 0\n");
    let obj = format!(
        "mtllib a.mtl b.mtl\nmtllib my lib.mtl\n{TRIANGLE}usemtl red\nf 1 2 3\nusemtl glass\n\
         f 1 3 2\nusemtl spaced\nf 2 1 3\nl 1 2 3\n"
    );
    let path = write(&dir, "libs.obj", obj);
    let data = load(&path);
    let names: Vec<&str> = data.materials.iter().map(|m| m.name.as_str()).collect();
    for name in ["red", "glass", "spaced"] {
        assert!(
            names.contains(&name),
            "{name} in {names:?}: {}",
            warnings(&data)
        );
    }
    let glass = data.materials.iter().find(|m| m.name == "glass").unwrap();
    assert_eq!(glass.alpha, 0.25, "`Tr 0.75` is `d 0.25`");
    assert_eq!(data.triangle_count(), 3, "the polyline is not filled");
    let said = warnings(&data);
    assert!(
        said.contains("a.mtl:3:") && said.contains("`red`"),
        "{said}"
    );
    assert!(
        said.contains("libs.obj:15:") && said.contains("polyline"),
        "{said}"
    );
    assert!(!said.contains("usemtl"), "every material was found: {said}");
}

#[test]
fn non_convex_polygons_are_cut_into_triangles_that_cover_them() {
    let dir = scratch_dir("features_polygons");
    // An L whose notch is at the fan's first corner, and a convex hexagon.
    let obj = "v 1 1 0\nv 1 2 0\nv 0 2 0\nv 0 0 0\nv 2 0 0\nv 2 1 0\n\
               v 5 0 0\nv 6 0 0\nv 7 1 0\nv 6 2 0\nv 5 2 0\nv 4 1 0\n\
               f 6 1 2 3 4 5\nf 7 8 9 10 11 12\n";
    let data = load(&write(&dir, "l.obj", obj));
    assert_eq!(data.triangle_count(), 8);
    let mut area = 0.0;
    for t in data.indices.chunks_exact(3) {
        let p = |k: usize| data.vertices[t[k] as usize].position;
        let z = (p(1) - p(0)).cross(p(2) - p(0)).z * 0.5;
        assert!(
            z > 0.0,
            "each triangle faces the way the polygon does: {t:?}"
        );
        area += z;
    }
    assert!(
        (area - (3.0 + 4.0)).abs() < 1e-5,
        "the L (3) and hexagon (4): {area}"
    );
}

#[test]
fn latin1_bytes_in_comments_and_names_are_read_with_a_warning() {
    let dir = scratch_dir("features_latin1");
    write(
        &dir,
        "l.mtl",
        b"# caf\xe9\nnewmtl caf\xe9\nKd 1 0 0\nnewmtl caf\xe8\nKd 0 0 1\n",
    );
    let mut obj = b"# caf\xe9 au lait\nmtllib l.mtl\n".to_vec();
    obj.extend_from_slice(TRIANGLE.as_bytes());
    obj.extend_from_slice(b"usemtl caf\xe9\nf 1 2 3\nusemtl caf\xe8\nf 1 3 2\n");
    let data = load(&write(&dir, "latin1.obj", obj));
    let said = warnings(&data);
    assert!(
        said.contains("latin1.obj:1:") && said.contains("l.mtl:1:"),
        "{said}"
    );
    let cafe = |name: &str| {
        data.materials
            .iter()
            .find(|m| m.name == name)
            .unwrap()
            .diffuse
    };
    assert_eq!(
        (cafe("café"), cafe("cafè")),
        (Vec3::X, Vec3::Z),
        "two names, two colours"
    );
    assert!(!said.contains("usemtl"), "{said}");
    // Only what cannot be text is refused: a NUL byte.
    let binary = write(&dir, "binary.obj", b"v 0 0 0\n\x00\x01\x02\n");
    let error = format!("{:#}", load_obj(&binary).unwrap_err());
    assert!(error.contains("binary.obj:2:"), "{error}");

    let context = HeadlessContext::new().unwrap();
    let mut text = fs::read(tests::step(5).fragment_shader).unwrap();
    text.splice(0..0, b"// caf\xe9: \xab mon shader \xbb\n".iter().copied());
    let fragment = write(&dir, "fragment.glsl", text);
    load_program(
        &context.gl,
        &lab_render::shader::vertex_shader_path(),
        &fragment,
    )
    .unwrap();
}

#[test]
fn old_mac_line_ends_and_backslash_continuations_are_legal() {
    let dir = scratch_dir("features_line_ends");
    write(&dir, "cr.mtl", "newmtl red\rKd 1 0 0\r");
    let plain = format!("mtllib cr.mtl\n{TRIANGLE}usemtl red\nf 1 2 3\n");
    let cr = load(&write(&dir, "cr.obj", plain.replace('\n', "\r")));
    assert_eq!(cr.triangle_count(), 1, "{}", warnings(&cr));
    assert_eq!(cr.materials[0].diffuse, Vec3::X);
    let continued = "v 0 0 0\nv 1 \\\n 0 0\nv 0 1 0\nf 1 \\\n2 3\nf 1 2 9\n";
    let error = format!(
        "{:#}",
        load_obj(&write(&dir, "cont.obj", continued)).unwrap_err()
    );
    assert!(
        error.contains("cont.obj:7:"),
        "lines keep their numbers: {error}"
    );
    let fine = load(&write(
        &dir,
        "cont_ok.obj",
        &continued[..continued.len() - 8],
    ));
    assert_eq!(fine.triangle_count(), 1);
    assert_eq!(fine.aabb_max, Vec3::new(1.0, 1.0, 0.0));
}

#[test]
fn models_that_would_draw_nothing_or_nearly_say_so() {
    let dir = scratch_dir("features_silent");
    let flat = load(&write(
        &dir,
        "flat.obj",
        "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n",
    ));
    assert!(warnings(&flat).contains("zero area"), "{}", warnings(&flat));
    let far = "v 100 0 0\nv 100 1 0\nv 100 0 1\nf 1 2 3\nf 1 3 2\n";
    let far = load(&write(&dir, "far.obj", far));
    let said = warnings(&far);
    assert!(
        said.contains("far.obj") && said.contains("orbits the origin"),
        "{said}"
    );
    // The flags it offers frame the model: it fills the view when they are used.
    let flags = said
        .split("frame it with ")
        .nth(1)
        .unwrap()
        .split_whitespace();
    let model = dir.join("far.obj").display().to_string();
    let arguments = ["step01_basic", "--model", &model, "--size", "64x48"];
    let arguments = arguments.into_iter().chain(flags);
    let options = Options::try_parse_from(arguments).unwrap();
    let context = HeadlessContext::new().unwrap();
    let mut lab = Lab::new(&context.gl, tests::step(1), &options).unwrap();
    let image = render_float(&context, &mut lab, 64, 48).unwrap();
    let drawn = (0..64 * 48)
        .filter(|i| {
            (image.rgb(i % 64, i / 64) - CLEAR_COLOUR)
                .abs()
                .max_element()
                > 1e-3
        })
        .count();
    assert!(drawn > 300, "{drawn} of 3072 pixels");
    let normals = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1e-20\nvn 0 0 1e20\nf 1//1 2//2 3//1\n";
    let data = load(&write(&dir, "normals.obj", normals));
    for v in &data.vertices {
        assert!((v.normal - Vec3::Z).length() < 1e-6, "{}", v.normal);
    }
    assert!(
        warnings(&data).contains("scaled to length 1"),
        "{}",
        warnings(&data)
    );
    // Many triangles drawn over each other: each frame shades them all, slowly.
    let stacked = format!("v -1 -1 0\nv 1 -1 0\nv 0 1 0\n{}", "f 1 2 3\n".repeat(500));
    let data = load(&write(&dir, "stacked.obj", stacked));
    assert!(
        warnings(&data).contains("500 triangles cover"),
        "{}",
        warnings(&data)
    );
    let quad = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n";
    let quad = load(&write(&dir, "quad.obj", quad));
    assert!(quad.warnings.is_empty(), "{:?}", quad.warnings);
}

#[test]
fn a_macro_bomb_is_refused_and_line_directives_point_into_the_file() {
    let dir = scratch_dir("features_shaders");
    let mut bomb = String::from("#version 330\nout vec4 fragmentColor;\n#define A0 1.0\n");
    for n in 0..40 {
        bomb += &format!("#define A{} A{n} + A{n}\n", n + 1);
    }
    bomb += "void main() { fragmentColor = vec4(A40); }\n";
    let path = write(&dir, "bomb.glsl", &bomb);
    let error = format!("{:#}", shader::read_source(&path).unwrap_err());
    assert!(
        error.contains("bomb.glsl:44:") && error.contains("out of memory"),
        "{error}"
    );

    let context = HeadlessContext::new().unwrap();
    let text = "#version 330\nout vec4 fragmentColor;\n#line 99999\nvoid main()\n{\n    oops;\n}\n";
    let path = write(&dir, "line.glsl", text);
    let error = load_program(
        &context.gl,
        &lab_render::shader::vertex_shader_path(),
        &path,
    )
    .err()
    .unwrap();
    let error = format!("{error:#}");
    assert!(error.contains("line.glsl:6:"), "{error}");
    assert!(!error.contains(":100001:"), "{error}");
}

#[test]
fn a_size_too_large_says_so() {
    let error = lab_scene::cli::parse_size("99999999999x1").unwrap_err();
    assert!(
        error.contains("too large") && error.contains("99999999999"),
        "{error}"
    );
}

#[test]
fn weights_colours_and_mixed_corners_are_read_and_broken_lines_named() {
    let dir = scratch_dir("features_vertex_forms");
    // A weight divides the position; MeshLab-style colours are read past; one face
    // with texture coordinates and one without, in one mesh; a corner without a normal.
    let obj = "v 0 0 0 1\nv 2 0 0 2\nv 0 1 0 0.2 0.4 0.6\nv 0 0 1\nvt 0.5 0.25\nvn 0 0 1\n\
               f 1/1/1 2/1/1 3/1/1\nf 1 3 4\n";
    let data = load(&write(&dir, "forms.obj", obj));
    assert_eq!(data.triangle_count(), 2);
    assert_eq!(
        data.aabb_max,
        Vec3::new(1.0, 1.0, 1.0),
        "`v 2 0 0 2` is (1, 0, 0)"
    );
    let corner = |triangle: usize, k: usize| data.vertices[data.indices[3 * triangle + k] as usize];
    assert_eq!(corner(0, 1).tex_coord, Vec2::new(0.5, 0.25));
    assert_eq!(corner(1, 2).tex_coord, Vec2::ZERO, "no `vt`: 0, 0");
    assert_eq!(corner(0, 0).normal, Vec3::Z);
    let n = corner(1, 2).normal;
    assert!(
        (n - Vec3::X).length() < 1e-5,
        "a smooth normal, the face's own: {n}"
    );
    let said = warnings(&data);
    assert!(
        said.contains("forms.obj:8:") && said.contains("normals and some not"),
        "{said}"
    );

    let error =
        |name: &str, text: &str| format!("{:#}", load_obj(&write(&dir, name, text)).unwrap_err());
    let e = error("w0.obj", "v 0 0 0\nv 1 0 0 0\nv 0 1 0\nf 1 2 3\n");
    assert!(
        e.contains("w0.obj:2:") && e.contains("(w)") && e.contains("`0`"),
        "{e}"
    );
    let e = error("five.obj", "v 0 0 0 1 1\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    assert!(e.contains("five.obj:1:") && e.contains("not 5"), "{e}");
    let e = error("later.obj", "v 0 0 0\nv 1 0 0\nf 1 2 3\nv 0 1 0\n");
    assert!(
        e.contains("later.obj:3:") && e.contains("`v` number 3") && e.contains("further down"),
        "{e}"
    );
    let e = error(
        "vt.obj",
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0.5\nf 1/1 2/1 3/1\n",
    );
    assert!(
        e.contains("vt.obj:4:") && e.contains("`vt` takes 2 numbers"),
        "{e}"
    );
    let e = error(
        "back.obj",
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/-2 2/1 3/1\n",
    );
    assert!(
        e.contains("back.obj:5:") && e.contains("`vt` number -2"),
        "{e}"
    );
}
