//! One pixel, term by term (`--probe X,Y`): the probe's terms are the reference frame's
//! at that pixel, its `screen` is the screenshot's pixel, its `gpu` is the float frame's,
//! the reference's colour encodes to the screen's code within the check's tolerance,
//! and every step lists exactly the local variables its shader declares.

use common::Options;
use lab_check::probe::{self, Probe};
use lab_render::headless::HeadlessContext;
use lab_render::Lab;
use tests::reference::pixel::{Seen, Shaded};
use tests::reference::{self, Formulas};
use tests::{render_float, render_srgb, scratch_dir, step};

const SIZE: [u32; 2] = [240, 160];

fn options() -> Options {
    Options::with_size(SIZE[0], SIZE[1])
}

fn surface(probe: &Probe) -> &Shaded {
    match &probe.reference.seen {
        Seen::Surface(s) => s,
        other => panic!("no model surface at the pixel: {other:?}"),
    }
}

/// A few interior pixels of each model material of a step's frame.
fn interior_pixels(scene: &reference::Scene) -> Vec<[u32; 2]> {
    let mask = reference::interior_mask(scene);
    let mut by_surface: Vec<Vec<[u32; 2]>> = vec![Vec::new(); scene.surfaces.len()];
    for y in 0..scene.height {
        for x in 0..scene.width {
            let i = (y * scene.width + x) as usize;
            if let (true, Some(hit)) = (mask[i], scene.coverage().at(x as i64, y as i64)) {
                by_surface[scene.triangle_surfaces[hit.triangle]].push([x, y]);
            }
        }
    }
    // Three of each, spread over the surface.
    (by_surface.iter())
        .flat_map(|pixels| {
            [0, pixels.len() / 2, pixels.len().saturating_sub(1)].map(|k| pixels.get(k))
        })
        .flatten()
        .copied()
        .collect()
}

#[test]
fn the_probe_is_the_reference_frame_the_screenshot_and_the_float_frame_at_its_pixel() {
    let context = HeadlessContext::new().unwrap();
    let gl = &context.gl;
    for n in 1..=9 {
        let mut lab = Lab::new(gl, step(n), &options()).unwrap();
        let scene =
            probe::reference_frame_scene(&lab.model.data, &lab.settings, SIZE, None).unwrap();
        let frame = reference::render(&scene, n, Formulas::Guarded);
        let screenshot = render_srgb(&context, &mut lab, SIZE[0], SIZE[1]).unwrap();
        let float = render_float(&context, &mut lab, SIZE[0], SIZE[1]).unwrap();
        let pixels = interior_pixels(&scene);
        assert!(pixels.len() >= 6, "step {n}: too few interior pixels");
        for [x, y] in pixels {
            let probe = probe::probe(gl, &mut lab, [x, y]).unwrap();
            let here = format!("step {n}, pixel {x},{y}");
            let i = (y * SIZE[0] + x) as usize;
            let expected = frame.pixels[i].expect("covered");
            let s = surface(&probe);
            assert_eq!(
                s.colour, expected.colour,
                "{here}: the reference frame's colour"
            );
            assert_eq!(
                s.range, expected.range,
                "{here}: the reference frame's range"
            );
            let p = screenshot.get_pixel(x, y).0;
            assert_eq!(probe.screen, p, "{here}: the screenshot's pixel");
            assert_eq!(
                probe.gpu, float.pixels[i],
                "{here}: the float frame's pixel"
            );
            // Filtering freedom is in the range; llvmpipe's encode is within a code.
            let off = probe::codes_off(s.range, probe.screen);
            assert!(
                off <= 1,
                "{here}: the screen is {off} codes from the reference"
            );
            let last = s.terms.last().unwrap();
            if n != 2 {
                let output = if n == 1 {
                    "materialDiffuse"
                } else {
                    "outgoingLight"
                };
                assert_eq!(last.0, output, "{here}");
            }
            assert_eq!(
                last.1,
                reference::shading::Value::Colour(s.colour),
                "{here}: the output term is the fragment's colour"
            );
        }
    }
}

/// The local variables `main` declares in a fragment shader, in order.
fn declared_locals(shader: &str) -> Vec<String> {
    let body = shader.split("void main()").nth(1).expect("a main function");
    body.lines()
        .filter_map(|line| {
            let mut words = line.split_whitespace();
            let ty = words.next()?;
            let name = words.next()?;
            let declares = ["float", "vec2", "vec3", "vec4"].contains(&ty)
                && (words.next() == Some("=") || name.ends_with(';'));
            declares.then(|| name.trim_end_matches(';').to_string())
        })
        .collect()
}

#[test]
fn every_step_lists_exactly_the_locals_its_shader_declares() {
    let context = HeadlessContext::new().unwrap();
    let gl = &context.gl;
    for n in 1..=9 {
        let step = step(n);
        let shader = std::fs::read_to_string(&step.fragment_shader).unwrap();
        let declared = declared_locals(&shader);
        let mut lab = Lab::new(gl, step, &options()).unwrap();
        let centre = [SIZE[0] / 2, SIZE[1] / 2];
        let probe = probe::probe(gl, &mut lab, centre).unwrap();
        let listed: Vec<String> = surface(&probe)
            .terms
            .iter()
            .map(|t| t.0.to_string())
            .collect();
        assert_eq!(listed, declared, "step {n}");
    }
}

/// Runs a step's command line in the student's program.
fn run_step(n: usize, args: &[&str]) -> (bool, String, String) {
    tests::run_lab(env!("CARGO_BIN_EXE_lab_step"), n, args)
}

/// The probe's text in a child's output (the test harness prints around it).
fn probe_text(stdout: &str) -> &str {
    let start = stdout.find("pixel = ").expect("a probe's output");
    let text = &stdout[start..];
    text.find("\nok\n").map_or(text, |end| &text[..end + 1])
}

/// The `name = value` lines of a probe's output.
fn values(stdout: &str) -> Vec<(String, String)> {
    probe_text(stdout)
        .lines()
        .filter_map(|l| l.split_once(" = "))
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect()
}

fn value<'a>(lines: &'a [(String, String)], name: &str) -> &'a str {
    let found = lines.iter().find(|(k, _)| k == name);
    &found
        .unwrap_or_else(|| panic!("no {name} line in {lines:?}"))
        .1
}

#[test]
fn the_command_line_names_the_inner_sphere_and_the_background() {
    let (ok, stdout, stderr) = run_step(9, &["--probe", "480,320"]);
    assert!(ok, "{stderr}");
    let lines = values(&stdout);
    assert_eq!(value(&lines, "material"), "inner_sphere");
    assert!(value(&lines, "v2f_viewSpaceNormal").starts_with('('));
    assert!(value(&lines, "fresnelSpecularEye").starts_with('('));
    let difference = value(&lines, "difference");
    assert!(
        difference.starts_with("0 codes") || difference.starts_with("1 codes"),
        "{stdout}"
    );
    // Every line is one `name = value`.
    assert_eq!(lines.len(), probe_text(&stdout).lines().count(), "{stdout}");

    let (ok, stdout, stderr) = run_step(2, &["--probe", "0,0"]);
    assert!(ok, "{stderr}");
    let lines = values(&stdout);
    let names: Vec<&str> = lines.iter().map(|(k, _)| k.as_str()).collect();
    assert_eq!(names, ["pixel", "material", "gpu", "screen"], "{stdout}");
    assert_eq!(value(&lines, "material"), "none");
    assert!(!stdout.contains("halfVector"));
}

#[test]
fn the_probe_goes_with_a_screenshot_a_figure_and_another_shader() {
    let dir = scratch_dir("probe_flags");
    let shot = dir.join("shot.png");
    let shot_arg = shot.to_str().unwrap();
    let (ok, stdout, stderr) = run_step(
        5,
        &[
            "--probe",
            "100,60",
            "--size",
            "200x120",
            "--screenshot",
            shot_arg,
            "--set",
            "light.yaw_deg=60",
        ],
    );
    assert!(ok, "{stderr}");
    let image = image::open(&shot).unwrap().to_rgb8();
    let p = image.get_pixel(100, 60).0;
    let lines = values(&stdout);
    assert_eq!(
        value(&lines, "screen"),
        format!("({}, {}, {})", p[0], p[1], p[2])
    );
    assert_eq!(value(&lines, "pixel"), "(100, 60)");

    // Step 6's shader run with step 5's setup: the GPU differs from step 5's formulas
    // where the highlight is, and the probe says how far.
    let shader = step(6).fragment_shader;
    let (ok, stdout, stderr) = run_step(
        5,
        &[
            "--probe",
            "480,320",
            "--fragment-shader",
            shader.to_str().unwrap(),
        ],
    );
    assert!(ok, "{stderr}");
    assert_eq!(value(&values(&stdout), "material"), "inner_sphere");

    let figures = lab_render::figures::list(&step(5)).unwrap();
    let figure = figures.first().expect("step 5 has figures");
    let (ok, stdout, stderr) = run_step(5, &["--probe", "480,320", "--figure", &figure.name]);
    assert!(ok, "{stderr}");
    assert!(value(&values(&stdout), "specularIntensity")
        .parse::<f64>()
        .is_ok());
}

#[test]
fn a_pixel_outside_the_image_is_an_error_that_says_the_size() {
    let (ok, _, stderr) = run_step(1, &["--probe", "240,10", "--size", "240x160"]);
    assert!(!ok);
    assert!(stderr.contains("outside the 240x160 image"), "{stderr}");
    let (ok, _, stderr) = run_step(1, &["--probe", "12;40"]);
    assert!(!ok);
    assert!(stderr.contains("X,Y"), "{stderr}");
}

/// A transparent material is probed, and said to be blended, its missing map named; a camera inside the model
/// (triangles behind the eye) is probed without a panic.
#[test]
fn transparent_surfaces_and_a_camera_inside_the_model() {
    let dir = scratch_dir("probe_transparent");
    std::fs::write(
        dir.join("quad.obj"),
        "mtllib quad.mtl\nv -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nvn 0 0 1\nvt 0 0\n\
         usemtl Glass.001\nf 1/1/1 2/1/1 3/1/1 4/1/1\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("quad.mtl"),
        // A Blender export whose map was not copied along: the lab draws the default.
        "newmtl Glass.001\nKd 0.2 0.4 0.8\nd 0.5\nmap_Kd -s 2 2 1 textures/glass.png\n",
    )
    .unwrap();
    let model = dir.join("quad.obj");
    let model = model.to_str().unwrap();
    let (ok, stdout, stderr) = run_step(
        4,
        &[
            "--model",
            model,
            "--probe",
            "480,320",
            "--camera-yaw",
            "0",
            "--camera-pitch",
            "0",
        ],
    );
    assert!(ok, "{stderr}");
    let lines = values(&stdout);
    assert_eq!(value(&lines, "material"), "Glass.001");
    assert!(
        value(&lines, "difference").contains("transparent"),
        "{stdout}"
    );

    let (ok, stdout, stderr) = run_step(9, &["--probe", "480,320", "--camera-distance", "1"]);
    assert!(ok, "{stderr}");
    assert!(
        values(&stdout).iter().any(|(k, _)| k == "material"),
        "{stdout}"
    );
}

/// The reference's copies of the lab's fixed conventions agree with the lab's.
#[test]
fn the_reference_and_the_lab_share_their_conventions() {
    use reference::input;
    assert_eq!(input::CLEAR_COLOUR, lab_scene::settings::CLEAR_COLOUR);
    assert_eq!(
        input::FIELD_OF_VIEW_DEG,
        lab_scene::camera::FIELD_OF_VIEW_DEG as f64
    );
    assert_eq!(input::NEAR as f32, lab_scene::camera::NEAR);
    assert_eq!(input::FAR as f32, lab_scene::camera::FAR);
}
