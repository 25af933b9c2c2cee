//! Exercise mode's check (`lab_check::exercise`): each step's own shader passes, the same
//! maths in another order passes, each mistake in the catalogue fails and is named, a
//! shader that does not compile is reported with its file and line, a folder or a
//! dangling link given as the file is said to be one, the compiler's warnings are shown,
//! a runaway shader is stopped as too slow instead of hanging, and the views each see
//! what their step adds. (`exercise_files.rs`: the files; `exercise_corpus.rs`: the
//! student-style corpus.)

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

use common::Options;
use lab_check::exercise::check::{References, Verdict};
use lab_check::exercise::child::Failure;
use lab_check::exercise::{self, mistakes, views, Outcome};
use lab_render::headless::HeadlessContext;
use lab_render::shader::{build_program, read_source};
use lab_render::Lab;

/// The check's render child: the student's program at `step`.
fn starter(step: usize) -> impl Fn(&Path, &Path) -> Command {
    tests::check_child(env!("CARGO_BIN_EXE_lab_step"), step)
}

fn exercise_shader(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("shaders/exercise")
        .join(name)
}

fn references(context: &HeadlessContext, step: usize) -> (Lab, References) {
    let options = Options::with_size(
        exercise::check::CHECK_SIZE[0],
        exercise::check::CHECK_SIZE[1],
    );
    let mut lab = Lab::new(&context.gl, tests::step(step), &options).unwrap();
    let references = References::new(&context.gl, &mut lab).unwrap();
    (lab, references)
}

/// Checks a shader in a child, as `--check` does; `None` on a failure, with it.
fn check(
    references: &References,
    step: usize,
    shader: &Path,
    cap: Duration,
) -> Result<Verdict, Failure> {
    match exercise::check_file(references, &starter(step), shader, cap) {
        Outcome::Checked(verdict, _) => Ok(*verdict),
        Outcome::Failed(failure) => Err(failure),
    }
}

/// Renders a shader source in this process and judges it.
fn judge_source(
    context: &HeadlessContext,
    lab: &mut Lab,
    references: &References,
    path: &Path,
    source: &str,
) -> Verdict {
    let gl = &context.gl;
    let vertex = lab_render::shader::vertex_shader_path();
    let program = build_program(
        gl,
        (&vertex, &read_source(&vertex).unwrap()),
        (path, source),
    )
    .unwrap_or_else(|e| panic!("{}: {e:#}", path.display()));
    let mut programs = [Some(program)];
    let frames = exercise::check::render(gl, lab, &references.views, &mut programs).unwrap();
    drop(programs);
    references.judge(&frames[0])
}

#[test]
fn each_mistake_fails_and_is_named_at_its_own_step_and_at_the_last() {
    let context = HeadlessContext::new().unwrap();
    let mut failures = Vec::new();
    for n in 1..=9 {
        let step = tests::step(n);
        let folder = step
            .fragment_shader
            .parent()
            .unwrap()
            .parent()
            .unwrap()
            .to_path_buf();
        let (mut lab, references) = references(&context, n);
        let mut cases: Vec<(mistakes::Mistake, String)> = Vec::new();
        for mistake in mistakes::own(&folder).unwrap() {
            cases.push((
                mistake.clone(),
                std::fs::read_to_string(&mistake.path).unwrap(),
            ));
        }
        if n == 9 {
            let own = std::fs::read_to_string(&step.fragment_shader).unwrap();
            for mistake in mistakes::up_to(&step).unwrap() {
                let source = mistake
                    .apply(&own)
                    .expect("every mistake applies to step 9");
                cases.push((mistake, source));
            }
        }
        for (mistake, source) in cases {
            let verdict = judge_source(&context, &mut lab, &references, &mistake.path, &source);
            let named = verdict
                .looks_like
                .as_ref()
                .map(|l| l.candidate.title.as_str());
            let nearest = verdict.nearest.as_ref().unwrap();
            println!(
                "{} {}: pass {}, named {named:?}, ratio {:.3} ({:.3}/{:.3}), matching {}/{}",
                step.name,
                mistake.name,
                verdict.pass,
                nearest.ratio(),
                nearest.distance,
                nearest.distance_to_step,
                nearest.matching_views,
                verdict.views.len()
            );
            if verdict.pass || named != Some(mistake.title.as_str()) {
                failures.push(format!(
                    "{} {}: pass {}, named {named:?}",
                    step.name, mistake.name, verdict.pass
                ));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn each_steps_own_shader_passes_its_check() {
    let context = HeadlessContext::new().unwrap();
    for n in 1..=9 {
        let (_lab, references) = references(&context, n);
        let shader = tests::step(n).fragment_shader;
        let verdict = check(&references, n, &shader, Duration::from_secs(60)).unwrap();
        assert!(
            verdict.pass && verdict.looks_like.is_none(),
            "step {n}: {verdict:?}"
        );
        assert!(
            verdict.views.iter().all(|v| v.difference.max == 0),
            "step {n}: {verdict:?}"
        );
    }
}

#[test]
fn the_same_maths_in_another_order_passes() {
    let context = HeadlessContext::new().unwrap();
    let (_lab, references) = references(&context, 9);
    let verdict = check(
        &references,
        9,
        &exercise_shader("step09_reordered.glsl"),
        Duration::from_secs(60),
    )
    .unwrap();
    for view in &verdict.views {
        let d = view.difference;
        println!(
            "{}: mean {:.4}, p99 {}, max {}",
            view.name, d.mean, d.p99, d.max
        );
    }
    assert!(verdict.pass, "{verdict:?}");
}

#[test]
fn the_previous_steps_shader_is_named_as_the_missing_change() {
    let context = HeadlessContext::new().unwrap();
    let (_lab, references) = references(&context, 5);
    let verdict = check(
        &references,
        5,
        &tests::step(4).fragment_shader,
        Duration::from_secs(60),
    )
    .unwrap();
    let named = verdict
        .looks_like
        .map(|l| l.candidate.title)
        .unwrap_or_default();
    assert!(
        !verdict.pass && named.contains("this section's change is missing"),
        "{named}"
    );
    // A comment or a blank line more is still nothing written; a line that computes a
    // term that is zero everywhere is not, and the check says where it should show.
    let dir = tests::scratch_dir("exercise-unchanged");
    let previous = std::fs::read_to_string(tests::step(4).fragment_shader).unwrap();
    let commented = dir.join("commented.glsl");
    std::fs::write(
        &commented,
        previous.replace("void main()", "// TODO: §5\n\nvoid main()"),
    )
    .unwrap();
    let zero = dir.join("zero.glsl");
    std::fs::write(
        &zero,
        previous.replace(
            "    fragmentColor = vec4(outgoingLight",
            "    outgoingLight += material_specular_color * max(0.0, -1.0 - incomingIntensity);\n    fragmentColor = vec4(outgoingLight",
        ),
    )
    .unwrap();
    let cap = Duration::from_secs(60);
    let verdict = check(&references, 5, &commented, cap).unwrap();
    let title = verdict.looks_like.unwrap().candidate.title;
    assert!(
        title.contains("this section's change is missing"),
        "{title}"
    );
    assert_eq!(verdict.unchanged, None);
    let verdict = check(&references, 5, &zero, cap).unwrap();
    let said = exercise::summary(&verdict);
    assert!(
        said.contains("this section's term adds nothing anywhere")
            && !said.contains("change is missing")
            && said.contains("largest in the view `specular"),
        "{said}"
    );
}

#[test]
fn a_shader_that_does_not_compile_is_reported_with_its_file_and_line() {
    let context = HeadlessContext::new().unwrap();
    let (_lab, references) = references(&context, 1);
    let shader = exercise_shader("does_not_compile.glsl");
    match check(&references, 1, &shader, Duration::from_secs(60)) {
        Err(Failure::Compile(log)) => {
            assert!(log.contains(&format!("{}:35:", shader.display())), "{log}")
        }
        other => panic!("{other:?}"),
    }
    let missing = exercise_shader("no_such_shader.glsl");
    assert_eq!(
        check(&references, 1, &missing, Duration::from_secs(60)).unwrap_err(),
        Failure::Missing(missing)
    );
    // A folder, or a link to nothing, given as the file: said so, not "no such file".
    let folder = exercise_shader("");
    match check(&references, 1, &folder, Duration::from_secs(60)) {
        Err(Failure::NotAFile(_, why)) => assert!(why.contains("is a folder"), "{why}"),
        other => panic!("{other:?}"),
    }
    let dir = tests::scratch_dir("exercise-dangling");
    let link = dir.join("step01_basic.glsl");
    std::os::unix::fs::symlink(dir.join("gone.glsl"), &link).unwrap();
    match check(&references, 1, &link, Duration::from_secs(60)) {
        Err(Failure::NotAFile(_, why)) => assert!(why.contains("link to nothing"), "{why}"),
        other => panic!("{other:?}"),
    }
    let (a, b) = (dir.join("a.glsl"), dir.join("b.glsl"));
    std::os::unix::fs::symlink(&b, &a).unwrap();
    std::os::unix::fs::symlink(&a, &b).unwrap();
    match check(&references, 1, &a, Duration::from_secs(60)) {
        Err(Failure::NotAFile(_, why)) => assert!(why.contains("cannot be read"), "{why}"),
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_runaway_shader_times_out_instead_of_hanging() {
    let context = HeadlessContext::new().unwrap();
    let (_lab, references) = references(&context, 1);
    let started = Instant::now();
    let cap = Duration::from_secs(4);
    let result = check(&references, 1, &exercise_shader("runaway.glsl"), cap);
    assert!(
        matches!(&result, Err(Failure::Timeout { view, .. }) if view == "default"),
        "{result:?}"
    );
    assert!(
        started.elapsed() < Duration::from_secs(30),
        "took {:?}",
        started.elapsed()
    );
}

#[test]
fn the_views_are_fixed_and_each_isolates_what_its_step_adds() {
    let context = HeadlessContext::new().unwrap();
    let options = Options::with_size(64, 64);
    for n in [1, 2, 5, 8, 9] {
        let lab = Lab::new(&context.gl, tests::step(n), &options).unwrap();
        let defaults = lab.defaults();
        let first = views::list(&lab.step, &defaults).unwrap();
        assert_eq!(first, views::list(&lab.step, &defaults).unwrap());
        let names: Vec<&str> = first.iter().map(|v| v.name.as_str()).collect();
        assert_eq!(names[0], "default");
        // The views a step's section makes tell something, from that step on.
        let wanted: &[(&str, usize)] = &[
            ("alpha 0.5", 1),
            ("textured sphere, alpha 0.6", 1),
            ("coarse mesh", 2),
            (views::LIGHT_BEHIND_CAMERA, 2),
            ("specular alone", 5),
            ("specular map", 5),
            ("mirror alone", 8),
            ("mirror alone on the Debug cube map", 8),
            ("emissive varied", 9),
            ("emissive alone", 9),
        ];
        for (name, from) in wanted {
            assert_eq!(
                names.contains(name),
                n >= *from,
                "step {n}: {name} in {names:?}"
            );
        }
        // The views of another model name a bundled file.
        for view in first.iter().filter(|v| v.model.is_some()) {
            assert!(view.model.as_ref().unwrap().is_file(), "{view:?}");
        }
        // Figures that change only the shader, or repeat another's settings, add none.
        let figure_views = names.iter().filter(|n| n.starts_with("figure ")).count();
        let want = match n {
            2 | 9 => 1,
            8 => 3,
            _ => 0,
        };
        assert_eq!(figure_views, want, "{names:?}");
        const { assert!(views::SEEDED_VIEWS >= 4) };
        let seeded = &first[first.len() - views::SEEDED_VIEWS..];
        let light = |v: &views::View, key: &str| v.overrides["light"][key].as_float().unwrap();
        assert!(
            light(&seeded[0], "pitch_deg").abs() < 5.0,
            "grazing: {:?}",
            seeded[0]
        );
        for view in seeded {
            // Each lights the model: above its horizon, on the side the camera sees.
            let camera_yaw = view.overrides["camera"]["yaw_deg"].as_float().unwrap();
            assert!(light(view, "pitch_deg") < 0.0, "{view:?}");
            assert!(
                (light(view, "yaw_deg") - camera_yaw).abs() <= 70.0,
                "{view:?}"
            );
        }
        let exponents = seeded[1].overrides["materials"].as_table().unwrap();
        assert!(exponents
            .values()
            .all(|m| m["specular_exponent"].as_float().unwrap() >= 500.0));
    }
}

#[test]
fn the_report_has_the_table_and_a_heat_map_per_view() {
    let context = HeadlessContext::new().unwrap();
    let (_lab, references) = references(&context, 5);
    let mistake = (tests::step(5).folder()).join("mistakes/half-vector-not-normalized.glsl");
    let Outcome::Checked(verdict, frames) =
        exercise::check_file(&references, &starter(5), &mistake, Duration::from_secs(60))
    else {
        panic!("the mistake renders");
    };
    let text = exercise::table(&references, &mistake, &verdict);
    assert!(
        text.contains("FAIL") && text.contains("half vector is not normalized"),
        "{text}"
    );
    let dir = tests::scratch_dir("exercise-report");
    // A folder that is not a report's keeps its files, even one named like a heat map.
    std::fs::write(dir.join("99-someone-elses-heat.png"), "theirs").unwrap();
    exercise::write_report(&dir, &references, &frames, &text).unwrap();
    assert!(dir.join("99-someone-elses-heat.png").is_file());
    // In a report's folder, a heat map of an earlier run, of a view this run does not
    // have, goes.
    std::fs::remove_file(dir.join("99-someone-elses-heat.png")).unwrap();
    std::fs::write(dir.join("99-an-old-view-heat.png"), "old").unwrap();
    exercise::write_report(&dir, &references, &frames, &text).unwrap();
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names.len(), references.views.len() + 1, "{names:?}");
    assert_eq!(names[0], "00-default-heat.png");
    assert_eq!(names.last().unwrap(), "report.txt");
    let report = std::fs::read_to_string(dir.join("report.txt")).unwrap();
    assert!(
        report.starts_with(&text) && report.contains("00-default-heat.png"),
        "{report}"
    );
    // The default view fails, so its heat map shows where.
    let heat = image::open(dir.join("00-default-heat.png"))
        .unwrap()
        .to_rgb8();
    assert!(heat.pixels().any(|p| p.0 != [0, 0, 0]));
}

#[test]
fn the_compilers_warnings_are_shown() {
    let context = HeadlessContext::new().unwrap();
    let (_lab, references) = references(&context, 1);
    let shader = exercise_shader("warns.glsl");
    let verdict = check(&references, 1, &shader, Duration::from_secs(60)).unwrap();
    assert!(verdict.pass, "{verdict:?}");
    let path = shader.display().to_string();
    assert!(
        verdict
            .warnings
            .iter()
            .any(|w| w.starts_with(&format!("{path}:2")) && w.contains("GL_ARB_no_such_extension")),
        "{:?}",
        verdict.warnings
    );
    assert!(
        exercise::summary(&verdict).contains("compiler: "),
        "{}",
        exercise::summary(&verdict)
    );
}

#[test]
fn a_report_given_a_file_says_it_wants_a_folder() {
    let context = HeadlessContext::new().unwrap();
    let (_lab, references) = references(&context, 1);
    let file = tests::scratch_dir("exercise-report-file").join("report.txt");
    std::fs::write(&file, "mine").unwrap();
    let error = exercise::write_report(&file, &references, &[], "text").unwrap_err();
    assert!(format!("{error:#}").contains("is a file"), "{error:#}");
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "mine");
}
