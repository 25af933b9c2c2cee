//! The fast OBJ reader gives exactly what tobj gives, for every file it takes; files
//! outside its subset are left to tobj.

use std::fs;
use std::path::Path;

use lab_scene::obj::{load_obj, ObjData};
use lab_testkit::{load_obj_fast, load_obj_with_tobj};
use tests::scratch_dir;

fn assert_same(fast: &ObjData, tobj: &ObjData, what: &str) {
    assert_eq!(fast.vertices, tobj.vertices, "{what}: vertices");
    assert_eq!(fast.indices, tobj.indices, "{what}: indices");
    assert_eq!(fast.chunks, tobj.chunks, "{what}: chunks");
    assert_eq!(fast.materials, tobj.materials, "{what}: materials");
    assert_eq!(
        (fast.aabb_min, fast.aabb_max),
        (tobj.aabb_min, tobj.aabb_max),
        "{what}: bounds"
    );
    assert_eq!(fast.warnings, tobj.warnings, "{what}: warnings");
}

/// Writes `text` and checks the fast reader takes it (or not) and agrees with tobj.
fn check(dir: &Path, name: &str, text: &str, fast_takes_it: bool) {
    let path = dir.join(name);
    fs::write(&path, text).unwrap();
    let tobj = load_obj_with_tobj(&path);
    let fast = load_obj_fast(&path).unwrap();
    assert_eq!(
        fast.is_some(),
        fast_takes_it,
        "{name}: taken by the fast reader"
    );
    match (fast, &tobj) {
        (Some(fast), Ok(tobj)) => assert_same(&fast, tobj, name),
        (Some(_), Err(e)) => panic!("{name}: the fast reader read what tobj rejects: {e:#}"),
        (None, _) => {}
    }
    // And load_obj, whichever reads it, agrees with tobj, errors included.
    match (load_obj(&path), tobj) {
        (Ok(ours), Ok(tobj)) => assert_same(&ours, &tobj, name),
        (Err(a), Err(b)) => assert_eq!(format!("{a:#}"), format!("{b:#}"), "{name}"),
        (a, b) => panic!("{name}: load_obj {:?} but tobj {:?}", a.is_ok(), b.is_ok()),
    }
}

const MTL: &str = "newmtl red\nKd 1 0 0\nnewmtl blue\nKd 0 0 1\nNs 50\n";
const QUAD: &str = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n";

#[test]
fn the_shader_ball_is_read_fast_and_the_same() {
    let path = lab_scene::assets::default_model_path();
    let fast = load_obj_fast(&path)
        .unwrap()
        .expect("the fast reader takes the ball");
    assert_same(&fast, &load_obj_with_tobj(&path).unwrap(), "shader ball");
}

#[test]
fn files_in_the_subset_read_the_same_as_with_tobj() {
    let dir = scratch_dir("obj_fast_same");
    fs::write(dir.join("two.mtl"), MTL).unwrap();
    let cases = [
        ("triangles", format!("{QUAD}f 1 2 3\nf 1 3 4\n")),
        ("quad_and_ngon", format!("{QUAD}v 0.5 1.5 0\nf 1 2 3 4\nf 1 2 3 5 4\n")),
        ("normals", format!("{QUAD}vn 0 0 1\nf 1//1 2//1 3//1 4//1\n")),
        ("texcoords", format!("{QUAD}vt 0 0\nvt 1 0\nvt 1 1 0\nf 1/1 2/2 3/3\n")),
        (
            "all_three",
            format!("{QUAD}vt 0 0\nvt 1 1\nvn 0 0 1\nvn 0 0 -1\nf 1/1/1 2/2/1 3/1/2 4/2/2\nf 1/1/1 3/1/2 4/2/2\n"),
        ),
        ("negative", format!("{QUAD}f -4 -3 -2\nf -4 -2 -1\n")),
        ("crlf_comments_blank", format!("# made by hand\r\n\r\n{}s off\r\nvp 0 0\r\nf 1 2 3\r\n", QUAD.replace('\n', "\r\n"))),
        (
            "groups_share_positions",
            format!("{QUAD}o first\nf 1 2 3\ng second\nf 1 3 4\ng\nf 2 3 4\n"),
        ),
        (
            "materials",
            format!("mtllib two.mtl\n{QUAD}usemtl blue\nf 1 2 3\nusemtl red\nf 1 3 4\nusemtl blue\nf 2 3 4\nusemtl nosuch\nf 1 2 4\n"),
        ),
        ("material_before_library", format!("usemtl red\n{QUAD}f 1 2 3\nmtllib two.mtl\nusemtl red\nf 1 3 4\n")),
        ("missing_library", format!("mtllib nosuch.mtl\n{QUAD}usemtl red\nf 1 2 3\n")),
        ("points_and_lines_as_faces", format!("{QUAD}f 1\nf 1 2\no next\nf 1 2 3\n")),
        ("exponents_and_long_numbers", "v 1e-3 -2.5E2 0.1234567891\nv 1 0 0\nv 0 1 0\nf 1 2 3\n".to_string()),
        ("same_shape_per_mesh", format!("{QUAD}vn 0 0 1\nf 1//1 2//1 3//1\no other\nf 1 3 4\n")),
    ];
    for (name, text) in cases {
        check(&dir, &format!("{name}.obj"), &text, true);
    }
}

#[test]
fn files_outside_the_subset_are_left_to_tobj() {
    let dir = scratch_dir("obj_fast_other");
    let cases = [
        ("lines", format!("{QUAD}l 1 2 3\nf 1 2 3\n")),
        (
            "w_coordinate",
            "v 0 0 0 2\nv 1 0 0\nv 0 1 0\nf 1 2 3\n".to_string(),
        ),
        (
            "vertex_colours",
            "v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 1\nf 1 2 3\n".to_string(),
        ),
        (
            "mixed_texture_coordinates",
            format!("{QUAD}vt 0 0\nf 1/1 2/1 3/1\nf 1 3 4\n"),
        ),
        (
            "defined_later",
            "v 0 0 0\nv 1 0 0\nf 1 2 3\nv 0 1 0\n".to_string(),
        ),
        ("index_zero", format!("{QUAD}f 0 1 2\n")),
        ("out_of_range", format!("{QUAD}f 1 2 9\n")),
        (
            "bad_number",
            "v 0 0 x\nv 1 0 0\nv 0 1 0\nf 1 2 3\n".to_string(),
        ),
        ("empty_face", format!("{QUAD}f\nf 1 2 3\n")),
        ("four_part_corner", format!("{QUAD}f 1/1/1/1 2 3\n")),
        ("vertical_tab", format!("{QUAD}f 1\u{b}2 3 4\n")),
        ("not_ascii", format!("{QUAD}o café\nf 1 2 3\n")),
    ];
    for (name, text) in cases {
        check(&dir, &format!("{name}.obj"), &text, false);
    }
}

/// Small random files from the subset's pieces, checked against tobj.
#[test]
fn random_files_read_the_same_as_with_tobj() {
    let dir = scratch_dir("obj_fast_random");
    fs::write(dir.join("two.mtl"), MTL).unwrap();
    let mut seed = 7u64;
    let mut next = |n: u64| {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (seed >> 33) % n
    };
    let mut taken = 0;
    for file in 0..200 {
        let mut text = String::from("mtllib two.mtl\n");
        let (mut v, mut vt, mut vn) = (0, 0, 0);
        let mut shape = next(4);
        for _ in 0..40 {
            match next(10) {
                0..=2 => {
                    text += &format!("v {} {} {}\n", next(5), next(5) as f32 * 0.25, next(3));
                    v += 1;
                }
                3 => {
                    text += &format!("vt {} {}\n", next(3), next(4) as f32 * 0.5);
                    vt += 1;
                }
                4 => {
                    text += &format!("vn 0 {} 1\n", next(2));
                    vn += 1;
                }
                5 => {
                    let kind = next(4) as usize;
                    text += ["o a\n", "g b\n", "usemtl red\n", "usemtl blue\n"][kind];
                    if kind < 2 {
                        shape = next(4); // a new mesh may use another corner shape
                    }
                }
                // Corners that mix normals and none are read better than tobj reads
                // them (tests/loaders.rs): only files where the two agree are made.
                _ if v >= 3
                    && (shape != 1 || vt > 0)
                    && (shape != 2 || vn > 0)
                    && (shape != 3 || vt > 0 && vn > 0) =>
                {
                    let corners = 3 + next(3);
                    text += "f";
                    for _ in 0..corners {
                        let index = |count: u64, next: &mut dyn FnMut(u64) -> u64| {
                            let i = 1 + next(count);
                            if next(3) == 0 {
                                format!("-{}", count + 1 - i)
                            } else {
                                i.to_string()
                            }
                        };
                        let p = index(v, &mut next);
                        text += &match shape {
                            1 if vt > 0 => format!(" {p}/{}", index(vt, &mut next)),
                            2 if vn > 0 => format!(" {p}//{}", index(vn, &mut next)),
                            3 if vt > 0 && vn > 0 => {
                                format!(" {p}/{}/{}", index(vt, &mut next), index(vn, &mut next))
                            }
                            _ => format!(" {p}"),
                        };
                    }
                    text += "\n";
                }
                _ => {}
            }
        }
        let path = dir.join(format!("random{file}.obj"));
        fs::write(&path, &text).unwrap();
        let tobj = load_obj_with_tobj(&path);
        if let (Some(fast), Ok(tobj)) = (load_obj_fast(&path).unwrap(), &tobj) {
            assert_same(&fast, tobj, &text);
            taken += 1;
        }
        match (load_obj(&path), tobj) {
            (Ok(ours), Ok(tobj)) => assert_same(&ours, &tobj, &text),
            (Err(_), Err(_)) => {}
            (a, b) => panic!("{text}: load_obj {:?} but tobj {:?}", a.is_ok(), b.is_ok()),
        }
    }
    println!("the fast reader took {taken} of 200 random files");
    assert!(
        taken >= 50,
        "too few random files exercise the fast reader: {taken}"
    );
}
