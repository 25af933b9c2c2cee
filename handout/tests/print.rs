//! The handout printed for real: Chromium prints both editions on A4 and US Letter
//! through `handout --pdf`'s own code, and poppler's `pdfinfo` and `pdftotext` read the
//! pages back: a cover page, then each step on one sheet (one page, or two whose second
//! starts at a page break), each step starting on a page of its own.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

use common::Step;
use handout::{Config, Edition, Handout, Paper};
use lab_scene::cli::Size;
use tests::scratch_dir;

/// The most pages a handout may have: the cover and two per step (no appendix).
const MOST_PAGES: usize = 1 + 2 * 9;

/// Chromium (or Chrome) and poppler's tools, or why the test cannot run. Under CI=true
/// a missing tool fails the test; elsewhere it is skipped, saying so.
fn tools(test: &str) -> Option<PathBuf> {
    let browser = handout::pdf::find_browser();
    let poppler = ["pdfinfo", "pdftotext"]
        .iter()
        .all(|tool| Command::new(tool).arg("-v").output().is_ok());
    let missing = match (&browser, poppler) {
        (Some(_), true) => return browser,
        (None, _) => "no Chromium or Chrome (apt-get install chromium)",
        (_, false) => "no pdfinfo or pdftotext (apt-get install poppler-utils)",
    };
    tests::cannot_run(test, missing);
    None
}

/// One rendered handout (the default view and figures at a small size), for every
/// edition and paper: only the layout changes between them.
fn rendered() -> &'static (PathBuf, Handout) {
    static HANDOUT: OnceLock<(PathBuf, Handout)> = OnceLock::new();
    HANDOUT.get_or_init(|| {
        let dir = scratch_dir("handout-print");
        let config = Config {
            size: Size {
                width: 240,
                height: 160,
            },
            ..Config::new(&dir)
        };
        let handout = handout::generate(&all_steps::all_steps(), &config).expect("generate");
        (dir, handout)
    })
}

/// Writes the handout's page for `edition` on `paper` into `dir` and prints it.
fn print(
    browser: &Path,
    dir: &Path,
    handout: &Handout,
    edition: Edition,
    paper: Paper,
) -> (PathBuf, Vec<handout::model::Overflow>) {
    let handout = Handout {
        edition,
        paper,
        ..handout.clone()
    };
    let (page, overflows) = handout::html::render(&handout);
    let name = format!("{}-{:?}", edition.flag(), paper).to_lowercase();
    let html = dir.join(format!("{name}.html"));
    std::fs::write(&html, page).unwrap();
    let pdf = dir.join(format!("{name}.pdf"));
    handout::pdf::print(browser, &html, &pdf).expect("print");
    (pdf, overflows)
}

/// The PDF's page count and page size in points, from `pdfinfo`.
fn pdf_info(pdf: &Path) -> (usize, String) {
    let output = Command::new("pdfinfo").arg(pdf).output().expect("pdfinfo");
    let text = String::from_utf8_lossy(&output.stdout).into_owned();
    let field = |name: &str| {
        (text.lines())
            .find_map(|line| line.strip_prefix(name))
            .map(|rest| rest.trim().to_string())
            .unwrap_or_else(|| panic!("pdfinfo gave no {name}:\n{text}"))
    };
    (field("Pages:").parse().unwrap(), field("Page size:"))
}

/// The text of page `n` (from 1), from `pdftotext`.
fn page_text(pdf: &Path, n: usize) -> String {
    let output = Command::new("pdftotext")
        .args(["-layout", "-f", &n.to_string(), "-l", &n.to_string()])
        .arg(pdf)
        .arg("-")
        .output()
        .expect("pdftotext");
    String::from_utf8_lossy(&output.stdout).into_owned()
}

fn first_line(text: &str) -> &str {
    text.lines()
        .map(str::trim)
        .find(|l| !l.is_empty())
        .unwrap_or("")
}

/// The pages of each step, from their first lines: a step's sheet begins with
/// "Step N of 9" at the top of a page and its back page with "Step N · …(continued".
fn pages_of_steps(pdf: &Path, pages: usize, steps: usize) -> Vec<Vec<usize>> {
    let mut sheets = vec![Vec::new(); steps];
    for n in 2..=pages {
        let text = page_text(pdf, n);
        let top = first_line(&text);
        let step = (1..=steps).find(|s| {
            top.starts_with(&format!("Step {s} of {steps} "))
                || (top.starts_with(&format!("Step {s} · ")) && top.contains("(continued"))
        });
        let step = step.unwrap_or_else(|| panic!("{}: page {n} begins `{top}`", pdf.display()));
        sheets[step - 1].push(n);
    }
    sheets
}

#[test]
fn both_editions_print_a_cover_and_a_sheet_a_step_on_a4_and_letter() {
    let Some(browser) = tools("both_editions_print_a_cover_and_a_sheet_a_step_on_a4_and_letter")
    else {
        return;
    };
    let (dir, handout) = rendered();
    for edition in [Edition::Teacher, Edition::Student] {
        for paper in [Paper::A4, Paper::Letter] {
            let what = format!("{} on {}", edition.name(), paper.name());
            let (pdf, overflows) = print(&browser, dir, handout, edition, paper);
            assert!(overflows.is_empty(), "{what}: left out {overflows:?}");
            let (pages, size) = pdf_info(&pdf);
            assert!(pages <= MOST_PAGES, "{what}: {pages} pages");
            let expected = match paper {
                Paper::A4 => "(A4)",
                Paper::Letter => "(letter)",
            };
            assert!(size.ends_with(expected), "{what}: page size {size}");

            let cover = page_text(&pdf, 1);
            assert!(
                first_line(&cover).starts_with("Shading Lab"),
                "{what}: {cover}"
            );
            assert!(
                cover.contains(edition.name()),
                "{what}: the cover's edition"
            );
            assert!(
                !cover.contains("Step 1 of 9"),
                "{what}: step 1 on the cover"
            );

            let sheets = pages_of_steps(&pdf, pages, 9);
            for (i, sheet) in sheets.iter().enumerate() {
                let step = i + 1;
                assert!(
                    (1..=2).contains(&sheet.len()),
                    "{what}: step {step} on pages {sheet:?}"
                );
                // Its first page first, then its back page: one sheet, in order.
                let front = page_text(&pdf, sheet[0]);
                assert!(
                    first_line(&front).starts_with(&format!("Step {step} of 9")),
                    "{what}: step {step} starts on page {} with `{}`",
                    sheet[0],
                    first_line(&front)
                );
                assert!(front.contains(edition.name()), "{what}: step {step}");
                if let [first, second] = sheet[..] {
                    assert_eq!(second, first + 1, "{what}: step {step}");
                }
            }
            // What each edition has, and what the student's must not.
            let all: String = (1..=pages).map(|n| page_text(&pdf, n)).collect();
            let has = |text: &str| all.contains(text);
            match edition {
                Edition::Teacher => {
                    assert!(has("One pixel, term by term") && has("Rust setup since step 7"));
                    assert!(has("Mistakes the check recognises"), "{what}");
                    assert!(has("+++ step08_envmap/src/lib.rs"), "{what}");
                }
                Edition::Student => {
                    assert!(has("Your task") && has("Figures to reproduce"), "{what}");
                    assert!(has("left blank") && has("(1)"), "{what}");
                    assert!(!has("One pixel, term by term"), "{what}: an answer");
                    assert!(!has("+++ step"), "{what}: a diff");
                    // Step 5's new line is a blank on its sheet (later steps show it).
                    let five: String = sheets[4].iter().map(|&n| page_text(&pdf, n)).collect();
                    assert!(
                        !five.contains("halfVector = safeNormalize"),
                        "{what}: an answer"
                    );
                    assert!(five.contains("Blinn-Phong"), "{what}: step 5's hints");
                }
            }
        }
    }
}

/// Copies a step crate's shader and lib.rs into `dir`; returns the step pointing at them.
fn copy_step(step: &Step, dir: &Path) -> Step {
    let from = step.fragment_shader.parent().unwrap().parent().unwrap();
    let to = dir.join(step.name);
    for file in ["shaders/fragment.glsl", "src/lib.rs"] {
        std::fs::create_dir_all(to.join(file).parent().unwrap()).unwrap();
        std::fs::copy(from.join(file), to.join(file)).unwrap();
    }
    Step {
        fragment_shader: to.join("shaders/fragment.glsl"),
        ..step.clone()
    }
}

#[test]
fn a_step_too_long_for_its_sheet_says_what_was_left_out() {
    let Some(browser) = tools("a_step_too_long_for_its_sheet_says_what_was_left_out") else {
        return;
    };
    let dir = scratch_dir("handout-print-long");
    let seven = copy_step(&all_steps::step(7), &dir);
    let eight = copy_step(&all_steps::step(8), &dir);
    // As a teacher might: a long debugging helper pasted into step 8's shader, with
    // comments, lines long enough to wrap, and no blank line in it.
    let mut helper = String::from("\n// Debug views, one per term, picked with a constant.\n");
    for i in 0..140 {
        helper.push_str(&format!(
            "vec3 debugView{i}(vec3 n, vec3 l, vec3 v) {{ return vec3(max(0.0, dot(n, l)) * \
             {i}.0 / 140.0, dot(n, v), length(l - v) * 0.5); }} // view {i}\n"
        ));
    }
    let shader = std::fs::read_to_string(&eight.fragment_shader).unwrap();
    let edited = shader.replacen("void main()", &format!("{helper}\nvoid main()"), 1);
    std::fs::write(&eight.fragment_shader, edited).unwrap();

    // Laid out alone, the two are steps 1 and 2 of 2.
    let pages = handout::read_pages(&[seven, eight]).unwrap();
    for edition in [Edition::Teacher, Edition::Student] {
        let handout = Handout::of_pages(pages.clone(), edition, Paper::Letter);
        let (pdf, overflows) = print(&browser, &dir, &handout, edition, Paper::Letter);
        let what = edition.name();
        assert_eq!(overflows.len(), 1, "{what}: {overflows:?}");
        assert_eq!(overflows[0].step, "step08_envmap", "{what}");
        let (count, _) = pdf_info(&pdf);
        let sheets = pages_of_steps(&pdf, count, 2);
        assert!(
            sheets[1].len() <= 2,
            "{what}: step 8 on pages {:?}",
            sheets[1]
        );
        let back = page_text(&pdf, *sheets[1].last().unwrap());
        let back = back.split_whitespace().collect::<Vec<_>>().join(" ");
        assert!(
            back.contains("Does not fit.") && back.contains("Step 2 (step08_envmap)"),
            "{what}: no note on the back page:\n{back}"
        );
        let left_out = &overflows[0].left_out[0];
        let expected = match edition {
            Edition::Teacher => "the fragment shader's diff",
            Edition::Student => "the shader",
        };
        assert!(left_out.starts_with(expected), "{what}: {left_out}");
        assert!(back.contains(expected), "{what}: the note names {expected}");
    }
}

#[test]
fn pdf_without_a_browser_says_what_to_install_and_writes_nothing() {
    let dir = scratch_dir("handout-no-browser");
    let empty = dir.join("a PATH without browsers");
    std::fs::create_dir_all(&empty).unwrap();
    let out = dir.join("out");
    let output = Command::new(env!("CARGO_BIN_EXE_handout"))
        .args(["--pdf", "--paper", "letter", "--out"])
        .arg(&out)
        .env("PATH", &empty)
        .output()
        .expect("run handout");
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("--pdf") && stderr.contains("apt-get install chromium"),
        "{stderr}"
    );
    assert!(stderr.contains("print it to PDF there"), "{stderr}");
    // Said before any rendering: no half-made handout is left behind.
    assert!(!out.join("index.html").exists());
}
