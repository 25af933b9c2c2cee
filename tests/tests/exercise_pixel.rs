//! A failing check points at one pixel: the worst pixel of the worst view, the
//! student's code and the answer's there, and the answer's quantities at that pixel as
//! `--probe X,Y` prints them. Here the report of a student-style wrong shader from the
//! corpus is read as a student would, and its numbers are checked against a probe of
//! the step run separately with the view's settings, from a settings file.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Duration;

use common::Options;
use lab_check::exercise::check::{References, CHECK_SIZE};
use lab_check::exercise::views::View;
use lab_check::exercise::{self, Outcome};
use lab_render::headless::HeadlessContext;
use lab_render::Lab;

/// The check's render child: the student's program at `step`.
fn starter(step: usize) -> impl Fn(&Path, &Path) -> Command {
    tests::check_child(env!("CARGO_BIN_EXE_lab_step"), step)
}

fn corpus(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("shaders/corpus")
        .join(name)
}

/// Checks `shader` as `--check` does and writes its report; the report's text, the
/// student's frames and the references.
fn checked(
    context: &HeadlessContext,
    step: usize,
    shader: &Path,
    report: &str,
) -> (String, Vec<image::RgbImage>, References) {
    let options = Options::with_size(CHECK_SIZE[0], CHECK_SIZE[1]);
    let mut lab = Lab::new(&context.gl, tests::step(step), &options).unwrap();
    let references = References::new(&context.gl, &mut lab).unwrap();
    let cap = Duration::from_secs(60);
    let Outcome::Checked(mut verdict, frames) =
        exercise::check_file(&references, &starter(step), shader, cap)
    else {
        panic!("{} renders", shader.display());
    };
    exercise::explain(&mut verdict, &references, &lab);
    let text = exercise::table(&references, shader, &verdict);
    let dir = tests::scratch_dir(report);
    exercise::write_report(&dir, &references, &frames, &text).unwrap();
    let report = std::fs::read_to_string(dir.join("report.txt")).unwrap();
    (report, frames, references)
}

/// `(R, G, B)` → the codes.
fn codes(text: &str) -> [u8; 3] {
    let inner = text.trim().trim_start_matches('(').trim_end_matches(')');
    let parts: Vec<u8> = inner
        .split(',')
        .map(|p| p.trim().parse().unwrap())
        .collect();
    [parts[0], parts[1], parts[2]]
}

#[test]
fn a_failing_checks_report_names_the_worst_pixel_and_the_answers_terms_there() {
    // A student's Phong: the reflected light direction instead of the half vector.
    let view = worst_pixel_of(5, "s5-phong.glsl", "exercise-pixel-fail");
    assert_eq!(view, "specular alone");
}

#[test]
fn on_the_coarse_mesh_the_terms_are_the_coarse_meshs() {
    // The normal used as interpolated: short between the coarse mesh's vertices.
    let view = worst_pixel_of(3, "s3-raw-normal.glsl", "exercise-pixel-coarse");
    assert_eq!(view, "coarse mesh");
}

/// The report's worst pixel: `X,Y in `VIEW`: yours (…), the answer's (…) (8-bit codes,
/// N apart)`.
struct Worst<'a> {
    x: u32,
    y: u32,
    view_name: &'a str,
    yours: [u8; 3],
    answer: [u8; 3],
}

fn worst_pixel(report: &str) -> Worst<'_> {
    let headline = (report.lines())
        .find_map(|l| l.strip_prefix("worst pixel: "))
        .unwrap_or_else(|| panic!("no worst pixel in the report:\n{report}"));
    let (at, rest) = headline.split_once(" in `").unwrap();
    let (view_name, rest) = rest.split_once("`: yours ").unwrap();
    let (yours, rest) = rest.split_once(", the answer's ").unwrap();
    let answer = &rest[..rest.find(')').unwrap() + 1];
    let (x, y) = at.split_once(',').unwrap();
    Worst {
        x: x.parse().unwrap(),
        y: y.parse().unwrap(),
        view_name,
        yours: codes(yours),
        answer: codes(answer),
    }
}

/// The view is the worst one, and the pixel the worst in it; returns the view's index.
fn assert_the_worst_of_the_worst_view(
    report: &str,
    worst: &Worst,
    frames: &[image::RgbImage],
    references: &References,
) -> usize {
    let Worst {
        x,
        y,
        view_name,
        yours,
        answer,
    } = *worst;
    let index = (references.views.iter())
        .position(|v| v.name == view_name)
        .unwrap_or_else(|| panic!("no view `{view_name}`"));
    let (frame, expected) = (&frames[index], &references.expected[index]);
    assert_eq!(frame.get_pixel(x, y).0, yours);
    assert_eq!(expected.get_pixel(x, y).0, answer);
    let most = |a: &image::RgbImage, b: &image::RgbImage| {
        (a.pixels().zip(b.pixels()))
            .flat_map(|(p, q)| (0..3).map(move |c| p[c].abs_diff(q[c])))
            .max()
            .unwrap()
    };
    let here = (0..3).map(|c| yours[c].abs_diff(answer[c])).max().unwrap();
    assert_eq!(
        here,
        most(frame, expected),
        "not the worst pixel of its view"
    );
    assert!(here > exercise::check::MAX_CODES, "{report}");
    for (other, expected) in frames.iter().zip(&references.expected) {
        assert!(most(other, expected) <= here, "not the worst view");
    }
    index
}

/// The student's linear value there, from the child's float render: its sRGB code is
/// the student's 8-bit code.
fn assert_the_linear_value_is_yours(report: &str, yours: [u8; 3]) {
    let linear = (report.lines())
        .find_map(|l| l.strip_prefix("yours in linear (a float render): ("))
        .unwrap_or_else(|| panic!("no linear value:\n{report}"));
    let linear: Vec<f64> = (linear[..linear.find(')').unwrap()].split(", "))
        .map(|v| v.parse().unwrap())
        .collect();
    for c in 0..3 {
        let code = reference::sampling::srgb_code(linear[c]);
        assert!(
            code.abs_diff(yours[c]) <= 1,
            "channel {c}: {code} against {yours:?}"
        );
    }
}

/// The answer's quantities in the report, as `name = value` lines, with step 5's (and
/// step 3's) main terms among them.
fn answers_terms(report: &str) -> Vec<&str> {
    let block = report
        .split_once("prints them with the view's settings):\n")
        .unwrap_or_else(|| panic!("no terms in the report:\n{report}"))
        .1;
    let terms: Vec<&str> = (block.lines())
        .take_while(|l| l.starts_with("  "))
        .map(str::trim)
        .collect();
    let names: Vec<&str> = terms
        .iter()
        .map(|l| l.split(" = ").next().unwrap())
        .collect();
    for name in [
        "material",
        "viewSpaceNormal",
        "incomingIntensity",
        "outgoingLight",
    ] {
        assert!(names.contains(&name), "{name} missing: {terms:?}");
    }
    terms
}

/// The view's settings as a settings file holds them; the report gives the same, for
/// the student to probe the view with.
fn view_settings(report: &str, view: &View) -> toml::Table {
    let mut table = view.overrides.clone();
    table.insert("version".into(), toml::Value::Integer(2));
    if let Some(model) = &view.model {
        table.insert("model".into(), model.display().to_string().into());
    }
    let given = report
        .split_once("\n----\n")
        .and_then(|(_, rest)| rest.split_once("----\n"))
        .unwrap_or_else(|| panic!("no settings in the report:\n{report}"))
        .0;
    assert_eq!(toml::from_str::<toml::Table>(given).unwrap(), table);
    table
}

/// The reference's colour among the terms, encoded, is the answer's code within the
/// tolerance.
fn assert_the_references_colour_is_the_answer(terms: &[&str], answer: [u8; 3]) {
    let colour = (terms.iter())
        .find_map(|l| l.strip_prefix("fragmentColor = "))
        .unwrap();
    let linear: Vec<f64> = (colour.trim_matches(|c| c == '(' || c == ')').split(", "))
        .map(|v| v.parse().unwrap())
        .collect();
    for c in 0..3 {
        let code = reference::sampling::srgb_code(linear[c]);
        assert!(
            code.abs_diff(answer[c]) <= exercise::check::MAX_CODES,
            "channel {c}: the reference's {code} against the answer's {}",
            answer[c]
        );
    }
}

/// Checks a corpus shader that fails at `step`, reads its report's worst pixel and
/// checks it against the frames and a probe of the step with the view's settings;
/// returns the view's name.
fn worst_pixel_of(step: usize, file: &str, report_dir: &str) -> String {
    let context = HeadlessContext::new().unwrap();
    let shader = corpus(file);
    let (report, frames, references) = checked(&context, step, &shader, report_dir);
    assert!(report.contains("FAIL"), "{report}");
    let worst = worst_pixel(&report);
    let index = assert_the_worst_of_the_worst_view(&report, &worst, &frames, &references);
    let Worst {
        x,
        y,
        view_name,
        yours,
        answer,
    } = worst;
    assert_the_linear_value_is_yours(&report, yours);
    let terms = answers_terms(&report);

    // The step probed on its own, from a settings file with the view's settings, at the
    // check's size: the same terms, and its screen is the answer's frame there.
    let table = view_settings(&report, &references.views[index]);
    let dir = tests::scratch_dir("exercise-pixel-probe");
    let settings = dir.join("view.toml");
    std::fs::write(&settings, toml::to_string(&table).unwrap()).unwrap();
    let options = Options {
        settings: Some(settings),
        ..Options::with_size(CHECK_SIZE[0], CHECK_SIZE[1])
    };
    let mut lab = Lab::new(&context.gl, tests::step(step), &options).unwrap();
    let probe = lab_check::probe::probe(&context.gl, &mut lab, [x, y]).unwrap();
    assert_eq!(
        probe.screen, answer,
        "the answer's code is not the probe's screen"
    );
    let printed = probe.to_string();
    let probed: Vec<&str> = printed.lines().collect();
    assert_eq!(
        probed[..terms.len()],
        terms[..],
        "the report's terms are not what --probe {x},{y} prints:\n{printed}"
    );
    assert_the_references_colour_is_the_answer(&terms, answer);
    view_name.to_string()
}

#[test]
fn a_passing_checks_report_has_no_worst_pixel() {
    let context = HeadlessContext::new().unwrap();
    // The lab's text in a student's words: passes.
    let shader = corpus("s5-lab-text.glsl");
    let (report, ..) = checked(&context, 5, &shader, "exercise-pixel-pass");
    assert!(report.contains("PASS"), "{report}");
    assert!(!report.contains("worst pixel"), "{report}");
    assert!(!report.contains("The answer's quantities"), "{report}");
}
