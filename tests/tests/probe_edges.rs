//! The probe where the reference used to be inexact: a floor running under the camera
//! (its triangles reach behind the eye, and GL clips them), pixel centres exactly on an
//! edge shared by two triangles (GL's fill rule draws one of them), pixel centres on a
//! model's boundary, and a pixel where the GPU drew what may show instead.
//!
//! The models are written here as a user would write them. With the camera straight in
//! front of a model centred on the origin, in a 65×65 frame, the image's middle row and
//! column are pixel centres, and a square's diagonal runs through pixel centres too.

use std::path::{Path, PathBuf};

use common::glam::{DVec2, DVec3};
use common::Options;
use lab_check::probe::{self, Difference, Probe};
use lab_render::headless::HeadlessContext;
use lab_render::Lab;
use tests::reference::input::CLEAR_COLOUR;
use tests::reference::pixel::{PixelProbe, Seen, Shaded};
use tests::reference::sampling::srgb_code;
use tests::reference::shading::FragmentInput;
use tests::{scratch_dir, step};

const SIDE: u32 = 65;
const MIDDLE: u32 = SIDE / 2;

/// Three flat colours step 1 draws as they are.
const MTL: &str = "newmtl red\nKd 1 0 0\nnewmtl green\nKd 0 1 0\nnewmtl blue\nKd 0 0 1\n";

fn write_model(name: &str, obj: &str) -> PathBuf {
    let dir = scratch_dir(name);
    std::fs::write(dir.join("colours.mtl"), MTL).unwrap();
    let path = dir.join("model.obj");
    std::fs::write(&path, format!("mtllib colours.mtl\n{obj}")).unwrap();
    path
}

/// A square split along its diagonal from (−1, −1) to (1, 1): red below it, blue above.
fn diagonal_square() -> PathBuf {
    write_model(
        "probe_edges_diagonal",
        "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nvn 0 0 1\n\
         usemtl red\nf 1//1 2//1 3//1\nusemtl blue\nf 1//1 3//1 4//1\n",
    )
}

/// Three quarters of a diamond around the origin: red upper right, green upper left,
/// blue lower left, nothing lower right. Its edges along the axes are horizontal and
/// vertical on screen, through pixel centres: two shared, two on its boundary.
fn pinwheel() -> PathBuf {
    write_model(
        "probe_edges_pinwheel",
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv -1 0 0\nv 0 -1 0\nvn 0 0 1\n\
         usemtl red\nf 1//1 2//1 3//1\nusemtl green\nf 1//1 3//1 4//1\n\
         usemtl blue\nf 1//1 4//1 5//1\n",
    )
}

/// Step 1 (the material's colour, unlit) with the camera straight in front, the light
/// (and its marker) above the view.
fn lab(gl: &std::sync::Arc<common::glow::Context>, model: &Path) -> Lab {
    let options = Options {
        model: Some(model.to_path_buf()),
        camera_yaw: Some(0.0),
        camera_pitch: Some(0.0),
        camera_distance: Some(4.0),
        light_yaw: Some(180.0),
        light_pitch: Some(-80.0),
        light_distance: Some(3.0),
        ..Options::with_size(SIDE, SIDE)
    };
    Lab::new(gl, step(1), &options).unwrap()
}

/// What the screen shows, by its colour: a material's name or `none`.
fn drawn(screen: [u8; 3]) -> &'static str {
    let clear = CLEAR_COLOUR.as_dvec3();
    let background = [clear.x, clear.y, clear.z].map(srgb_code);
    let known = [
        ([255, 0, 0], "red"),
        ([0, 255, 0], "green"),
        ([0, 0, 255], "blue"),
        (background, "none"),
    ];
    let distance = |c: [u8; 3]| (0..3).map(|k| c[k].abs_diff(screen[k]) as u32).sum::<u32>();
    let (colour, name) = known.iter().min_by_key(|(c, _)| distance(*c)).unwrap();
    assert!(distance(*colour) <= 6, "the screen shows {screen:?}");
    name
}

fn name(seen: &Seen) -> &str {
    match seen {
        Seen::Nothing => "none",
        Seen::LightMarker => "light marker",
        Seen::Surface(s) => &s.material,
    }
}

/// The probe at `pixel`: the reference names what the GPU drew, and the colour agrees.
fn probe_agrees(
    gl: &std::sync::Arc<common::glow::Context>,
    lab: &mut Lab,
    pixel: [u32; 2],
) -> Probe {
    let p = probe::probe(gl, lab, pixel).unwrap();
    let here = format!("pixel {pixel:?}:\n{p}");
    assert_eq!(name(&p.reference.seen), drawn(p.screen), "{here}");
    match probe::difference(&p.reference, p.screen) {
        None | Some(Difference::Codes(0..=1)) => {}
        other => panic!("{here}\n{other:?}"),
    }
    p
}

fn other_names(p: &Probe) -> Vec<&str> {
    p.reference.others.iter().map(name).collect()
}

#[test]
fn pixels_on_a_shared_diagonal_name_the_triangle_the_gpu_drew() {
    let context = HeadlessContext::new().unwrap();
    let gl = &context.gl;
    let mut lab = lab(gl, &diagonal_square());
    // The square spans about 13 to 52; its diagonal runs through the centres x + y = 64.
    for x in 14..=50 {
        let on = probe_agrees(gl, &mut lab, [x, 64 - x]);
        let seen = name(&on.reference.seen);
        let other = if seen == "red" { "blue" } else { "red" };
        assert_eq!(other_names(&on), [other], "pixel {x},{}:\n{on}", 64 - x);
        let edge = format!("\nedge = {other} (triangle ");
        assert!(on.to_string().contains(&edge), "{on}");
        // Beside the diagonal, each side is sure.
        let below = probe_agrees(gl, &mut lab, [x, 65 - x]);
        assert_eq!(name(&below.reference.seen), "red");
        assert!(below.reference.others.is_empty(), "{below}");
        let above = probe_agrees(gl, &mut lab, [x, 63 - x]);
        assert_eq!(name(&above.reference.seen), "blue");
    }
}

#[test]
fn centres_on_horizontal_vertical_and_boundary_edges_are_drawn_as_the_gpu_draws_them() {
    let context = HeadlessContext::new().unwrap();
    let gl = &context.gl;
    let mut lab = lab(gl, &pinwheel());
    // The middle row: the blue–green edge left of the centre, red's lower boundary right
    // of it; the middle column: the green–red edge above, blue's right boundary below.
    for k in (14..=50).filter(|&k| k != MIDDLE) {
        for pixel in [[k, MIDDLE], [MIDDLE, k]] {
            let p = probe_agrees(gl, &mut lab, pixel);
            assert_eq!(p.reference.others.len(), 1, "pixel {pixel:?}:\n{p}");
        }
    }
    // The centre, a corner of all three: red, by the same rule.
    let centre = probe_agrees(gl, &mut lab, [MIDDLE, MIDDLE]);
    assert_eq!(name(&centre.reference.seen), "red");
    assert_eq!(other_names(&centre), ["green", "blue"]);
    // A pixel on the boundary: the background shows, and the reference says blue may.
    let boundary = probe_agrees(gl, &mut lab, [MIDDLE, MIDDLE + 5]);
    assert_eq!(name(&boundary.reference.seen), "none");
    assert_eq!(other_names(&boundary), ["blue"]);
    let text = boundary.to_string();
    assert!(
        text.contains("material = none\nedge = blue (triangle 2) may show"),
        "{text}"
    );
    // Red's lower boundary is drawn; the background may show instead.
    let boundary = probe_agrees(gl, &mut lab, [MIDDLE + 5, MIDDLE]);
    assert_eq!(name(&boundary.reference.seen), "red");
    assert_eq!(other_names(&boundary), ["none"]);
}

/// Runs a step's command line in the student's program.
fn run_step(n: usize, args: &[&str]) -> (bool, String, String) {
    tests::run_lab(env!("CARGO_BIN_EXE_lab_step"), n, args)
}

/// A probe's `name = value` line.
fn value(stdout: &str, name: &str) -> String {
    let prefix = format!("{name} = ");
    let line = stdout.lines().find(|l| l.starts_with(&prefix));
    line.unwrap_or_else(|| panic!("no {name} line in {stdout}"))[prefix.len()..].to_string()
}

#[test]
fn a_floor_running_under_the_camera_is_probed_where_the_gpu_draws_it() {
    // A floor far wider than the view, the camera a little above it looking down.
    let dir = scratch_dir("probe_edges_floor");
    std::fs::write(
        dir.join("floor.obj"),
        "mtllib floor.mtl\nv -50 0 50\nv 50 0 50\nv 50 0 -50\nv -50 0 -50\nvn 0 1 0\n\
         usemtl floor\nf 1//1 2//1 3//1 4//1\n",
    )
    .unwrap();
    std::fs::write(dir.join("floor.mtl"), "newmtl floor\nKd 0.6 0.5 0.4\n").unwrap();
    let floor = dir.join("floor.obj");
    for pixel in ["80,110", "80,70", "3,118", "150,64"] {
        let (ok, stdout, stderr) = run_step(
            3,
            &[
                "--model",
                floor.to_str().unwrap(),
                "--size",
                "160x120",
                "--camera-pitch=-20",
                "--camera-distance",
                "3",
                "--probe",
                pixel,
            ],
        );
        assert!(ok, "{stderr}");
        assert_eq!(
            value(&stdout, "material"),
            "floor",
            "pixel {pixel}:\n{stdout}"
        );
        let difference = value(&stdout, "difference");
        assert!(
            difference.starts_with("0 codes") || difference.starts_with("1 codes"),
            "pixel {pixel}:\n{stdout}"
        );
    }
}

#[test]
fn the_command_line_probe_on_a_diagonal_names_the_gpu_s_triangle() {
    let square = diagonal_square();
    let (ok, stdout, stderr) = run_step(
        1,
        &[
            "--model",
            square.to_str().unwrap(),
            "--size",
            "65x65",
            "--camera-yaw",
            "0",
            "--camera-pitch",
            "0",
            "--camera-distance",
            "4",
            "--light-yaw",
            "180",
            "--light-pitch=-80",
            "--light-distance",
            "3",
            "--probe",
            "32,32",
        ],
    );
    assert!(ok, "{stderr}");
    let screen = value(&stdout, "screen");
    let material = value(&stdout, "material");
    let expected = match screen.as_str() {
        "(255, 0, 0)" => "red",
        "(0, 0, 255)" => "blue",
        other => panic!("the GPU drew {other}:\n{stdout}"),
    };
    assert_eq!(material, expected, "{stdout}");
    assert!(
        value(&stdout, "edge").contains("may show here instead"),
        "{stdout}"
    );
    assert_eq!(
        value(&stdout, "difference"),
        "0 codes of 3 allowed",
        "{stdout}"
    );
}

/// A red surface, as the reference shades it.
fn red(triangle: usize) -> Seen {
    let red = DVec3::new(1.0, 0.0, 0.0);
    Seen::Surface(Box::new(Shaded {
        material: "red".into(),
        triangle,
        notes: Vec::new(),
        transparent: false,
        alpha: 1.0,
        input: FragmentInput {
            view_space_normal: DVec3::Z,
            view_space_position: DVec3::new(0.0, 0.0, -4.0),
            tex_coord: DVec2::ZERO,
        },
        terms: Vec::new(),
        colour: red,
        range: [red; 2],
    }))
}

/// Where the GPU's f32 arithmetic puts an edge on the other side of a centre than the
/// reference's, the probe says that the GPU drew what may show there, not that the
/// shader is wrong; where the screen is neither, the difference stands.
#[test]
fn the_probe_cannot_say_where_the_gpu_drew_the_other_side_of_an_edge() {
    let clear = CLEAR_COLOUR.as_dvec3();
    let background = [clear.x, clear.y, clear.z].map(srgb_code);
    let at_edge = PixelProbe {
        x: 10,
        y: 20,
        seen: red(4),
        others: vec![Seen::Nothing],
    };
    assert_eq!(
        probe::difference(&at_edge, background),
        Some(Difference::OtherSide("the background".into()))
    );
    assert_eq!(
        probe::difference(&at_edge, [255, 0, 1]),
        Some(Difference::Codes(1))
    );
    assert_eq!(
        probe::difference(&at_edge, [0, 0, 255]),
        Some(Difference::Codes(255))
    );
    let probe = Probe {
        reference: at_edge,
        gpu: [clear.x as f32, clear.y as f32, clear.z as f32, 1.0],
        screen: background,
    };
    let text = probe.to_string();
    assert!(
        text.contains("difference = cannot say: the pixel's centre is on an edge, and the GPU drew the background here instead of red (triangle 4)"),
        "{text}"
    );
    assert!(!text.contains("allowed"), "{text}");
    // The background where the GPU drew red: the reference's surface shows instead.
    let background_at_edge = PixelProbe {
        x: 10,
        y: 20,
        seen: Seen::Nothing,
        others: vec![red(4)],
    };
    assert_eq!(
        probe::difference(&background_at_edge, [255, 0, 0]),
        Some(Difference::OtherSide("red (triangle 4)".into()))
    );
    assert_eq!(probe::difference(&background_at_edge, background), None);
}

/// A 1 cm square seen from 4 cm: far nearer than the original's near plane (0.1), so the
/// lab draws it between planes scaled to it, and the reference must use the same planes
/// or it clips the square away and calls its middle background.
#[test]
fn a_centimetre_model_up_close_is_seen_by_the_reference_too() {
    let model = write_model(
        "probe_edges_centimetre",
        "v -0.005 -0.005 0\nv 0.005 -0.005 0\nv 0.005 0.005 0\nv -0.005 0.005 0\nvn 0 0 1\n\
         usemtl red\nf 1//1 2//1 3//1\nf 1//1 3//1 4//1\n",
    );
    let context = HeadlessContext::new().unwrap();
    let gl = &context.gl;
    let options = Options {
        model: Some(model),
        camera_yaw: Some(0.0),
        camera_pitch: Some(0.0),
        camera_distance: Some(0.04),
        light_yaw: Some(180.0),
        light_pitch: Some(-80.0),
        light_distance: Some(0.03),
        ..Options::with_size(SIDE, SIDE)
    };
    let mut lab = Lab::new(gl, step(1), &options).unwrap();
    let p = probe_agrees(gl, &mut lab, [MIDDLE, MIDDLE]);
    assert_eq!(name(&p.reference.seen), "red", "{p}");
}
