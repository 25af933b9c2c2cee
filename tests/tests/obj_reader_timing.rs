//! The two OBJ readers timed against each other in the debug build (a benchmark, not a
//! test: ignored, and it asserts nothing about time). Run with
//! `cargo test -p tests --test obj_reader_timing -- --ignored --nocapture`.

use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

use common::tools::{load_obj_fast, load_obj_with_tobj};

const RUNS: usize = 7;

/// The bench's sphere: 500 × 500, every corner `v/vt/vn`, 500k triangles.
fn sphere() -> String {
    let (segments, rings) = (500usize, 500usize);
    let mut out = String::from("# 500000 triangle sphere\n");
    for ring in 0..=rings {
        let polar = std::f32::consts::PI * ring as f32 / rings as f32;
        for segment in 0..=segments {
            let azimuth = std::f32::consts::TAU * segment as f32 / segments as f32;
            let (x, y, z) = (
                polar.sin() * azimuth.sin(),
                polar.cos(),
                polar.sin() * azimuth.cos(),
            );
            writeln!(out, "v {x:.6} {y:.6} {z:.6}").unwrap();
            let (u, v) = (
                segment as f32 / segments as f32,
                1.0 - ring as f32 / rings as f32,
            );
            writeln!(out, "vt {u:.6} {v:.6}").unwrap();
            writeln!(out, "vn {x:.6} {y:.6} {z:.6}").unwrap();
        }
    }
    let row = segments + 1;
    for ring in 0..rings {
        for segment in 0..segments {
            let top = ring * row + segment + 1;
            let bottom = top + row;
            for [a, b, c] in [[top, bottom, top + 1], [top + 1, bottom, bottom + 1]] {
                writeln!(out, "f {a}/{a}/{a} {b}/{b}/{b} {c}/{c}/{c}").unwrap();
            }
        }
    }
    out
}

/// Written as Blender 4's exporter writes a scene: a header, `mtllib`, then per object
/// `o`, its `v`, `vn`, `vt`, `s`, `usemtl` and faces (`f v/vt/vn`, indices across the
/// file): a smooth UV sphere of quads with triangle fans at the poles, a flat cylinder
/// with 64-gon caps, a flat subdivided plane, a cube.
fn blender_scene() -> (String, String) {
    let mut out = String::from("# Blender 4.1.1\n# www.blender.org\nmtllib scene.mtl\n");
    let (mut nv, mut nt, mut nn) = (0usize, 0usize, 0usize);
    // The sphere: 480 segments, 481 rings of vertices between the poles.
    let (segments, rings) = (480usize, 480usize);
    out += "o Sphere\n";
    let top = nv + 1;
    writeln!(out, "v 0.000000 1.000000 0.000000").unwrap();
    for ring in 1..rings {
        let polar = std::f32::consts::PI * ring as f32 / rings as f32;
        for segment in 0..segments {
            let azimuth = std::f32::consts::TAU * segment as f32 / segments as f32;
            let p = (
                polar.sin() * azimuth.cos(),
                polar.cos(),
                polar.sin() * azimuth.sin(),
            );
            writeln!(out, "v {:.6} {:.6} {:.6}", p.0, p.1, p.2).unwrap();
        }
    }
    writeln!(out, "v 0.000000 -1.000000 0.000000").unwrap();
    let bottom = top + 1 + (rings - 1) * segments;
    let at = |ring: usize, segment: usize| top + 1 + (ring - 1) * segments + segment % segments;
    // Smooth: a normal per position, in the same order.
    writeln!(out, "vn -0.0000 1.0000 -0.0000").unwrap();
    for ring in 1..rings {
        let polar = std::f32::consts::PI * ring as f32 / rings as f32;
        for segment in 0..segments {
            let azimuth = std::f32::consts::TAU * segment as f32 / segments as f32;
            let n = (
                polar.sin() * azimuth.cos(),
                polar.cos(),
                polar.sin() * azimuth.sin(),
            );
            writeln!(out, "vn {:.4} {:.4} {:.4}", n.0, n.1, n.2).unwrap();
        }
    }
    writeln!(out, "vn -0.0000 -1.0000 -0.0000").unwrap();
    // A texture coordinate per grid corner, the seam duplicated.
    let uv = |ring: usize, segment: usize| nt + 1 + ring * (segments + 1) + segment;
    for ring in 0..=rings {
        for segment in 0..=segments {
            let (u, v) = (
                segment as f32 / segments as f32,
                1.0 - ring as f32 / rings as f32,
            );
            writeln!(out, "vt {u:.6} {v:.6}").unwrap();
        }
    }
    out += "s 1\nusemtl Gold\n";
    let corner = |out: &mut String, v: usize, t: usize, n: usize| {
        write!(out, " {v}/{t}/{n}").unwrap();
    };
    let normal_of = |v: usize| v - top + nn + 1;
    for segment in 0..segments {
        out += "f";
        corner(&mut out, top, uv(0, segment), normal_of(top));
        corner(
            &mut out,
            at(1, segment),
            uv(1, segment),
            normal_of(at(1, segment)),
        );
        let next = at(1, segment + 1);
        corner(&mut out, next, uv(1, segment + 1), normal_of(next));
        out += "\n";
    }
    for ring in 1..rings - 1 {
        for segment in 0..segments {
            out += "f";
            for (r, s) in [
                (ring, segment),
                (ring + 1, segment),
                (ring + 1, segment + 1),
                (ring, segment + 1),
            ] {
                let v = at(r, s);
                corner(&mut out, v, uv(r, s), normal_of(v));
            }
            out += "\n";
        }
    }
    for segment in 0..segments {
        out += "f";
        let (a, b) = (at(rings - 1, segment), at(rings - 1, segment + 1));
        corner(&mut out, a, uv(rings - 1, segment), normal_of(a));
        corner(&mut out, bottom, uv(rings, segment), normal_of(bottom));
        corner(&mut out, b, uv(rings - 1, segment + 1), normal_of(b));
        out += "\n";
    }
    nv = bottom;
    nn += bottom - top + 1;
    nt += (rings + 1) * (segments + 1);

    // A flat-shaded cylinder: 64 sides, an n-gon at each end, a normal per face.
    let sides = 64usize;
    out += "o Cylinder\n";
    for end in [1.0f32, -1.0] {
        for side in 0..sides {
            let a = std::f32::consts::TAU * side as f32 / sides as f32;
            writeln!(out, "v {:.6} {:.6} {:.6}", 3.0 + a.cos(), end, a.sin()).unwrap();
        }
    }
    for side in 0..sides {
        let a = std::f32::consts::TAU * (side as f32 + 0.5) / sides as f32;
        writeln!(out, "vn {:.4} 0.0000 {:.4}", a.cos(), a.sin()).unwrap();
    }
    out += "vn -0.0000 1.0000 -0.0000\nvn -0.0000 -1.0000 -0.0000\n";
    for side in 0..=sides {
        writeln!(out, "vt {:.6} 0.000000", side as f32 / sides as f32).unwrap();
        writeln!(out, "vt {:.6} 1.000000", side as f32 / sides as f32).unwrap();
    }
    for side in 0..sides {
        let a = std::f32::consts::TAU * side as f32 / sides as f32;
        writeln!(
            out,
            "vt {:.6} {:.6}",
            0.5 + 0.5 * a.cos(),
            0.5 + 0.5 * a.sin()
        )
        .unwrap();
    }
    out += "s 0\nusemtl Steel\n";
    let (v0, t0, n0) = (nv + 1, nt + 1, nn + 1);
    for side in 0..sides {
        let next = (side + 1) % sides;
        let (t_low, t_high) = (t0 + 2 * side, t0 + 2 * side + 1);
        writeln!(
            out,
            "f {}/{}/{n} {}/{}/{n} {}/{}/{n} {}/{}/{n}",
            v0 + side,
            t_high,
            v0 + sides + side,
            t_low,
            v0 + sides + next,
            t_low + 2,
            v0 + next,
            t_high + 2,
            n = n0 + side
        )
        .unwrap();
    }
    let cap_uv = t0 + 2 * (sides + 1);
    out += "f";
    for side in 0..sides {
        write!(out, " {}/{}/{}", v0 + side, cap_uv + side, n0 + sides).unwrap();
    }
    out += "\nf";
    for side in (0..sides).rev() {
        write!(
            out,
            " {}/{}/{}",
            v0 + sides + side,
            cap_uv + side,
            n0 + sides + 1
        )
        .unwrap();
    }
    out += "\n";
    nv += 2 * sides;
    nn += sides + 2;
    nt += 2 * (sides + 1) + sides;

    // A flat plane of 100 × 100 quads.
    let cells = 100usize;
    out += "o Plane\n";
    for row in 0..=cells {
        for column in 0..=cells {
            let (x, z) = (column as f32 / 10.0 - 5.0, row as f32 / 10.0 - 5.0);
            writeln!(out, "v {x:.6} -1.200000 {z:.6}").unwrap();
        }
    }
    out += "vn -0.0000 1.0000 -0.0000\n";
    for row in 0..=cells {
        for column in 0..=cells {
            let (u, v) = (column as f32 / cells as f32, row as f32 / cells as f32);
            writeln!(out, "vt {u:.6} {v:.6}").unwrap();
        }
    }
    out += "s 0\nusemtl Floor\n";
    let grid = |row: usize, column: usize| row * (cells + 1) + column;
    for row in 0..cells {
        for column in 0..cells {
            out += "f";
            for (r, c) in [
                (row, column),
                (row + 1, column),
                (row + 1, column + 1),
                (row, column + 1),
            ] {
                let k = grid(r, c);
                write!(out, " {}/{}/{}", nv + 1 + k, nt + 1 + k, nn + 1).unwrap();
            }
            out += "\n";
        }
    }
    nv += (cells + 1) * (cells + 1);
    nt += (cells + 1) * (cells + 1);
    nn += 1;

    // A cube, shaded flat, in the gold.
    out += "o Cube\n";
    for (x, y, z) in [
        (1, 1, -1),
        (1, -1, -1),
        (1, 1, 1),
        (1, -1, 1),
        (-1, 1, -1),
        (-1, -1, -1),
        (-1, 1, 1),
        (-1, -1, 1),
    ] {
        writeln!(
            out,
            "v {:.6} {:.6} {:.6}",
            x as f32 * 0.3 - 3.0,
            y as f32 * 0.3,
            z as f32 * 0.3
        )
        .unwrap();
    }
    out += "vn -0.0000 1.0000 -0.0000\nvn -0.0000 -0.0000 1.0000\nvn -1.0000 -0.0000 -0.0000\n\
            vn -0.0000 -1.0000 -0.0000\nvn 1.0000 -0.0000 -0.0000\nvn -0.0000 -0.0000 -1.0000\n";
    out +=
        "vt 0.625000 0.500000\nvt 0.375000 0.500000\nvt 0.625000 0.750000\nvt 0.375000 0.750000\n";
    out += "s 0\nusemtl Gold\n";
    for (face, normal) in [
        ([1, 5, 7, 3], 1),
        ([4, 3, 7, 8], 2),
        ([8, 7, 5, 6], 3),
        ([6, 2, 4, 8], 4),
        ([2, 1, 3, 4], 5),
        ([6, 5, 1, 2], 6),
    ] {
        out += "f";
        for (k, v) in face.iter().enumerate() {
            write!(out, " {}/{}/{}", nv + v, nt + 1 + k, nn + normal).unwrap();
        }
        out += "\n";
    }
    let mtl = "# Blender 4.1.1 MTL File: 'None'\n# www.blender.org\n\n\
               newmtl Floor\nNs 250.000000\nKa 1.000000 1.000000 1.000000\nKd 0.800000 0.800000 0.800000\n\
               Ks 0.500000 0.500000 0.500000\nKe 0.000000 0.000000 0.000000\nNi 1.450000\nd 1.000000\nillum 2\n\n\
               newmtl Gold\nNs 360.000000\nKa 1.000000 1.000000 1.000000\nKd 0.800000 0.560000 0.120000\n\
               Ks 0.500000 0.500000 0.500000\nKe 0.000000 0.000000 0.000000\nNi 1.450000\nd 1.000000\nillum 3\n\n\
               newmtl Steel\nNs 120.000000\nKa 1.000000 1.000000 1.000000\nKd 0.500000 0.500000 0.520000\n\
               Ks 0.500000 0.500000 0.500000\nKe 0.000000 0.000000 0.000000\nNi 1.450000\nd 1.000000\nillum 3\n";
    (out, mtl.to_string())
}

fn median(mut times: Vec<f64>) -> (f64, f64, f64) {
    times.sort_by(f64::total_cmp);
    (times[times.len() / 2], times[0], times[times.len() - 1])
}

/// The whole load (`load_obj` as the window calls it) with each reader, alternating.
fn time_loads(name: &str, path: &Path) {
    let (mut fast, mut tobj) = (Vec::new(), Vec::new());
    let data = load_obj_with_tobj(path).unwrap();
    let taken = load_obj_fast(path)
        .unwrap()
        .expect("in the fast reader's subset");
    assert_eq!(data.indices.len(), taken.indices.len());
    for run in 0..RUNS {
        for which in [run % 2, 1 - run % 2] {
            let start = Instant::now();
            if which == 0 {
                load_obj_fast(path).unwrap().unwrap();
                fast.push(start.elapsed().as_secs_f64() * 1000.0);
            } else {
                load_obj_with_tobj(path).unwrap();
                tobj.push(start.elapsed().as_secs_f64() * 1000.0);
            }
        }
    }
    let (f, t) = (median(fast), median(tobj));
    println!(
        "{name}: {} triangles, {:.1} MB; whole load, median of {RUNS}: kernels {:.0} ms ({:.0}–{:.0}), tobj {:.0} ms ({:.0}–{:.0}): tobj/kernels {:.2}×",
        data.triangle_count(),
        std::fs::metadata(path).unwrap().len() as f64 / 1e6,
        f.0, f.1, f.2, t.0, t.1, t.2, t.0 / f.0
    );
}

/// The parsers alone, on the text in memory: kernels' `Geometry` against
/// `tobj::load_obj_buf` with the lab's options, alternating.
fn time_parsers(name: &str, text: &str) {
    let options = tobj::LoadOptions {
        single_index: true,
        triangulate: false,
        ignore_points: true,
        ignore_lines: true,
    };
    let (mut fast, mut tobj) = (Vec::new(), Vec::new());
    for run in 0..RUNS {
        for which in [run % 2, 1 - run % 2] {
            let start = Instant::now();
            if which == 0 {
                let mut geometry = kernels::obj::Geometry::default();
                let mut ids = std::collections::HashMap::new();
                let mut reader = text.as_bytes();
                kernels::obj::read_lines(&mut reader, &mut |_, line| {
                    match geometry.line(line)? {
                        kernels::obj::Line::Group => geometry.group(),
                        kernels::obj::Line::UseMaterial(name) => {
                            let next = ids.len();
                            let id = *ids.entry(name.to_string()).or_insert(next);
                            geometry.use_material(Some(id));
                        }
                        _ => {}
                    }
                    Some(())
                })
                .unwrap()
                .unwrap();
                let (vertices, _) = geometry.finish();
                assert!(!vertices.is_empty());
                fast.push(start.elapsed().as_secs_f64() * 1000.0);
            } else {
                let (models, _) = tobj::load_obj_buf(&mut text.as_bytes(), &options, |_| {
                    Ok((Vec::new(), Default::default()))
                })
                .unwrap();
                assert!(!models.is_empty());
                tobj.push(start.elapsed().as_secs_f64() * 1000.0);
            }
        }
    }
    let (f, t) = (median(fast), median(tobj));
    println!(
        "{name}: parsers alone, median of {RUNS}: kernels {:.0} ms ({:.0}–{:.0}), tobj {:.0} ms ({:.0}–{:.0}): tobj/kernels {:.2}×",
        f.0, f.1, f.2, t.0, t.1, t.2, t.0 / f.0
    );
}

#[test]
#[ignore = "a benchmark: run it alone with --ignored --nocapture"]
fn obj_readers_in_the_debug_build() {
    let folder = std::env::temp_dir().join(format!("obj-reader-timing-{}", std::process::id()));
    std::fs::create_dir_all(&folder).unwrap();
    let sphere_text = sphere();
    let sphere_path = folder.join("sphere.obj");
    std::fs::write(&sphere_path, &sphere_text).unwrap();
    let (scene_text, mtl) = blender_scene();
    let scene_path = folder.join("scene.obj");
    std::fs::write(&scene_path, &scene_text).unwrap();
    std::fs::write(folder.join("scene.mtl"), mtl).unwrap();
    time_loads("sphere", &sphere_path);
    time_loads("Blender scene", &scene_path);
    time_parsers("sphere", &sphere_text);
    time_parsers("Blender scene", &scene_text);
    std::fs::remove_dir_all(&folder).unwrap();
}
