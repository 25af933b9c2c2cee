//! One verdict everywhere: the window's exercise check says what `--check` says. For each
//! step, a window is opened in exercise mode (under an Xvfb of the test's own) on a model
//! that is not the check's (the coarse sphere), starting from the previous step's shader
//! as a student does; then the step's own answer and every corpus shader of the step
//! (`tests/shaders/corpus/sN-*.glsl`) are saved into the exercise file in turn, and after
//! each save the table the window prints is compared with `--check` on the same file:
//! the same views, pass or fail each, means within 0.01 codes, the same verdict in words.
//! The step's own answer passes in the window at every step.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::mpsc::Receiver;
use std::time::{Duration, Instant};

use tests::display::{lines_of, Display};
use tests::{scratch_dir, step};

/// The step program the student runs, any step (`SHADING_LAB_TEST_STEP`).
const LAB: &str = env!("CARGO_BIN_EXE_lab_step");

/// A table as `--check` prints it: a row per view, then the verdict's paragraph.
#[derive(Debug)]
struct Table {
    rows: Vec<Row>,
    verdict: String,
}

#[derive(Debug)]
struct Row {
    view: String,
    pass: bool,
    mean: f64,
}

/// The table in `lines`, from its `Check of` line to the line before `until`.
fn parse(lines: &[String]) -> Table {
    let start = (lines.iter().rposition(|l| l.starts_with("Check of ")))
        .unwrap_or_else(|| panic!("no `Check of` line in {lines:#?}"));
    let lines = &lines[start + 1..];
    let mut rows = Vec::new();
    let mut rest = lines.iter();
    // A file that has no frames (it does not build, say) has no rows.
    if lines
        .first()
        .is_some_and(|l| l.trim_start().starts_with("view "))
    {
        rest.next();
        for line in rest.by_ref() {
            if line.starts_with('(') {
                break;
            }
            let words: Vec<&str> = line.split_whitespace().collect();
            let n = words.len();
            assert!(n >= 6, "a row of the table: {line:?}");
            rows.push(Row {
                view: words[..n - 5].join(" "),
                pass: match words[n - 5] {
                    "pass" => true,
                    "FAIL" => false,
                    other => panic!("pass or FAIL, not {other:?} in {line:?}"),
                },
                mean: words[n - 4].parse().expect("the mean is a number"),
            });
        }
    }
    let verdict: Vec<&str> = rest
        .map(String::as_str)
        .take_while(|l| {
            !["wrote ", "worst pixel:", "check: "]
                .iter()
                .any(|s| l.starts_with(s))
        })
        .collect();
    Table {
        rows,
        verdict: verdict.join("\n").trim().to_string(),
    }
}

fn assert_same(window: &Table, cli: &Table, file: &Path) {
    let name = file.display();
    assert_eq!(
        (window.rows.iter().map(|r| (&r.view, r.pass))).collect::<Vec<_>>(),
        (cli.rows.iter().map(|r| (&r.view, r.pass))).collect::<Vec<_>>(),
        "{name}: the window's views and results against --check's"
    );
    for (w, c) in window.rows.iter().zip(&cli.rows) {
        assert!(
            (w.mean - c.mean).abs() <= 0.01,
            "{name}, view {}: the window's mean {} against --check's {}",
            w.view,
            w.mean,
            c.mean
        );
    }
    assert_eq!(window.verdict, cli.verdict, "{name}: the verdict in words");
}

/// `--check FILE` as a student runs it; its printed table.
fn check_on_command_line(number: usize, file: &Path, report: &Path) -> Child {
    Command::new(LAB)
        .env("SHADING_LAB_TEST_STEP", number.to_string())
        .arg("--check")
        .arg(file)
        .arg("--report")
        .arg(report)
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .expect("the step program starts")
}

/// Stderr lines of the window up to its next verdict (`check: PASS…` or `check: FAIL…`,
/// the last line). A save written in place may be seen half-written, a build that fails
/// (`check: out of date…`) before the whole file's: after one, the verdict may still come,
/// and if none comes within a while the out-of-date line is the last.
fn next_check(errors: &Receiver<String>, what: &str) -> Vec<String> {
    let mut end = Instant::now() + Duration::from_secs(120);
    let mut seen: Vec<String> = Vec::new();
    loop {
        let line = match errors.recv_timeout(end.saturating_duration_since(Instant::now())) {
            Ok(line) => line,
            Err(_) if seen.iter().any(|l| l.starts_with("check: out of date")) => return seen,
            Err(_) => panic!("the window printed no check of {what} in time: {seen:#?}"),
        };
        let verdict = line.starts_with("check: PASS") || line.starts_with("check: FAIL");
        if line.starts_with("check: cannot check") {
            panic!("the window could not check {what}: {line}");
        }
        if line.starts_with("check: out of date") {
            end = Instant::now() + Duration::from_secs(15);
        }
        seen.push(line);
        if verdict {
            return seen;
        }
    }
}

fn corpus_of(number: usize) -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("shaders/corpus");
    let prefix = format!("s{number}-");
    let mut files: Vec<PathBuf> = fs::read_dir(&dir)
        .expect("the corpus folder")
        .map(|e| e.expect("a corpus entry").path())
        .filter(|p| {
            let name = p.file_name().unwrap_or_default().to_string_lossy();
            name.starts_with(&prefix) && name.ends_with(".glsl")
        })
        .collect();
    files.sort();
    files
}

fn step_in_window(display: &Display, number: usize) {
    let step = step(number);
    let dir = scratch_dir(&format!("window_check-{}", step.name));
    let exercises = dir.join("exercises");
    let file = exercises.join(format!("{}.glsl", step.name));
    let model = lab_scene::assets::assets_dir().join("models/coarse_sphere.obj");
    let mut window = Command::new(LAB)
        .env("SHADING_LAB_TEST_STEP", number.to_string())
        .env("SHADING_LAB_EXERCISES", &exercises)
        .env("DISPLAY", &display.name)
        .args(["--exercise", "--size", "480x320", "--model"])
        .arg(&model)
        .current_dir(&dir)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the window's process starts");
    let errors = lines_of(window.stderr.take().expect("its stderr"));
    let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        // The shader it starts from (the previous step's) is checked first.
        let first = next_check(&errors, "the starting shader");
        assert!(
            first.last().is_some_and(|l| l.contains("FAIL")),
            "{}: the starting shader fails: {first:#?}",
            step.name
        );
        let mut saves = vec![step.fragment_shader.clone()];
        saves.extend(corpus_of(number));
        for (i, source) in saves.iter().enumerate() {
            // Saved in place, as many editors do.
            fs::write(&file, fs::read(source).expect("the shader to save")).expect("a save");
            let report = dir.join(format!("report-{i}"));
            let lines = next_check(&errors, &source.display().to_string());
            // After the window's check, not beside it: on two cores, two checks at once
            // could make a render exceed its cap in one and not the other.
            let cli = check_on_command_line(number, &file, &report);
            let cli = cli.wait_with_output().expect("--check runs");
            let cli_lines: Vec<String> = (String::from_utf8_lossy(&cli.stdout).lines())
                .map(str::to_string)
                .collect();
            let last = lines.last().map_or("", String::as_str);
            if !(last.starts_with("check: PASS") || last.starts_with("check: FAIL")) {
                // The window's own build failed: the check says it does not compile.
                let cli = cli_lines.join("\n");
                assert!(
                    cli.contains("does not compile"),
                    "{}: {cli}",
                    source.display()
                );
                continue;
            }
            let (window, cli) = (parse(&lines), parse(&cli_lines));
            if window.rows.len() != cli.rows.len() {
                panic!(
                    "{}: the window said {lines:#?}, --check {cli_lines:#?}",
                    source.display()
                );
            }
            assert_same(&window, &cli, source);
            if i == 0 {
                assert!(
                    last.starts_with("check: PASS"),
                    "{}: the step's own answer passes in the window: {lines:#?}",
                    step.name
                );
            }
        }
    }));
    let _ = window.kill();
    let _ = window.wait();
    if let Err(panic) = result {
        std::panic::resume_unwind(panic);
    }
}

#[test]
fn the_window_says_what_the_command_line_says_at_every_step() {
    let Some(display) = Display::xvfb() else {
        return Display::skip_without();
    };
    // A comma-separated list of steps to try alone, while working on one.
    let only = std::env::var("SHADING_LAB_TEST_STEPS").unwrap_or_default();
    let only: Vec<usize> = only.split(',').filter_map(|n| n.parse().ok()).collect();
    for number in (1..=9).filter(|n| only.is_empty() || only.contains(n)) {
        step_in_window(&display, number);
    }
}
