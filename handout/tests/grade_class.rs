//! `handout grade` on a class folder as a teacher's really looks: accented and
//! capitalised names, a file two folders down, backups and copies beside a graded file,
//! a misnamed file, an empty file, a link out of the class to the lab's own answer, a
//! file that does not compile, right and wrong answers. What the teacher sees is
//! checked: every file graded or listed with its reason, the order of the students,
//! the CSV's columns and values, the pass rates, and in headless Chromium the page's
//! width, its row heights and its filter.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::Command;

use tests::scratch_dir;

fn copy(from: &Path, to: &Path) {
    std::fs::create_dir_all(to.parent().unwrap()).unwrap();
    std::fs::copy(from, to)
        .unwrap_or_else(|e| panic!("{} → {}: {e}", from.display(), to.display()));
}

fn write(to: &Path, text: &str) {
    std::fs::create_dir_all(to.parent().unwrap()).unwrap();
    std::fs::write(to, text).unwrap();
}

/// The class, as files are handed in: returns the class folder.
fn messy_class(dir: &Path) -> PathBuf {
    let workspace = handout::workspace_dir();
    let answer = |step: &str| workspace.join(step).join("shaders/fragment.glsl");
    let mistake = |step: &str, name: &str| workspace.join(step).join("mistakes").join(name);
    let class = dir.join("class");
    copy(
        &answer("step05_specular"),
        &class.join("aiko/step05_specular.glsl"),
    );
    copy(
        &mistake("step04_ambient", "ambient-after-diffuse.glsl"),
        &class.join("aiko/step04_ambient.glsl"),
    );
    // A mistake with the editor's backup, a text copy and a copy in other capitals.
    let emile = class.join("Émile");
    let half = mistake("step05_specular", "half-vector-not-normalized.glsl");
    copy(&half, &emile.join("step05_specular.glsl"));
    copy(&half, &emile.join("step05_specular.glsl.bak"));
    copy(&half, &emile.join("step05_specular.txt"));
    copy(
        &answer("step05_specular"),
        &emile.join("Step05_Specular.glsl"),
    );
    copy(
        &answer("step05_specular"),
        &class.join("emma/step5_specular.glsl"),
    );
    write(&class.join("Zoë Martin/step05_specular.glsl"), "");
    copy(
        &workspace.join("tests/shaders/exercise/does_not_compile.glsl"),
        &class.join("bob/step04_ambient.glsl"),
    );
    copy(
        &answer("step05_specular"),
        &class.join("ben/lab4/step05_specular.glsl"),
    );
    copy(
        &answer("step05_specular"),
        &class.join("carla/work/lab4/step5.glsl"),
    );
    std::fs::create_dir_all(class.join("dan")).unwrap();
    std::os::unix::fs::symlink(
        answer("step05_specular"),
        class.join("dan/step05_specular.glsl"),
    )
    .unwrap();
    write(&class.join("dan/notes.txt"), "ask about the half vector\n");
    // Step 5's answer handed in for step 4: wrong, and no known mistake.
    copy(
        &answer("step05_specular"),
        &class.join("Øyvind/step04_ambient.glsl"),
    );
    copy(
        &answer("step04_ambient"),
        &class.join("student10/step04_ambient.glsl"),
    );
    std::fs::create_dir_all(class.join("student2")).unwrap();
    write(&class.join("grades-from-moodle.csv"), "name,grade\naiko,\n");
    class
}

/// The records of a CSV text (RFC 4180: quoted fields may hold commas, quotes and
/// line breaks).
fn parse_csv(text: &str) -> Vec<Vec<String>> {
    let (mut records, mut record, mut field) = (Vec::new(), Vec::new(), String::new());
    let mut chars = text.chars().peekable();
    let mut quoted = false;
    while let Some(c) = chars.next() {
        match (quoted, c) {
            (true, '"') if chars.peek() == Some(&'"') => {
                field.push('"');
                chars.next();
            }
            (true, '"') => quoted = false,
            (true, c) => field.push(c),
            (false, '"') => quoted = true,
            (false, ',') => record.push(std::mem::take(&mut field)),
            (false, '\n') => {
                record.push(std::mem::take(&mut field));
                records.push(std::mem::take(&mut record));
            }
            (false, c) => field.push(c),
        }
    }
    records
}

#[test]
fn a_messy_class_folder_is_graded_and_every_file_accounted_for() {
    let dir = scratch_dir("grade-class");
    let class = messy_class(&dir);
    let out = dir.join("out");
    let stdout = grade(&class, &out);
    let html = std::fs::read_to_string(out.join(handout::grade::GRADE_HTML)).unwrap();
    assert_student_order(&html);
    let records = assert_csv(&out, &class);
    assert_every_file_accounted_for(&html, &class, &records);
    assert_cells(&html);
    assert_pass_rates(&html);
    assert_terminal(&stdout);
    assert_report_wraps(&out);
    in_chromium(&out);
}

/// Runs `handout grade` on `class` into `out`; returns what it printed.
fn grade(class: &Path, out: &Path) -> String {
    let output = Command::new(env!("CARGO_BIN_EXE_handout"))
        .arg("grade")
        .arg(class)
        .args(["--cap", "10", "--out"])
        .arg(out)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&output.stdout);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(output.status.success(), "{stdout}{stderr}");
    stdout.into_owned()
}

/// The grid's rows: each student's name and cells' HTML.
fn student_rows(html: &str) -> Vec<(&str, Vec<&str>)> {
    let grid = &html[html.find("<tbody>").unwrap()..html.find("</tbody>").unwrap()];
    (grid.split("<tr>").skip(1))
        .map(|r| {
            (
                &r[4..r.find("</th>").unwrap()],
                r.split("<td").skip(1).collect(),
            )
        })
        .collect()
}

/// The cells of `name`'s row.
fn row<'a>(html: &'a str, name: &str) -> Vec<&'a str> {
    let rows = student_rows(html);
    let found = rows.into_iter().find(|(n, _)| *n == name);
    found.unwrap_or_else(|| panic!("no row for {name}")).1
}

fn assert_student_order(html: &str) {
    // Students by letter, whatever the case or accent; numbers by value.
    let rows = student_rows(html);
    let names: Vec<&str> = rows.iter().map(|r| r.0).collect();
    assert_eq!(
        names,
        [
            "aiko",
            "ben",
            "bob",
            "carla",
            "dan",
            "Émile",
            "emma",
            "Øyvind",
            "student2",
            "student10",
            "Zoë Martin"
        ]
    );
}

/// The CSV: checked, and returned as records.
fn assert_csv(out: &Path, class: &Path) -> Vec<Vec<String>> {
    // The CSV: its columns, and a line per student and step.
    let csv = std::fs::read_to_string(out.join(handout::grade::GRADE_CSV)).unwrap();
    let records = parse_csv(&csv);
    assert_eq!(
        records[0],
        [
            "student",
            "step",
            "file",
            "result",
            "mistake",
            "hint",
            "compiler message",
            "notes",
            "mean",
            "max",
            "seconds"
        ]
    );
    assert_eq!(records.len(), 1 + 11 * 2, "{csv}");
    assert!(records.iter().all(|r| r.len() == 11), "{csv}");
    let line = |student: &str, step: &str| -> &Vec<String> {
        (records.iter())
            .find(|r| r[0] == student && r[1] == step)
            .unwrap_or_else(|| panic!("no line for {student} {step}: {csv}"))
    };
    let emile = line("Émile", "step05_specular");
    assert_eq!(emile[2], "Émile/step05_specular.glsl");
    assert_eq!(emile[3], "fail");
    assert_eq!(emile[4], "the half vector is not normalized");
    assert_eq!(
        emile[5],
        "see the lab's section 5. Specular lighting, part 1"
    );
    assert!(
        emile[7].contains("Step05_Specular.glsl, step05_specular.glsl.bak, step05_specular.txt"),
        "{emile:?}"
    );
    let oyvind = line("Øyvind", "step04_ambient");
    assert_eq!(oyvind[3], "fail");
    assert_eq!(oyvind[4], "no known mistake");
    assert!(oyvind[5].contains("views differ"), "{oyvind:?}");
    let bob = line("bob", "step04_ambient");
    assert_eq!(bob[3], "does not compile");
    assert!(
        bob[6].starts_with(&format!(
            "{}:35:",
            class.join("bob/step04_ambient.glsl").display()
        )) && bob[6].contains('\n'),
        "the whole compiler message, its lines in one field: {bob:?}"
    );
    let zoe = line("Zoë Martin", "step05_specular");
    assert_eq!(zoe[3], "empty file");
    assert!(zoe[5].contains("empty"), "{zoe:?}");
    assert_eq!(zoe[6], "", "no compiler message for an empty file");
    let ben = line("ben", "step05_specular");
    assert_eq!(
        (ben[2].as_str(), ben[3].as_str()),
        ("ben/lab4/step05_specular.glsl", "pass")
    );
    assert!(ben[7].contains("from the folder lab4/"), "{ben:?}");
    let emma = line("emma", "step05_specular");
    assert_eq!((emma[2].as_str(), emma[3].as_str()), ("", "missing"));
    assert!(
        emma[5].contains("did you mean step5_specular.glsl?"),
        "{emma:?}"
    );
    let dan = line("dan", "step05_specular");
    assert_eq!(dan[3], "pass");
    assert!(
        dan[7].contains("outside the class folder")
            && dan[7].contains("the lab's own answer for step05_specular"),
        "{dan:?}"
    );
    assert_eq!(line("carla", "step05_specular")[3], "missing");
    assert_eq!(line("student10", "step04_ambient")[3], "pass");
    assert_eq!(line("aiko", "step05_specular")[8], "", "no mean for a pass");

    records
}

fn assert_every_file_accounted_for(html: &str, class: &Path, records: &[Vec<String>]) {
    // Every file under the class folder is graded (its path in the CSV) or listed under
    // "Files not graded" with its reason.
    let graded: BTreeSet<String> = records[1..]
        .iter()
        .map(|r| r[2].clone())
        .filter(|f| !f.is_empty())
        .collect();
    let listed = &html[html.find("<h2>Files not graded</h2>").expect("the list")..];
    let reason = |file: &str| -> String {
        let at = listed
            .find(&format!("<code>{file}</code></td><td>"))
            .unwrap_or_else(|| panic!("{file} is neither graded nor listed: {listed}"));
        let rest = &listed[at..];
        let rest = &rest[rest.find("<td>").unwrap() + 4..];
        rest[..rest.find("</td>").unwrap()].to_string()
    };
    for entry in walk(class) {
        let file = entry.strip_prefix(class).unwrap().display().to_string();
        if !graded.contains(&file) {
            assert!(!reason(&file).is_empty(), "{file}");
        }
    }
    assert!(reason("grades-from-moodle.csv").starts_with("not in a student's folder"));
    assert!(reason("Émile/Step05_Specular.glsl")
        .starts_with("another file for step05_specular (a different text)"));
    assert!(reason("Émile/step05_specular.glsl.bak")
        .starts_with("another file for step05_specular (the same text)"));
    assert!(reason("Émile/step05_specular.txt").contains("the same text"));
    assert!(reason("emma/step5_specular.glsl").contains("did you mean it?"));
    assert!(reason("carla/work/lab4/step5.glsl").contains("did you mean it?"));
    assert!(reason("dan/notes.txt").starts_with("no step's name"));
}

fn assert_cells(html: &str) {
    // The cells: where a file came from, a link out said, missing cells compact.
    let carla = row(html, "carla");
    assert!(
        carla[1].contains("missing: did you mean <b>work/lab4/step5.glsl</b>?"),
        "{}",
        carla[1]
    );
    assert!(row(html, "ben")[1].contains("from the folder lab4/"));
    assert!(row(html, "dan")[1].contains("class=\"note warn\""));
    let links = &html[html
        .find("Links out of the class folder")
        .expect("the list")..];
    assert!(
        links.contains("<code>dan/step05_specular.glsl</code>")
            && links.contains("the lab's own answer for step05_specular"),
        "{links}"
    );
    for missing in [&row(html, "emma")[0], &row(html, "student2")[1], &carla[0]] {
        assert!(missing.contains("class=\"missing\""), "{missing}");
        assert!(!missing.contains(" s</span>"), "no time: {missing}");
    }
    assert!(
        row(html, "Zoë Martin")[1].contains("<b>empty file</b>")
            && !row(html, "Zoë Martin")[1].contains("syntax error"),
        "{}",
        row(html, "Zoë Martin")[1]
    );
    assert!(row(html, "Øyvind")[0].contains("no known mistake"));
}

fn assert_pass_rates(html: &str) {
    // Pass rates over the students who handed the step in.
    assert!(
        html.contains(
            "<td data-step=\"step04_ambient\">1 of 4 (25 %)<div class=\"note\">7 missing</div>"
        ),
        "{html}"
    );
    assert!(
        html.contains(
            "<td data-step=\"step05_specular\">3 of 5 (60 %)<div class=\"note\">6 missing</div>"
        ),
        "{html}"
    );
}

fn assert_terminal(stdout: &str) {
    // The terminal says what was skipped, and where a file came from.
    assert!(
        stdout.contains("not graded: Émile/step05_specular.glsl.bak: another file"),
        "{stdout}"
    );
    assert!(
        stdout.contains("ben step05_specular: pass [from ben/lab4/step05_specular.glsl]"),
        "{stdout}"
    );
    assert!(
        stdout.contains("dan step05_specular: pass [a link out of the class folder"),
        "{stdout}"
    );
}

fn assert_report_wraps(out: &Path) {
    // A report wraps its long lines (a compiler's message, a path).
    let report =
        std::fs::read_to_string(out.join("reports/bob-step04_ambient/report.html")).unwrap();
    assert!(report.contains("pre{white-space:pre-wrap;overflow-wrap:anywhere}"));
    assert!(report.contains(":35:"), "{report}");
}

/// Every file and link under `dir`, links not followed.
fn walk(dir: &Path) -> Vec<PathBuf> {
    let mut files = Vec::new();
    for entry in std::fs::read_dir(dir).unwrap() {
        let entry = entry.unwrap();
        if entry.file_type().unwrap().is_dir() {
            files.extend(walk(&entry.path()));
        } else {
            files.push(entry.path());
        }
    }
    files
}

/// The page at 1920 px in headless Chromium: the grid fills the width, no row is tall,
/// and `#failing&step=step05_specular` shows only that column and the students failing
/// it. A page beside it (`grade_probe.html`) reads the page's layout and writes it out.
fn in_chromium(out: &Path) {
    let Some(chromium) = ["chromium", "chromium-browser"]
        .into_iter()
        .find(|c| Command::new(c).arg("--version").output().is_ok())
    else {
        return tests::cannot_run(
            "the grade page in a browser",
            "no chromium or chromium-browser on PATH (apt-get install chromium)",
        );
    };
    let probe = out.join("probe.html");
    std::fs::write(&probe, include_str!("grade_probe.html")).unwrap();
    let output = Command::new(chromium)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--allow-file-access-from-files",
            "--virtual-time-budget=20000",
            "--dump-dom",
        ])
        .arg(format!("file://{}", probe.display()))
        .output()
        .unwrap();
    let dom = String::from_utf8_lossy(&output.stdout);
    let start = dom.find("<pre id=\"result\">").expect("the probe's result") + 17;
    let result = &dom[start..start + dom[start..].find("</pre>").unwrap()];
    let lines: Vec<&str> = result.lines().collect();
    let value = |key: &str| -> &str {
        let line = lines.iter().find(|l| l.starts_with(key));
        line.unwrap_or_else(|| panic!("no {key} in {result}"))[key.len()..].trim()
    };
    let (width, of) = value("all width").split_once(" of ").unwrap();
    let (width, of): (f64, f64) = (width.parse().unwrap(), of.parse().unwrap());
    assert!(width > 0.95 * of, "the grid is {width} px of {of}");
    for line in lines.iter().filter(|l| l.starts_with("all row ")) {
        let height: f64 = line.rsplit(": ").next().unwrap().parse().unwrap();
        assert!(height < 100.0, "a tall row: {line}");
    }
    assert_eq!(
        value("filtered columns"),
        "student|-|5. Specular lighting, part 1|passed"
    );
    let shown: Vec<&str> = (lines.iter())
        .filter(|l| l.starts_with("filtered row ") && !l.ends_with("hidden"))
        .map(|l| l["filtered row ".len()..].rsplit_once(": ").unwrap().0)
        .collect();
    assert_eq!(shown, ["Émile", "Zoë Martin"], "{result}");
    assert_eq!(value("filtered shown"), "2 of 11 students shown");
}
