//! The mathematics behind `cargo xtask tradeoffs`, at values known from the literature,
//! and the shader ball it rebuilds. No timings are checked here; its variant shaders are
//! checked in `tests/tests/tradeoff_variants.rs`.

use xtask::ball::{self, Tessellation, DEFAULT_TESSELLATION};
use xtask::tradeoffs_math::*;

fn close(a: f64, b: f64, tolerance: f64) -> bool {
    (a - b).abs() <= tolerance
}

#[test]
fn fresnel_equations_at_known_angles() {
    // Straight on, glass reflects ((n − 1) / (n + 1))² = 4%.
    let glass = DIELECTRIC_IOR;
    assert!(close(fresnel_exact(1.0, glass), 0.04, 1e-12));
    assert!(close(normal_incidence_reflectance(glass), 0.04, 1e-12));
    // At Brewster's angle, atan(1.5) = 56.31°, p-polarised light is not reflected,
    // so the unpolarised reflectance is half the s one: 0.0739.
    let brewster = 1.5f64.atan();
    let cos_i = brewster.cos();
    let cos_t = (1.0 - (brewster.sin() / 1.5).powi(2)).sqrt();
    let rs = ((cos_i - 1.5 * cos_t) / (cos_i + 1.5 * cos_t)).powi(2);
    assert!(close(fresnel_exact(cos_i, glass), rs / 2.0, 1e-12));
    assert!(close(rs / 2.0, 0.0739, 1e-4));
    // Everything is a mirror at grazing incidence.
    for ior in [glass, GOLD_IOR[0], GOLD_IOR[1], GOLD_IOR[2]] {
        assert!(close(fresnel_exact(0.0, ior), 1.0, 1e-12), "{ior:?}");
    }
}

#[test]
fn the_real_and_complex_forms_of_the_fresnel_equations_agree() {
    for ior in [DIELECTRIC_IOR, GOLD_IOR[0], GOLD_IOR[1], GOLD_IOR[2]] {
        for i in 0..=90 {
            let cos = (i as f64).to_radians().cos();
            let (real, complex) = (fresnel_exact(cos, ior), fresnel_complex(cos, ior));
            assert!(
                close(real, complex, 1e-12),
                "{ior:?} at {i}°: {real} {complex}"
            );
        }
        let r0 = normal_incidence_reflectance(ior);
        assert!(close(fresnel_complex(1.0, ior), r0, 1e-12));
    }
}

#[test]
fn gold_reflects_most_red_and_least_blue() {
    let r0 = GOLD_IOR.map(normal_incidence_reflectance);
    assert!(
        r0[0] > 0.9 && r0[0] > r0[1] && r0[1] > r0[2] && r0[2] > 0.3,
        "{r0:?}"
    );
}

#[test]
fn schlick_is_exact_at_both_ends_and_close_for_glass() {
    let r0 = normal_incidence_reflectance(DIELECTRIC_IOR);
    assert!(close(schlick(r0, 1.0), 0.04, 1e-12));
    assert!(close(schlick(r0, 0.0), 1.0, 1e-12));
    let error = curve_error_over_angle(
        |cos| schlick(r0, cos),
        |cos| fresnel_exact(cos, DIELECTRIC_IOR),
    );
    // For n = 1.5 Schlick overshoots near grazing, by 0.0357 at 85°, undershoots by
    // up to 0.019 near 60°, and is within 0.0015 below 30° (checked with an
    // independent script).
    assert!(close(error.max, 0.0357, 5e-4), "{error:?}");
    assert!(close(error.worst_angle_deg, 85.0, 0.5), "{error:?}");
    for degrees in 0..=30 {
        let cos = (degrees as f64).to_radians().cos();
        assert!((schlick(r0, cos) - fresnel_exact(cos, DIELECTRIC_IOR)).abs() < 1.5e-3);
    }
    let at_60 = schlick(r0, 0.5) - fresnel_exact(0.5, DIELECTRIC_IOR);
    assert!(close(at_60, -0.0192, 5e-4), "{at_60}");
}

#[test]
fn exact_blinn_phong_normalization_reflects_all_the_light() {
    for s in [1.0, 2.0, 5.0, 22.0, 55.0, 500.0, 2000.0] {
        let energy = |n: Normalization| specular_energy_at_normal_incidence(n.factor(s), s);
        assert!(close(energy(Normalization::Exact), 1.0, 1e-6), "s = {s}");
        // The numerical integral agrees with its closed form.
        let closed = 2.0 * blinn_phong_polar_integral(s);
        assert!(close(energy(Normalization::None), closed, 1e-9), "s = {s}");
        // The lab's factor reflects more than arrives: about 4× for a tight lobe.
        assert!(energy(Normalization::Lab) > 1.0, "s = {s}");
    }
    let lab = specular_energy_at_normal_incidence(Normalization::Lab.factor(2000.0), 2000.0);
    assert!(close(lab, 4.0, 0.01), "{lab}");
    // s = 0 is a constant BRDF: Lambert's, which reflects everything with factor 1.
    assert!(close(Normalization::Exact.factor(0.0), 1.0, 1e-12));
}

#[test]
fn gamma_2_2_differs_from_srgb_most_in_the_darks() {
    let gamma = encode_error(gamma22_encode);
    assert!(gamma.max_codes > 5.0 && gamma.max_codes < 12.0, "{gamma:?}");
    assert!(gamma.worst_linear < 0.01, "{gamma:?}");
    let none = encode_error(no_encode);
    assert!(none.max_codes > 50.0, "{none:?}");
    let exact = encode_error(linear_to_srgb);
    assert_eq!(exact.max_codes, 0.0);
}

#[test]
fn the_library_shader_ball_is_the_committed_asset() {
    let obj = std::fs::read_to_string(lab_scene::assets::default_model_path()).unwrap();
    let mesh = ball::shader_ball(DEFAULT_TESSELLATION);
    let committed_geometry = obj.lines().filter(|l| !l.starts_with('#'));
    let generated = mesh.to_obj("", "shader_ball.mtl");
    assert!(
        committed_geometry.eq(generated.lines().filter(|l| !l.starts_with('#'))),
        "xtask/src/ball no longer makes common/scene/assets/models/shader_ball.obj"
    );
    // Coarser balls are still closed, correctly wound meshes.
    let coarse = ball::shader_ball(Tessellation {
        segments: 8,
        rings: 4,
    });
    coarse.check_winding().unwrap();
}
