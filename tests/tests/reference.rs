//! Every step's GPU frame against the independent f64 reference (reference/).
//!
//! The GPU renders at 240×160; the reference shades every pixel centre with the lab's
//! formulas as written (`Formulas::Lab`: the step shaders' guards must be invisible
//! here). Pixels within one pixel of a silhouette, crease or depth step are excluded and
//! counted. On the rest, every channel must be within `PLAIN` of the reference; where a
//! mipmapped texture or the environment map is read, within `FILTERED` of the range of
//! values that GL's freedom in texture filtering allows (any level of detail within
//! half a mip level of GL's formula, filter arithmetic to 1/255, generated mip levels k
//! sRGB codes off at level k: see reference/src/sampling.rs). Interior coverage
//! must agree exactly. Deliberately broken shaders and matrices must fail the same
//! comparison. Per-step errors: `cargo test -p tests --test reference -- --nocapture`.

use std::path::PathBuf;
use std::sync::OnceLock;

use common::glam::{DMat3, DMat4, DVec3};
use common::glow::{self, HasContext};
use common::Options;
use lab_render::headless::HeadlessContext;
use lab_render::Lab;
use tests::reference::{
    self, guards, Comparison, Formulas, Scene, SrgbFrame, Tolerance, Tolerances,
};
use tests::{probe, render_float, render_srgb, scratch_dir, step};

const WIDTH: u32 = 240;
const HEIGHT: u32 = 160;

/// f32 arithmetic against f64: observed at most 1.6e-4 on highlights of about 25.
const PLAIN: Tolerance = Tolerance {
    absolute: 1e-5,
    relative: 1e-4,
};

/// Beyond the range GL's texture-filtering freedom allows.
const FILTERED: Tolerance = Tolerance {
    absolute: 1e-5,
    relative: 1e-4,
};

const TOLERANCES: Tolerances = Tolerances {
    plain: PLAIN,
    filtered: FILTERED,
};

fn options() -> Options {
    Options::with_size(WIDTH, HEIGHT)
}

/// The reference scene of the default settings (steps 1 to 8), built once, and its
/// interior pixels.
fn default_scene(lab: &Lab) -> &'static (Scene, Vec<bool>) {
    static SCENE: OnceLock<(Scene, Vec<bool>)> = OnceLock::new();
    SCENE.get_or_init(|| scene_of(lab, None))
}

fn scene_of(lab: &Lab, normal_transform: Option<DMat3>) -> (Scene, Vec<bool>) {
    let scene = lab_check::probe::reference_frame_scene(
        &lab.model.data,
        &lab.settings,
        [WIDTH, HEIGHT],
        normal_transform,
    )
    .unwrap();
    let interior = reference::interior_mask(&scene);
    (scene, interior)
}

#[derive(Clone, Copy, PartialEq)]
enum Target {
    /// RGBA32F: the shader's exact output.
    Float,
    /// SRGB8_ALPHA8 with GL_FRAMEBUFFER_SRGB, decoded back to linear.
    Srgb,
}

/// Step `n` rendered by the GPU with `options`, compared with the reference of `scene`.
fn compare_with(
    context: &HeadlessContext,
    n: usize,
    options: &Options,
    target: Target,
    scene: Option<&(Scene, Vec<bool>)>,
) -> Comparison {
    let mut lab = Lab::new(&context.gl, step(n), options).unwrap();
    let own;
    let (scene, interior) = match scene {
        Some(scene) => scene,
        // Step 9 changes the defaults (a glowing inner sphere): its own scene.
        None if n == 9 => {
            own = scene_of(&lab, None);
            &own
        }
        None => default_scene(&lab),
    };
    let reference = reference::render(scene, n, Formulas::Lab);
    let label = format!("step {n}");
    match target {
        Target::Float => {
            let gpu = render_float(context, &mut lab, WIDTH, HEIGHT).unwrap();
            reference::compare(&label, &gpu, &reference, interior, &TOLERANCES)
        }
        Target::Srgb => {
            let gpu = render_srgb(context, &mut lab, WIDTH, HEIGHT).unwrap();
            reference::compare(&label, &SrgbFrame(&gpu), &reference, interior, &TOLERANCES)
        }
    }
}

fn assert_all_steps_match(target: Target) {
    let context = HeadlessContext::new().unwrap();
    let mut failures = Vec::new();
    for n in 1..=9 {
        let comparison = compare_with(&context, n, &options(), target, None);
        println!("{comparison}");
        if !comparison.passed() {
            failures.push(format!("{comparison:?}"));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn every_step_matches_the_f64_reference() {
    assert_all_steps_match(Target::Float);
}

/// The sRGB target encodes once: its 8-bit codes decode to the reference within half a code.
#[test]
fn every_step_srgb_frame_is_the_reference_encoded_once() {
    assert_all_steps_match(Target::Srgb);
}

/// A copy of step `n`'s shader with `from` replaced by `to`, in a scratch folder.
fn broken_shader(n: usize, name: &str, edits: &[(&str, &str)]) -> Options {
    let mut source = std::fs::read_to_string(step(n).fragment_shader).unwrap();
    for (from, to) in edits {
        assert!(source.contains(from), "step {n}'s shader has no `{from}`");
        source = source.replacen(from, to, 1);
    }
    let path: PathBuf = scratch_dir(&format!("reference-{name}")).join("fragment.glsl");
    std::fs::write(&path, source).unwrap();
    Options {
        fragment_shader: Some(path),
        ..options()
    }
}

/// The comparison fails on at least a tenth of the pixels it compares.
fn assert_fails(what: &str, comparison: &Comparison) {
    println!("{what}: {comparison}");
    let compared = comparison.plain.pixels + comparison.filtered.pixels;
    assert!(
        comparison.failing * 10 >= compared,
        "{what} is not caught: {} of {compared} pixels fail",
        comparison.failing
    );
}

/// Normals turned by the transpose of the normal matrix, as a missing or extra
/// `.transpose()` would: for the view's rotation R, Rᵀ instead of R.
const TRANSPOSED_NORMAL_MATRIX: [(&str, &str); 2] = [
    ("out vec4 fragmentColor;", "out vec4 fragmentColor;\nuniform mat3 modelToViewNormalTransform;"),
    (
        "safeNormalize(v2f_viewSpaceNormal)",
        "safeNormalize(transpose(modelToViewNormalTransform) * transpose(modelToViewNormalTransform) * v2f_viewSpaceNormal)",
    ),
];

#[test]
fn the_comparison_fails_on_a_wrong_normal_matrix() {
    let context = HeadlessContext::new().unwrap();
    let broken = broken_shader(3, "normal-matrix", &TRANSPOSED_NORMAL_MATRIX);
    assert_fails(
        "GPU normals by Rᵀ",
        &compare_with(&context, 3, &broken, Target::Float, None),
    );
    // And the other way: the right GPU frame against a reference with Rᵀ.
    let lab = Lab::new(&context.gl, step(3), &options()).unwrap();
    let (scene, _) = default_scene(&lab);
    let wrong = scene_of(
        &lab,
        Some(DMat3::from_mat4(scene.world_to_view).transpose()),
    );
    assert_fails(
        "reference normals by Rᵀ",
        &compare_with(&context, 3, &options(), Target::Float, Some(&wrong)),
    );
}

#[test]
fn the_comparison_fails_on_a_double_srgb_encode() {
    let context = HeadlessContext::new().unwrap();
    // The appendix's toSrgb in the shader on top of GL_FRAMEBUFFER_SRGB.
    let encode = [(
        "fragmentColor = vec4(outgoingLight, material_alpha);",
        "fragmentColor = vec4(pow(outgoingLight, vec3(1.0 / 2.2)), material_alpha);",
    )];
    let broken = broken_shader(4, "double-encode", &encode);
    assert_fails(
        "sRGB encoded twice",
        &compare_with(&context, 4, &broken, Target::Srgb, None),
    );
    // A colour texture read without its sRGB decode (as if uploaded as RGBA8).
    let undecoded = [(
        "texture(diffuse_texture, v2f_texCoord).xyz",
        "pow(texture(diffuse_texture, v2f_texCoord).xyz, vec3(1.0 / 2.4))",
    )];
    let broken = broken_shader(1, "texture-not-decoded", &undecoded);
    let comparison = compare_with(&context, 1, &broken, Target::Float, None);
    println!("texture not decoded: {comparison}");
    assert!(
        comparison.failing * 2 >= comparison.filtered.pixels,
        "an undecoded texture is not caught"
    );
}

#[test]
fn the_comparison_fails_on_a_cube_map_sampled_in_view_space() {
    let context = HeadlessContext::new().unwrap();
    let view_space = [("viewToWorldRotationTransform * reflect(", "reflect(")];
    let broken = broken_shader(8, "view-space-envmap", &view_space);
    assert_fails(
        "cube map in view space",
        &compare_with(&context, 8, &broken, Target::Float, None),
    );
}

/// The guards change nothing in the normal range: the lab's formulas as written give
/// the same frame, bit for bit, on every step.
#[test]
fn the_guards_are_invisible_in_the_default_frames() {
    let context = HeadlessContext::new().unwrap();
    for n in 1..=9 {
        let source = std::fs::read_to_string(step(n).fragment_shader).unwrap();
        let path = scratch_dir(&format!("reference-lab-formulas-{n}")).join("fragment.glsl");
        std::fs::write(&path, guards::lab_formulas(n, &source).unwrap()).unwrap();
        let lab_options = Options {
            fragment_shader: Some(path),
            ..options()
        };
        let render = |options: &Options| {
            let mut lab = Lab::new(&context.gl, step(n), options).unwrap();
            render_float(&context, &mut lab, WIDTH, HEIGHT).unwrap()
        };
        let (guarded, lab_formulas) = (render(&options()), render(&lab_options));
        let differing = guarded
            .pixels
            .iter()
            .zip(&lab_formulas.pixels)
            .filter(|(a, b)| a != b)
            .count();
        assert_eq!(
            differing, 0,
            "step {n}: the guards change {differing} pixels"
        );
    }
}

fn read_uniform<const N: usize>(
    gl: &glow::Context,
    program: glow::Program,
    name: &str,
) -> [f32; N] {
    // SAFETY: `program` is the Lab's linked program, on the current context.
    let location = unsafe { gl.get_uniform_location(program, name) }
        .unwrap_or_else(|| panic!("no uniform {name}"));
    // GL writes the whole uniform, unchecked: `values` must hold it.
    assert_eq!(float_count(gl, program, name), N, "{name}");
    let mut values = [0f32; N];
    // SAFETY: `location` is `program`'s, and `values` holds the uniform's N floats.
    unsafe { gl.get_uniform_f32(program, &location, &mut values) };
    values
}

/// How many floats the uniform `name` of `program` holds.
fn float_count(gl: &glow::Context, program: glow::Program, name: &str) -> usize {
    // SAFETY: `program` is a linked program on the current context.
    let count = unsafe { gl.get_active_uniforms(program) };
    let uniform = (0..count)
        // SAFETY: `index` is below the program's count of active uniforms.
        .filter_map(|index| unsafe { gl.get_active_uniform(program, index) })
        .find(|u| u.name == name)
        .unwrap_or_else(|| panic!("no active uniform {name}"));
    let per_element = match uniform.utype {
        glow::FLOAT_MAT4 => 16,
        glow::FLOAT_MAT3 => 9,
        glow::FLOAT_VEC3 => 3,
        other => panic!("{name}: a uniform of GL type {other:#x}, not read here"),
    };
    per_element * uniform.size as usize
}

fn assert_close(name: &str, gpu: &[f32], reference: &[f64]) {
    let scale = reference.iter().fold(1.0f64, |m, v| m.max(v.abs()));
    for (g, r) in gpu.iter().zip(reference) {
        assert!(
            (*g as f64 - r).abs() <= 1e-6 * scale,
            "{name}: GPU {gpu:?}, reference {reference:?}"
        );
    }
}

/// The matrices and light position the Lab hands the shaders are the reference's
/// (computed in f64 from the same settings), to f32 rounding.
#[test]
fn the_lab_uniforms_are_the_reference_matrices() {
    let context = HeadlessContext::new().unwrap();
    let gl = &context.gl;
    let mut lab = Lab::new(gl, step(8), &options()).unwrap();
    render_float(&context, &mut lab, WIDTH, HEIGHT).unwrap();
    let (scene, _) = default_scene(&lab);
    let program = *lab.program.program;
    let model_to_clip = scene.view_to_clip * scene.world_to_view;
    assert_close(
        "modelToClipTransform",
        &read_uniform::<16>(gl, program, "modelToClipTransform"),
        &model_to_clip.to_cols_array(),
    );
    assert_close(
        "modelToViewTransform",
        &read_uniform::<16>(gl, program, "modelToViewTransform"),
        &scene.world_to_view.to_cols_array(),
    );
    let normal = reference::raster::normal_matrix(scene.world_to_view);
    assert_close(
        "modelToViewNormalTransform",
        &read_uniform::<9>(gl, program, "modelToViewNormalTransform"),
        &normal.to_cols_array(),
    );
    assert_close(
        "viewToWorldRotationTransform",
        &read_uniform::<9>(gl, program, "viewToWorldRotationTransform"),
        &scene.view_to_world.to_cols_array(),
    );
    assert_close(
        "viewSpaceLightPosition",
        &read_uniform::<3>(gl, program, "viewSpaceLightPosition"),
        &scene.light.view_space_position.to_array(),
    );
}

/// The lab's vertex shader turns normals by modelToViewNormalTransform, the inverse
/// transpose: with a sheared, non-uniformly scaled model-to-view (which the default
/// scene never has: its view is a rotation, where inverse transpose and matrix agree),
/// the result is the reference's and not what the matrix itself would give.
#[test]
fn the_vertex_shader_turns_normals_by_the_inverse_transpose() {
    let context = HeadlessContext::new().unwrap();
    let shear = DMat4::from_cols_array(&[
        1.0, 0.0, 0.0, 0.0, 0.8, 1.0, 0.0, 0.0, 0.0, 0.3, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0,
    ]);
    let model_to_view = DMat4::from_translation(DVec3::new(0.5, -1.0, -4.0))
        * DMat4::from_rotation_y(0.6)
        * shear
        * DMat4::from_scale(DVec3::new(2.0, 0.5, 1.3));
    let normal_transform = reference::raster::normal_matrix(model_to_view);
    let attributes = [
        (DVec3::new(0.3, 1.2, -0.4), DVec3::new(0.0, 0.0, 1.0)),
        (DVec3::new(-1.0, 0.2, 0.7), DVec3::new(0.6, 0.8, 0.0)),
    ];
    let cases: Vec<probe::VertexCase> = attributes
        .iter()
        .map(|(p, n)| probe::VertexCase {
            position: p.as_vec3(),
            normal: n.as_vec3(),
            model_to_view: model_to_view.as_mat4(),
            model_to_view_normal: normal_transform.as_mat3(),
        })
        .collect();
    let check = |vertex_shader: &std::path::Path| -> Vec<f64> {
        let outputs = probe::run_vertex_shader(&context.gl, vertex_shader, &cases).unwrap();
        attributes
            .iter()
            .zip(&outputs)
            .map(|((p, n), (gpu_normal, gpu_position))| {
                let want_position = model_to_view.transform_point3(*p);
                assert!(
                    (gpu_position.as_dvec3() - want_position).length() < 1e-5,
                    "position {gpu_position} vs {want_position}"
                );
                let right = (normal_transform * *n).normalize();
                let wrong = (DMat3::from_mat4(model_to_view) * *n).normalize();
                assert!(
                    (right - wrong).length() > 0.1,
                    "the test's matrix does not tell them apart"
                );
                (gpu_normal.as_dvec3() - right).length()
            })
            .collect()
    };
    for error in check(&lab_render::shader::vertex_shader_path()) {
        assert!(
            error < 1e-6,
            "the vertex shader's normal is {error} off the inverse transpose's"
        );
    }
    // A vertex shader turning normals by the model-to-view matrix itself fails.
    let source = std::fs::read_to_string(lab_render::shader::vertex_shader_path()).unwrap();
    let from = "modelToViewNormalTransform * normalAttribute";
    assert!(source.contains(from));
    let path = scratch_dir("reference-vertex-normal").join("vertex.glsl");
    std::fs::write(
        &path,
        source.replace(from, "mat3(modelToViewTransform) * normalAttribute"),
    )
    .unwrap();
    assert!(
        check(&path).iter().all(|&e| e > 0.1),
        "a wrong normal matrix in the vertex shader is not caught"
    );
}

/// The reference's own camera and light code gives the original program's numbers
/// (docs/conventions.md), independently of `common`'s.
#[test]
fn reference_camera_and_light_are_the_original_programs() {
    use reference::raster::{look_at, orbit_offset};
    let near = |got: DVec3, want: DVec3| {
        assert!(
            (got - want).abs().max_element() < 1e-4,
            "got {got}, want {want}"
        );
    };
    let centre = DVec3::new(0.0, 5.18284, 0.3108755);
    let eye = orbit_offset(-25.0, -35.0, 56.17875671386719);
    near(eye, DVec3::new(19.448446, 32.222811, 41.707327));
    let view = look_at(eye, centre, DVec3::Y);
    near(view.row(0).truncate(), DVec3::new(0.905090, 0.0, -0.425220));
    near(
        view.row(1).truncate(),
        DVec3::new(-0.216401, 0.860817, -0.460614),
    );
    near(
        view.row(2).truncate(),
        DVec3::new(0.366036, 0.508915, 0.779117),
    );
    let translation = DVec3::new(view.row(0).w, view.row(1).w, view.row(2).w);
    near(translation, DVec3::new(0.132190, -4.318281, -56.012389));
    near(
        centre + orbit_offset(25.0, -75.0, 250.0),
        DVec3::new(-27.345414, 246.664297, 58.953305),
    );
}
