//! The extremes: every step's real fragment shader run on the GPU for chosen inputs,
//! one fragment per case (tests/src/probe.rs), against the f64 reference.
//!
//! For every case and step: the GPU's output is finite, and within
//! `1e-5 + (1e-4 + 4e-7·n)·|reference|` per channel (n the specular exponent from step 5
//! on: f32 rounding of the cosine, amplified by pow) of the reference's range (texture
//! lookups are bilinear on level 0 here, give or take `FILTER_PRECISION`). Where the
//! lab's formulas are defined, the reference is the lab's formula as written, and the
//! guards must not change it. Where they are undefined (NaN in the reference), the case
//! states the limit the shaders choose, and the guarded reference must equal that limit
//! computed from the lab's formulas for a defined case.
//!
//! The same cases also run through each step's shader with the guards undone (the lab's
//! formulas as written) to record what this GPU makes of them: printed with
//! `cargo test -p tests --test extremes -- --nocapture`, summarised in docs/accuracy.md.

use common::glam::{DVec3, Mat3};
use lab_render::headless::HeadlessContext;
use lab_render::texture::{self, ColourSpace};
use tests::probe::{self, FragmentCase, ProbeTextures};
use tests::reference::extremes::{cases, Case};
use tests::reference::fragment::CaseTextures;
use tests::reference::guards;
use tests::reference::sampling::{CubeMap, MipTexture};
use tests::reference::Formulas;
use tests::{scratch_dir, step};

fn view_to_world() -> Mat3 {
    Mat3::from_rotation_y(0.5) * Mat3::from_rotation_x(-0.4)
}

/// The probe's textures, for the reference: the same files the GPU's probe binds.
fn case_textures() -> CaseTextures {
    CaseTextures {
        diffuse: MipTexture::load_colour_map(&texture_path()).unwrap(),
        specular: MipTexture::white(),
        environment: CubeMap::load(&lab_scene::assets::environment_folder("Sky")).unwrap(),
        view_to_world: view_to_world(),
    }
}

fn texture_path() -> std::path::PathBuf {
    lab_scene::assets::assets_dir().join("models/IndentC.png")
}

fn near(a: DVec3, b: DVec3) -> bool {
    ((a - b).abs().cmple(DVec3::splat(1e-9) + 1e-9 * b.abs())).all()
}

/// Per case, what the lab's formulas as written make of it: the steps where the
/// formula is undefined; where the lab's shader gives NaN on this GPU; where it gives
/// another value; where it is defined.
#[derive(Clone, Default)]
struct Record {
    undefined: Vec<usize>,
    nan: Vec<usize>,
    differs: Vec<usize>,
    defined: Vec<usize>,
}

/// One case at step `n`: `gpu` is what the step's shader wrote, `lab_out` what the
/// lab's formulas as written wrote. Failures go to `fail`; what the lab's formulas do
/// goes to `record`.
fn check_case(
    case: &Case,
    n: usize,
    [gpu, lab_out]: [[f32; 4]; 2],
    t: &CaseTextures,
    record: &mut Record,
    mut fail: impl FnMut(String),
) {
    let c = &case.input;
    if gpu.iter().any(|v| !v.is_finite()) || gpu[3] != c.material_alpha {
        return fail(format!("GPU wrote {gpu:?}"));
    }
    let lab = c.reference(n, Formulas::Lab, t);
    let [exact, low, high] = c.reference(n, Formulas::Guarded, t);
    let defined = lab[0].is_finite();
    match (defined, case.limit) {
        (true, _) if !near(exact, lab[0]) => fail(format!(
            "the guards change a defined value: {exact} vs the lab's {}",
            lab[0]
        )),
        (false, None) => {
            fail("the lab's formula is undefined here and the case states no limit".into())
        }
        (false, Some(limit)) => {
            let want = limit.value(c, n, t);
            if !near(exact, want) {
                fail(format!(
                    "the guarded value {exact} is not the stated limit {want}"
                ));
            }
        }
        _ => {}
    }
    let share = c.share_of_tolerance(gpu, [low, high], n);
    if share > 1.0 {
        fail(format!(
            "GPU {gpu:?}, reference {exact} in [{low}, {high}] ({share:.1}× the tolerance)"
        ));
    }
    // What the lab's formulas as written do on this GPU, for the record.
    let lab_finite = lab_out[..3].iter().all(|v| v.is_finite());
    let lab_share = c.share_of_tolerance(lab_out, [low, high], n);
    if defined && lab_finite && lab_share > 1.0 {
        fail(format!(
            "the lab's shader gives {lab_out:?} where its formula is defined: {exact}"
        ));
    }
    let steps = if !defined {
        &mut record.undefined
    } else {
        &mut record.defined
    };
    steps.push(n);
    if !lab_finite {
        record.nan.push(n);
    } else if lab_share > 1.0 {
        record.differs.push(n);
    }
}

/// The table docs/accuracy.md summarises: the cases where the lab's formulas as
/// written are undefined or go wrong on this GPU.
fn print_record(cases: &[Case], record: &[Record]) {
    println!("The lab's formulas as written: undefined (f64), NaN or another value (this GPU)");
    println!(
        "{:<52} {:<14} {:<10} {:<10} guarded shaders' limit",
        "case", "undefined", "NaN", "differs"
    );
    let list = |steps: &Vec<usize>| {
        steps
            .iter()
            .map(|s| s.to_string())
            .collect::<Vec<_>>()
            .join(",")
    };
    for (case, r) in cases.iter().zip(record) {
        if r.undefined.is_empty() && r.nan.is_empty() && r.differs.is_empty() {
            continue;
        }
        let says = case
            .limit
            .map_or("(defined: the guard only removes rounding)", |l| l.says());
        println!(
            "{:<52} {:<14} {:<10} {:<10} {says}",
            case.name,
            list(&r.undefined),
            list(&r.nan),
            list(&r.differs)
        );
    }
}

#[test]
fn every_step_survives_the_extreme_cases() {
    let context = HeadlessContext::new().unwrap();
    let gl = &context.gl;
    let t = case_textures();
    let gpu_textures = ProbeTextures {
        diffuse: texture::load_texture(gl, &texture_path(), ColourSpace::Srgb).unwrap(),
        specular: texture::solid_texture(gl, [255; 4], ColourSpace::Linear).unwrap(),
        environment: texture::load_cube_map(gl, &lab_scene::assets::environment_folder("Sky"))
            .unwrap(),
        view_to_world: t.view_to_world,
    };
    let cases = cases();
    assert!(cases.len() >= 30, "only {} cases", cases.len());
    let inputs: Vec<FragmentCase> = cases.iter().map(|c| c.input).collect();
    let scratch = scratch_dir("extremes");
    let mut failures = Vec::new();
    let mut record = vec![Record::default(); cases.len()];
    for n in 1..=9 {
        let shader = step(n).fragment_shader;
        let guarded = probe::run_fragment_shader(gl, &shader, &inputs, &gpu_textures).unwrap();
        let source = std::fs::read_to_string(&shader).unwrap();
        let lab_path = scratch.join(format!("step{n}_lab_formulas.glsl"));
        std::fs::write(&lab_path, guards::lab_formulas(n, &source).unwrap()).unwrap();
        let lab_gpu = probe::run_fragment_shader(gl, &lab_path, &inputs, &gpu_textures).unwrap();
        for (i, case) in cases.iter().enumerate() {
            let fail = |what: String| failures.push(format!("step {n}, {}: {what}", case.name));
            check_case(case, n, [guarded[i], lab_gpu[i]], &t, &mut record[i], fail);
        }
    }
    print_record(&cases, &record);
    assert!(
        failures.is_empty(),
        "{} failures:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

/// The cases where the lab's formula is undefined state a limit, and only those.
#[test]
fn every_stated_limit_is_for_an_undefined_case() {
    let t = case_textures();
    for case in cases() {
        let undefined = (1..=9).any(|n| !case.input.reference(n, Formulas::Lab, &t)[0].is_finite());
        assert_eq!(
            undefined,
            case.limit.is_some(),
            "{}: undefined {undefined}, limit stated {}",
            case.name,
            case.limit.is_some()
        );
    }
}
