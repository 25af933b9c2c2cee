//! Every step compiles, renders headless without NaN or Inf, matches its golden image,
//! and differs from its neighbour where the lab says it does.
//!
//! Goldens: `tests/goldens/stepNN.png`, 240×160, rendered on Mesa llvmpipe. A render
//! passes when its mean channel difference is at most 0.5 codes and at most 0.5% of its
//! pixels are off by more than 8 codes (silhouette and rounding differences between
//! drivers). Regenerate on purpose with `UPDATE_GOLDENS=1 cargo test -p tests --test steps`.

use std::ffi::OsStr;

use common::Options;
use glam::Vec3;
use lab_render::headless::HeadlessContext;
use lab_render::Lab;
use tests::display::Display;
use tests::{all_steps, compare, goldens_dir, render_float, render_srgb, step, FloatImage};

const WIDTH: u32 = 240;
const HEIGHT: u32 = 160;

fn options() -> Options {
    Options::with_size(WIDTH, HEIGHT)
}

fn float_render(context: &HeadlessContext, n: usize, adjust: impl FnOnce(&mut Lab)) -> FloatImage {
    let mut lab = Lab::new(&context.gl, step(n), &options()).expect("load step");
    adjust(&mut lab);
    render_float(context, &mut lab, WIDTH, HEIGHT).expect("render")
}

#[test]
fn every_step_compiles_links_and_sets_every_uniform_it_reads() {
    let context = HeadlessContext::new().unwrap();
    for step in all_steps() {
        let name = step.name;
        let mut lab =
            Lab::new(&context.gl, step, &options()).unwrap_or_else(|e| panic!("{name}: {e:#}"));
        assert!(
            lab.program.active_uniforms().count() > 0,
            "{name} reads no uniforms"
        );
        render_float(&context, &mut lab, 16, 16).unwrap();
        let unset: Vec<&String> = lab
            .messages
            .iter()
            .filter(|m| m.contains("never set"))
            .collect();
        assert!(unset.is_empty(), "{name}: {unset:?}");
    }
}

#[test]
fn every_step_renders_finite_values() {
    let context = HeadlessContext::new().unwrap();
    for n in 1..=9 {
        let image = float_render(&context, n, |_| {});
        assert_eq!(image.non_finite_count(), 0, "step {n} wrote NaN or Inf");
        let on_model = model_pixels(&image).count();
        assert!(
            on_model > (WIDTH * HEIGHT / 10) as usize,
            "step {n}: the model covers only {on_model} pixels"
        );
    }
}

#[test]
fn every_step_matches_its_golden_image() {
    let context = HeadlessContext::new().unwrap();
    println!("renderer: {}", context.renderer());
    println!("headless context: {:?}", context.way());
    let update = tests::updating_goldens();
    let mut failures = Vec::new();
    for step in all_steps() {
        let name = step.name;
        let mut lab = Lab::new(&context.gl, step, &options()).unwrap();
        let image = render_srgb(&context, &mut lab, WIDTH, HEIGHT).unwrap();
        let golden_path = goldens_dir().join(format!("{}.png", &name[..6]));
        if update {
            std::fs::create_dir_all(goldens_dir()).unwrap();
            image.save(&golden_path).unwrap();
            continue;
        }
        let golden = image::open(&golden_path)
            .unwrap_or_else(|e| {
                panic!(
                    "{}: {e} (make it with UPDATE_GOLDENS=1)",
                    golden_path.display()
                )
            })
            .to_rgb8();
        let difference = compare(&image, &golden);
        if difference.mean > 0.5 || difference.outlier_share > 0.005 {
            let actual = golden_path.with_extension("actual.png");
            let _ = image.save(std::env::temp_dir().join(actual.file_name().unwrap()));
            failures.push(format!("{name}: {difference:?}"));
        }
    }
    assert!(
        failures.is_empty(),
        "renders differ from their goldens:\n{}",
        failures.join("\n")
    );
}

/// The golden test again in a child process with `envs`: its output, once it passed.
fn goldens_in_a_child(envs: &[(&str, &OsStr)]) -> String {
    tests_in_a_child(&["--exact", "every_step_matches_its_golden_image"], envs)
}

/// The tests that `filter` picks, in a child process with `envs`; its output once they
/// passed.
fn tests_in_a_child(filter: &[&str], envs: &[(&str, &OsStr)]) -> String {
    let output = std::process::Command::new(std::env::current_exe().unwrap())
        .args(filter)
        .arg("--nocapture")
        .envs(envs.iter().copied())
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(
        output.status.success(),
        "with {envs:?}:\n{stdout}{}",
        String::from_utf8_lossy(&output.stderr)
    );
    stdout.into_owned()
}

/// The window asks llvmpipe for quicker, less optimised shader compiles (`window.rs`):
/// they must draw the same goldens. The driver reads its settings once, when it loads,
/// so the golden test runs again in a child process that has them.
#[test]
fn the_windows_quick_shader_compiles_draw_the_goldens() {
    if tests::updating_goldens() {
        return; // the goldens are being rewritten beside it: nothing to compare with yet
    }
    let envs = lab_testkit::QUICK_SHADER_COMPILES.map(|(k, v)| (k, OsStr::new(v)));
    let stdout = goldens_in_a_child(&envs);
    let renderer = stdout.lines().find_map(|l| l.strip_prefix("renderer: "));
    let renderer = renderer.expect("the golden test names its renderer");
    // On llvmpipe the settings show in its name; other drivers ignore them.
    assert!(
        !renderer.contains("llvmpipe") || renderer.contains("128 bits"),
        "the child did not get the settings: {renderer}"
    );
}

/// Where EGL lists no devices (NVIDIA's driver, remote machines), headless rendering
/// falls back to surfaceless EGL: the `every_step` tests again (the goldens, finite
/// values, every uniform set), with the device path skipped.
#[test]
fn without_an_egl_device_surfaceless_egl_draws_the_goldens() {
    if tests::updating_goldens() {
        return;
    }
    let envs = [("SHADING_LAB_NO_EGL_DEVICE", OsStr::new("1"))];
    let stdout = tests_in_a_child(&["every_step"], &envs);
    expect_way(&stdout, "Surfaceless");
}

/// The last fallback, a hidden window on the display (Xvfb here), draws them too: three
/// tests at once, each with its own context on its own thread.
#[test]
fn without_any_egl_a_hidden_window_draws_the_goldens() {
    if tests::updating_goldens() {
        return;
    }
    let Some(display) = Display::find() else {
        return Display::skip_without();
    };
    let envs = [
        ("SHADING_LAB_NO_EGL_DEVICE", OsStr::new("1")),
        ("SHADING_LAB_NO_SURFACELESS", OsStr::new("1")),
        ("DISPLAY", OsStr::new(&display.name)),
    ];
    let stdout = tests_in_a_child(&["every_step"], &envs);
    assert!(stdout.contains("test result: ok. 3 passed"), "{stdout}");
    expect_way(&stdout, "HiddenWindow");
}

/// The child's context came the `way` it was forced to. A machine without that way
/// (an EGL without the surfaceless platform) skips the check outside CI.
fn expect_way(stdout: &str, way: &str) {
    let used = stdout
        .lines()
        .find_map(|l| l.strip_prefix("headless context: "));
    if used != Some(way) {
        let missing = format!("no {way} context on this machine, the child used {used:?}");
        tests::cannot_run(&format!("the {way} check"), &missing);
    }
}

fn model_pixels(image: &FloatImage) -> impl Iterator<Item = usize> + '_ {
    let clear = lab_scene::settings::CLEAR_COLOUR;
    image.pixels.iter().enumerate().filter_map(move |(i, p)| {
        let rgb = Vec3::new(p[0], p[1], p[2]);
        (rgb != clear).then_some(i)
    })
}

fn rgb(image: &FloatImage, i: usize) -> Vec3 {
    let [r, g, b, _] = image.pixels[i];
    Vec3::new(r, g, b)
}

#[test]
fn step2_shows_only_the_light_colour_where_step1_shows_the_materials() {
    let context = HeadlessContext::new().unwrap();
    let basic = float_render(&context, 1, |_| {});
    let incoming = float_render(&context, 2, |_| {});
    // Step 1: the gold has red above green (0.5 vs 0.35); step 2 knows no material,
    // and the light (0.9, 0.9, 0.6) has red equal to green.
    let gold_pixels = model_pixels(&basic)
        .filter(|&i| rgb(&basic, i).x > rgb(&basic, i).y * 1.2)
        .count();
    assert!(
        gold_pixels > 500,
        "step 1 shows little gold: {gold_pixels} pixels"
    );
    for i in model_pixels(&incoming) {
        let c = rgb(&incoming, i);
        if c.y > 0.0 {
            assert!(
                (c.x - c.y).abs() < 1e-5 && c.z <= c.x,
                "step 2 pixel {i} is {c}: not the light's colour"
            );
        }
    }
}

#[test]
fn step3_reflects_a_share_of_the_incoming_light() {
    let context = HeadlessContext::new().unwrap();
    let incoming = float_render(&context, 2, |_| {});
    let lambert = float_render(&context, 3, |_| {});
    let mut darker = 0;
    for i in model_pixels(&incoming) {
        let (a, b) = (rgb(&incoming, i), rgb(&lambert, i));
        assert!(
            b.cmple(a + 1e-6).all(),
            "pixel {i}: Lambert {b} exceeds the incoming {a}"
        );
        if b.x < a.x * 0.9 {
            darker += 1;
        }
    }
    assert!(
        darker > 1000,
        "only {darker} pixels are darker than the incoming light"
    );
}

#[test]
fn step4_lifts_the_side_away_from_the_light() {
    let context = HeadlessContext::new().unwrap();
    let lambert = float_render(&context, 3, |_| {});
    let ambient = float_render(&context, 4, |_| {});
    let in_shadow: Vec<usize> = model_pixels(&lambert)
        .filter(|&i| rgb(&lambert, i) == Vec3::ZERO)
        .collect();
    assert!(
        in_shadow.len() > 200,
        "step 3 has only {} unlit pixels",
        in_shadow.len()
    );
    for &i in &in_shadow {
        assert!(
            rgb(&ambient, i).min_element() > 1e-4,
            "unlit pixel {i} stays black with ambient light"
        );
    }
}

/// The largest increase of any channel from `before` to `after`, and that no pixel got darker.
fn brightening(before: &FloatImage, after: &FloatImage) -> f32 {
    let mut largest = 0.0f32;
    for i in model_pixels(before) {
        let increase = rgb(after, i) - rgb(before, i);
        assert!(
            increase.min_element() > -1e-5,
            "pixel {i} got darker by {increase}"
        );
        largest = largest.max(increase.max_element());
    }
    largest
}

#[test]
fn step5_adds_a_highlight_and_step6_makes_it_brighter() {
    let context = HeadlessContext::new().unwrap();
    let ambient = float_render(&context, 4, |_| {});
    let specular = float_render(&context, 5, |_| {});
    let normalized = float_render(&context, 6, |_| {});
    let highlight5 = brightening(&ambient, &specular);
    let highlight6 = brightening(&ambient, &normalized);
    assert!(
        highlight5 > 0.05,
        "step 5's highlight adds only {highlight5}"
    );
    // The gold's exponent is 55: the (n + 2) / 2 factor is 28.5.
    assert!(
        highlight6 > 10.0 * highlight5,
        "normalization: {highlight6} vs {highlight5}"
    );
}

#[test]
fn step7_fresnel_makes_a_black_surface_a_mirror_at_grazing_light() {
    let context = HeadlessContext::new().unwrap();
    let normalized = float_render(&context, 6, |_| {});
    let fresnel = float_render(&context, 7, |_| {});
    // Schlick's term is at least r0, so nothing gets darker.
    brightening(&normalized, &fresnel);
    // The lab's experiment: a black main sphere, lit from behind. Without Fresnel it
    // reflects nothing; with it, the rim lit at a grazing angle shows a highlight.
    let black_sphere_lit_from_behind = |lab: &mut Lab| {
        let sphere = lab.settings.materials.get_mut("main_sphere").unwrap();
        sphere.diffuse = Vec3::ZERO;
        sphere.specular = Vec3::ZERO;
        lab.settings.light.yaw_deg = lab.settings.camera.yaw_deg + 180.0;
        lab.settings.light.pitch_deg = -10.0;
    };
    let without = float_render(&context, 6, black_sphere_lit_from_behind);
    let with = float_render(&context, 7, black_sphere_lit_from_behind);
    let gain = brightening(&without, &with);
    assert!(gain > 0.05, "the Fresnel highlight adds only {gain}");
}

#[test]
fn step8_reflects_the_environment_and_nothing_else() {
    let context = HeadlessContext::new().unwrap();
    let fresnel = float_render(&context, 7, |_| {});
    let mirror = float_render(&context, 8, |_| {});
    assert!(
        brightening(&fresnel, &mirror) > 0.1,
        "no visible reflection of the sky"
    );
    // With the black "None" cube map the reflection term vanishes: step 7's picture.
    let black = float_render(&context, 8, |lab| {
        lab.set_environment(&context.gl, "None").unwrap();
    });
    let worst = model_pixels(&fresnel)
        .map(|i| (rgb(&black, i) - rgb(&fresnel, i)).abs().max_element())
        .fold(0.0, f32::max);
    assert!(
        worst < 1e-5,
        "step 8 with a black environment differs from step 7 by {worst}"
    );
}

#[test]
fn step9_adds_the_emissive_colour_of_the_inner_sphere_only() {
    let context = HeadlessContext::new().unwrap();
    let mirror = float_render(&context, 8, |_| {});
    let emissive = float_render(&context, 9, |_| {});
    let glow = common::glam::Vec3::new(0.9, 0.45, 0.1);
    let glowing = model_pixels(&mirror)
        .filter(|&i| {
            ((rgb(&emissive, i) - rgb(&mirror, i)) - glow)
                .abs()
                .max_element()
                < 1e-4
        })
        .count();
    assert!(
        glowing > 300,
        "only {glowing} pixels gained the inner sphere's emissive colour"
    );
    let without = float_render(&context, 9, |lab| {
        lab.settings
            .materials
            .get_mut("inner_sphere")
            .unwrap()
            .emissive = Vec3::ZERO;
    });
    let worst = model_pixels(&mirror)
        .map(|i| (rgb(&without, i) - rgb(&mirror, i)).abs().max_element())
        .fold(0.0, f32::max);
    assert!(
        worst < 1e-5,
        "step 9 without emission differs from step 8 by {worst}"
    );
}
