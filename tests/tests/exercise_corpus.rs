//! The exercise check on a corpus of student-style shaders written for this test
//! (`tests/shaders/corpus/`): correct ones in other words and mistakes in and out of the
//! catalogue, each with its expected outcome on its second line:
//!
//! - `// expect: pass`: passes, and names nothing;
//! - `// expect: fail`: fails, and names nothing (no known mistake is what it does);
//! - `// expect: fail, named A|B`: fails, and names A or B (a mistake file's name, or
//!   `previous-step`); `... or none` also allows no name.
//!
//! A `// differs: PHRASE` line asks that what the check says include PHRASE: what
//! differs, or what it names.
//!
//! Each step's files are rendered in one batch in this process (they are trusted: the
//! child process and its caps are tested in `exercise.rs`).

use std::path::{Path, PathBuf};

use common::Options;
use lab_check::exercise::check::{self, References, Verdict};
use lab_render::headless::HeadlessContext;
use lab_render::shader::{build_program, read_source};
use lab_render::Lab;

struct Case {
    path: PathBuf,
    step: usize,
    pass: bool,
    names: Vec<String>,
    or_none: bool,
    differs: Vec<String>,
}

fn corpus() -> Vec<Case> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("shaders/corpus");
    let mut paths: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "glsl"))
        .collect();
    paths.sort();
    paths
        .into_iter()
        .map(|path| {
            let text = std::fs::read_to_string(&path).unwrap();
            let name = path.file_name().unwrap().to_string_lossy().into_owned();
            let step = name[1..2]
                .parse()
                .unwrap_or_else(|_| panic!("{name}: sN-…"));
            let expect = (text.lines().find_map(|l| l.strip_prefix("// expect: ")))
                .unwrap_or_else(|| panic!("{name}: no `// expect:` line"));
            let (outcome, named) = expect.split_once(", named ").unwrap_or((expect, ""));
            let (named, or_none) = match named.strip_suffix(" or none") {
                Some(named) => (named, true),
                None => (named, named.is_empty()),
            };
            assert!(["pass", "fail"].contains(&outcome), "{name}: {expect}");
            Case {
                path,
                step,
                pass: outcome == "pass",
                names: named
                    .split('|')
                    .filter(|n| !n.is_empty())
                    .map(str::to_string)
                    .collect(),
                or_none,
                differs: (text.lines())
                    .filter_map(|l| l.strip_prefix("// differs: "))
                    .map(str::to_string)
                    .collect(),
            }
        })
        .collect()
}

/// The short name of what a verdict names: a mistake file's stem, or `previous-step`.
fn named(verdict: &Verdict) -> Option<String> {
    let looks = verdict.looks_like.as_ref()?;
    Some(if looks.candidate.previous_step {
        "previous-step".to_string()
    } else {
        looks
            .candidate
            .path
            .file_stem()?
            .to_string_lossy()
            .into_owned()
    })
}

#[test]
fn every_corpus_shader_gets_its_expected_outcome() {
    let cases = corpus();
    assert!(cases.len() >= 40, "{} cases", cases.len());
    let context = HeadlessContext::new().unwrap();
    let gl = &context.gl;
    let vertex = lab_render::shader::vertex_shader_path();
    let vertex_source = read_source(&vertex).unwrap();
    let mut problems = Vec::new();
    let mut largest_for_correct = (0u8, String::new());
    for step in 1..=9 {
        let batch: Vec<&Case> = cases.iter().filter(|c| c.step == step).collect();
        if batch.is_empty() {
            continue;
        }
        let options = Options::with_size(check::CHECK_SIZE[0], check::CHECK_SIZE[1]);
        let mut lab = Lab::new(gl, tests::step(step), &options).unwrap();
        let references = References::new(gl, &mut lab).unwrap();
        let mut programs: Vec<_> = batch
            .iter()
            .map(|case| {
                let source = read_source(&case.path).unwrap();
                let program = build_program(gl, (&vertex, &vertex_source), (&case.path, &source));
                Some(program.unwrap_or_else(|e| panic!("{e:#}")))
            })
            .collect();
        let rendered = check::render_all(gl, &mut lab, &references.views, &mut programs, true);
        let rendered = rendered.unwrap();
        for (i, case) in batch.iter().enumerate() {
            let source = read_source(&case.path).unwrap();
            let verdict =
                references.judge_source(&rendered.frames[i], &rendered.non_finite[i], &source);
            let max = print_verdict(case, &verdict);
            if case.pass && max > largest_for_correct.0 {
                largest_for_correct = (max, file_name(case));
            }
            problems.extend(problems_with(case, &verdict));
        }
    }
    println!(
        "largest difference over the views for a correct shader: {} codes ({})",
        largest_for_correct.0, largest_for_correct.1
    );
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

fn file_name(case: &Case) -> String {
    case.path
        .file_name()
        .unwrap()
        .to_string_lossy()
        .into_owned()
}

/// Prints what the check made of a case (read with `--nocapture` when a case changes);
/// returns the largest difference over the views, in codes.
fn print_verdict(case: &Case, verdict: &Verdict) -> u8 {
    let max = verdict
        .views
        .iter()
        .map(|v| v.difference.max)
        .max()
        .unwrap_or(0);
    let nearest = verdict.nearest.as_ref().map(|n| {
        format!(
            "nearest {} at ratio {:.3} ({:.3}/{:.3}, {} views match)",
            n.candidate.path.file_stem().unwrap().to_string_lossy(),
            n.ratio(),
            n.distance,
            n.distance_to_step,
            n.matching_views
        )
    });
    println!(
        "{}: pass {}, named {:?}, max {max}, NaN/inf {}, {}",
        file_name(case),
        verdict.pass,
        named(verdict),
        verdict.non_finite(),
        nearest.unwrap_or_default()
    );
    if !verdict.pass {
        let said = lab_check::exercise::summary(verdict);
        for line in said.lines().skip(1) {
            println!("    {line}");
        }
    }
    max
}

/// How a case's verdict differs from its expected outcome, one line each.
fn problems_with(case: &Case, verdict: &Verdict) -> Vec<String> {
    if case.pass {
        problems_with_a_correct_shader(case, verdict)
    } else {
        problems_with_a_mistake(case, verdict)
    }
}

/// A correct shader passes and names nothing.
fn problems_with_a_correct_shader(case: &Case, verdict: &Verdict) -> Vec<String> {
    let name = named(verdict);
    if verdict.pass && name.is_none() {
        return Vec::new();
    }
    vec![format!(
        "{}: a correct shader: pass {}, named {name:?}",
        file_name(case),
        verdict.pass
    )]
}

/// A mistake fails, names what it expects (or nothing where allowed), and says what
/// its `// differs:` lines ask, or at least something about what differs.
fn problems_with_a_mistake(case: &Case, verdict: &Verdict) -> Vec<String> {
    let file = file_name(case);
    let name = named(verdict);
    let said = lab_check::exercise::summary(verdict);
    let mut problems = Vec::new();
    let name_ok = match &name {
        None => case.or_none,
        Some(n) => case.names.contains(n),
    };
    if verdict.pass || !name_ok {
        problems.push(format!(
            "{file}: want fail named {:?}{}, got pass {}, named {name:?}",
            case.names,
            if case.or_none { " or none" } else { "" },
            verdict.pass
        ));
    }
    // Step 1 has no light: what differs is never put down to it.
    if case.step == 1 && said.contains("light falls") {
        problems.push(format!("{file}: step 1 has no light: {said:?}"));
    }
    for phrase in &case.differs {
        if !said.contains(phrase.as_str()) {
            problems.push(format!("{file}: `{phrase}` not in {said:?}"));
        }
    }
    if name.is_none() && verdict.differs.is_empty() {
        problems.push(format!(
            "{file}: no name, and nothing said about what differs"
        ));
    }
    problems
}
