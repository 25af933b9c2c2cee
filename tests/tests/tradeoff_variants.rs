//! The variant shaders of `cargo xtask tradeoffs` (`xtask/shaders/tradeoffs/`): that
//! they compile, and that each is still its step's shader with one change.

/// The variant shaders of `xtask/shaders/tradeoffs/` (and the sRGB figure of step 9 the
/// report reuses), the step shader each copies, and how many lines its one change adds
/// and removes.
const VARIANTS: [(&str, usize, usize); 4] = [
    ("../step09_emissive/figures/srgb-twice.glsl", 9, 11),
    ("fresnel_exact_step07.glsl", 7, 35),
    ("fresnel_exact_step09.glsl", 9, 37),
    ("normalization_exact_step06.glsl", 6, 8),
];

fn variant_path(file: &str) -> std::path::PathBuf {
    match file.strip_prefix("../") {
        Some(elsewhere) => std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("..")
            .join(elsewhere),
        None => std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../xtask/shaders/tradeoffs")
            .join(file),
    }
}

#[test]
fn each_variant_shader_is_its_step_shader_with_one_change() {
    for (file, step, expected) in VARIANTS {
        let variant = std::fs::read_to_string(variant_path(file)).unwrap();
        let base = std::fs::read_to_string(tests::step(step).fragment_shader).unwrap();
        let changed = tests::changed_lines(&base, &variant);
        assert!(
            changed <= expected,
            "{file} differs from step {step}'s shader in {changed} lines, not {expected}: the \
             step shader changed; copy it again and reapply the variant's one change"
        );
    }
}

#[test]
fn variant_shaders_compile_and_link() {
    use lab_render::shader::{build_program, read_source};
    let context = lab_render::headless::HeadlessContext::new().unwrap();
    let gl = &context.gl;
    let vertex = lab_render::shader::vertex_shader_path();
    let vertex_source = read_source(&vertex).unwrap();
    for (file, _, _) in VARIANTS {
        let path = variant_path(file);
        let source = read_source(&path).unwrap();
        let program = build_program(gl, (&vertex, &vertex_source), (&path, &source));
        if let Err(e) = program {
            panic!("{e:#}");
        }
    }
    // Gouraud: the tool adds `#define STEP n` after the #version line.
    let with_step = |path: &std::path::Path, step: usize| {
        let source = read_source(path).unwrap();
        let (version, rest) = source.split_once('\n').unwrap();
        format!("{version}\n#define STEP {step}\n{rest}")
    };
    let (gv, gf) = (
        variant_path("gouraud_vertex.glsl"),
        variant_path("gouraud_fragment.glsl"),
    );
    for step in 5..=9 {
        let program = build_program(
            gl,
            (&gv, &with_step(&gv, step)),
            (&gf, &with_step(&gf, step)),
        );
        if let Err(e) = program {
            panic!("step {step}: {e:#}");
        }
    }
}
