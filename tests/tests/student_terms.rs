//! The student's own terms at the worst pixel: `--check`'s report lists each local
//! variable of their `main` there, the GPU's value from a copy of their shader that
//! writes it out, beside the answer's term of the same name, and names the first that
//! differs. Student-style shaders from the corpus, each made wrong in one line as a
//! student would; and the raw value of a clamped term beside the clamped one.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Duration;

use common::Options;
use lab_check::exercise::check::{References, CHECK_SIZE};
use lab_check::exercise::{self, Outcome};
use lab_check::probe;
use lab_render::headless::HeadlessContext;
use lab_render::Lab;
use tests::reference::pixel::Seen;
use tests::reference::shading::Value;

/// The check's render child: the student's program at `step`.
fn starter(step: usize) -> impl Fn(&Path, &Path) -> Command {
    tests::check_child(env!("CARGO_BIN_EXE_lab_step"), step)
}

/// A corpus shader with `from` replaced by `to` (once), written to a scratch file; the
/// file and the line (from 1) the change is on.
fn changed(corpus: &str, from: &str, to: &str, scratch: &str) -> (PathBuf, u32) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("shaders/corpus")
        .join(corpus);
    let text = std::fs::read_to_string(&path).unwrap();
    let at = text
        .find(from)
        .unwrap_or_else(|| panic!("{from:?} not in {corpus}"));
    let line = text[..at].lines().count() as u32;
    let line = if text[..at].ends_with('\n') {
        line + 1
    } else {
        line.max(1)
    };
    let text = text.replacen(from, to, 1);
    let file = tests::scratch_dir(scratch).join(corpus);
    std::fs::write(&file, text).unwrap();
    (file, line)
}

/// Checks `shader` as `--check` does, the student's variables read with the check's
/// lab; the report's text.
fn report_of(step: usize, shader: &Path, report: &str) -> String {
    let context = HeadlessContext::new().unwrap();
    let gl = &context.gl;
    let options = Options::with_size(CHECK_SIZE[0], CHECK_SIZE[1]);
    let mut lab = Lab::new(gl, tests::step(step), &options).unwrap();
    let references = References::new(gl, &mut lab).unwrap();
    let cap = Duration::from_secs(60);
    let Outcome::Checked(mut verdict, frames) =
        exercise::check_file(&references, &starter(step), shader, cap)
    else {
        panic!("{} renders", shader.display());
    };
    assert!(!verdict.pass, "{} should fail", shader.display());
    exercise::explain_with_yours(&mut verdict, &references, gl, &mut lab, shader);
    let text = exercise::table(&references, shader, &verdict);
    let dir = tests::scratch_dir(report);
    exercise::write_report(&dir, &references, &frames, &text).unwrap();
    std::fs::read_to_string(dir.join("report.txt")).unwrap()
}

/// The report's block of the student's variables, a line each (indented lines after its
/// heading).
fn your_lines(report: &str) -> Vec<&str> {
    let (_, block) = report
        .split_once("Your shader's variables there")
        .unwrap_or_else(|| panic!("no variables of the student's in the report:\n{report}"));
    (block.lines().skip(1))
        .take_while(|l| l.starts_with("  "))
        .map(str::trim)
        .collect()
}

/// `(a, b, c)` or `a` → the numbers.
fn numbers(text: &str) -> Vec<f64> {
    let text = text.trim().trim_start_matches('(');
    let inner = &text[..text.find(')').unwrap_or(text.len())];
    let inner = inner.split(';').next().unwrap();
    (inner.split(", "))
        .map(|v| {
            v.trim()
                .parse()
                .unwrap_or_else(|_| panic!("a number: {v:?}"))
        })
        .collect()
}

/// The value of `name = …` in the answer's terms of the report.
fn answers(report: &str, name: &str) -> Vec<f64> {
    let line = (report.lines())
        .find_map(|l| l.trim().strip_prefix(&format!("{name} = ")))
        .unwrap_or_else(|| panic!("no answer's {name}:\n{report}"));
    numbers(line)
}

#[test]
fn a_sign_error_in_one_line_is_the_first_differing_term() {
    // The lab's text in a student's words, each time with one sign wrong.
    for (from, to, name) in [
        (
            "normalize(viewSpaceDirToEye + viewSpaceDirToLight)",
            "normalize(viewSpaceDirToEye - viewSpaceDirToLight)",
            "halfVector",
        ),
        (
            "dot(viewSpaceNormal, viewSpaceDirToLight)",
            "dot(-viewSpaceNormal, viewSpaceDirToLight)",
            "incomingIntensity",
        ),
    ] {
        let (shader, line) = changed("s5-lab-text.glsl", from, to, &format!("terms-{name}"));
        let report = report_of(5, &shader, &format!("terms-{name}-report"));
        let first = format!("first differing: {name} (line {line})");
        assert!(report.contains(&first), "want `{first}`:\n{report}");
        let lines = your_lines(&report);
        let at = (lines.iter())
            .position(|l| l.contains(&format!(" {name} = ")))
            .unwrap();
        // Every line before it agrees with the answer's, and it does not.
        for before in &lines[..at] {
            assert!(before.ends_with(": same"), "{before}\n{report}");
        }
        assert!(
            lines[at].contains("differs: the first that does"),
            "{report}"
        );
        assert!(lines[at].starts_with(&format!("line {line}: ")), "{report}");
    }
}

#[test]
fn a_helper_function_and_other_names_are_listed_with_the_gpus_values() {
    // Blinn-Phong in a helper, every variable named in the student's own way; wrong in
    // the helper (the half vector from the eye to the light), so the check fails.
    let (shader, _) = changed(
        "s5-helper.glsl",
        "vec3 h = normalize(l + v);",
        "vec3 h = normalize(l - v);",
        "terms-helper",
    );
    let report = report_of(5, &shader, "terms-helper-report");
    let lines = your_lines(&report);
    let names: Vec<&str> = (lines.iter())
        .filter_map(|l| {
            l.split_once(" = ")
                .map(|(a, _)| a.rsplit(' ').next().unwrap())
        })
        .collect();
    assert_eq!(
        names,
        ["kd", "ks", "n", "l", "v", "Li", "colour"],
        "{report}"
    );
    assert!(
        report.contains("none of your variables has a name the answer's terms have"),
        "{report}"
    );
    // The GPU's values are the student's variables: `n` is the answer's normal, `l` its
    // direction to the light, `colour` is what the student wrote out.
    let value = |name: &str| {
        let line = lines
            .iter()
            .find(|l| l.contains(&format!(" {name} = ")))
            .unwrap();
        numbers(line.split_once(" = ").unwrap().1)
    };
    for (yours, answer) in [("n", "viewSpaceNormal"), ("l", "viewSpaceDirToLight")] {
        let (a, b) = (value(yours), answers(&report, answer));
        for c in 0..3 {
            assert!(
                (a[c] - b[c]).abs() < 1e-3,
                "{yours} {a:?} against {answer} {b:?}"
            );
        }
    }
    let linear = (report.lines())
        .find_map(|l| l.strip_prefix("yours in linear (a float render): "))
        .unwrap();
    let (colour, linear) = (value("colour"), numbers(linear));
    for c in 0..3 {
        assert!(
            (colour[c] - linear[c]).abs() < 1e-4,
            "{colour:?} against {linear:?}"
        );
    }
}

#[test]
fn a_clamped_term_shows_its_raw_value() {
    // The dark side of the ball at step 2: the light is behind the surface there, so
    // `incomingIntensity` is 0 and its dot product is negative.
    let context = HeadlessContext::new().unwrap();
    let gl = &context.gl;
    let mut lab = Lab::new(gl, tests::step(2), &Options::with_size(160, 120)).unwrap();
    let mut found = None;
    'search: for y in (10..110).step_by(5) {
        for x in (10..150).step_by(5) {
            let p = probe::probe(gl, &mut lab, [x, y]).unwrap();
            if let Seen::Surface(s) = &p.reference.seen {
                let term = s.terms.iter().find(|t| t.0 == "incomingIntensity");
                if let Some((_, Value::Clamped { raw, .. })) = term {
                    if *raw < -0.2 {
                        found = Some(p);
                        break 'search;
                    }
                }
            }
        }
    }
    let printed = found
        .expect("a pixel facing away from the light")
        .to_string();
    let lines: Vec<&str> = printed.lines().collect();
    let at = lines
        .iter()
        .position(|l| l.starts_with("incomingIntensity = "))
        .unwrap();
    assert_eq!(lines[at], "incomingIntensity = 0.0000", "{printed}");
    let raw = (lines[at + 1].strip_prefix("incomingIntensity (raw dot) = "))
        .unwrap_or_else(|| panic!("no raw value after the clamped one:\n{printed}"));
    let raw: f64 = raw.parse().unwrap();
    // It is the dot product of the two directions printed above it.
    let vector = |name: &str| {
        let line = lines
            .iter()
            .find_map(|l| l.strip_prefix(&format!("{name} = ")))
            .unwrap();
        numbers(line)
    };
    let (n, l) = (vector("viewSpaceNormal"), vector("viewSpaceDirToLight"));
    let dot: f64 = (0..3).map(|c| n[c] * l[c]).sum();
    assert!((dot - raw).abs() < 1e-3, "{dot} against {raw}:\n{printed}");
    assert!(raw < 0.0);
}

#[test]
fn the_steps_own_shaders_agree_with_the_answer_everywhere() {
    // No false alarm: at many pixels of every step, each of the step's own variables
    // read from the GPU is the reference's within the tolerance.
    use lab_check::probe::yours::{compare, Agreement, Copies};
    let context = HeadlessContext::new().unwrap();
    let gl = &context.gl;
    let size = [120, 80];
    for n in 1..=9 {
        let step = tests::step(n);
        let source = std::fs::read_to_string(&step.fragment_shader).unwrap();
        let mut copies = Copies::build(gl, &step.fragment_shader, &source);
        let mut lab = Lab::new(gl, step, &Options::with_size(size[0], size[1])).unwrap();
        let mut compared_pixels = 0;
        for y in (4..80).step_by(9) {
            for x in (4..120).step_by(9) {
                let p = probe::probe(gl, &mut lab, [x, y]).unwrap();
                let Seen::Surface(s) = &p.reference.seen else {
                    continue;
                };
                if s.transparent || !p.reference.others.is_empty() {
                    continue;
                }
                let yours = copies.read(gl, &mut lab, size, [x, y]).unwrap();
                let compared = compare(&yours, &s.terms);
                assert_eq!(compared.len(), s.terms.len(), "step {n}: {compared:?}");
                for c in &compared {
                    assert_eq!(c.agreement, Agreement::Same, "step {n} at {x},{y}: {c:?}");
                }
                compared_pixels += 1;
            }
        }
        assert!(compared_pixels >= 10, "step {n}: {compared_pixels} pixels");
    }
}
