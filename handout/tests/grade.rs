//! `handout grade DIR`: a class with a passing file, a mistake, a file that does not
//! compile, a missing file, a near name and a runaway shader gets one cell each (the
//! runaway one "too slow" rather than a hang), totals, reports and `grade.csv`; odd
//! folder names get their own files; the page renders in headless Chromium.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

use tests::scratch_dir;

fn copy(from: &Path, to: &Path) {
    std::fs::create_dir_all(to.parent().unwrap()).unwrap();
    std::fs::copy(from, to)
        .unwrap_or_else(|e| panic!("{} → {}: {e}", from.display(), to.display()));
}

#[test]
fn grading_a_class_names_each_files_outcome_in_its_cell() {
    let dir = scratch_dir("grade");
    let class = class_of_four(&dir);
    let out = dir.join("out");
    let stdout = grade(&class, &out);
    let html = std::fs::read_to_string(out.join(handout::grade::GRADE_HTML)).unwrap();
    let compile_line = format!("{}:35:", class.join("bob/step04_ambient.glsl").display());
    let rows = student_rows(&html);
    assert_cells(&rows, &compile_line);
    assert_totals(&html, &rows[0]);
    assert_not_graded(&html, &stdout);
    assert_reports(&out, &rows[1]);
    assert_gradebook(&out, &compile_line);
    assert_thumbnails(&out, &html);
}

/// Alice passes step 5 and makes a mistake at step 4; Bob's step 4 does not compile and
/// his step 5 has a mistake; Carol's step 5 runs away and her step 4 is missing; Dave
/// hands in a near name and a file that is no shader.
fn class_of_four(dir: &Path) -> PathBuf {
    let workspace = handout::workspace_dir();
    let fixtures = workspace.join("tests/shaders/exercise");
    let class = dir.join("class");
    copy(
        &workspace.join("step05_specular/shaders/fragment.glsl"),
        &class.join("alice/step05_specular.glsl"),
    );
    copy(
        &workspace.join("step04_ambient/mistakes/ambient-after-diffuse.glsl"),
        &class.join("alice/step04_ambient.glsl"),
    );
    copy(
        &workspace.join("step05_specular/mistakes/half-vector-not-normalized.glsl"),
        &class.join("bob/step05_specular.glsl"),
    );
    copy(
        &fixtures.join("does_not_compile.glsl"),
        &class.join("bob/step04_ambient.glsl"),
    );
    copy(
        &fixtures.join("runaway.glsl"),
        &class.join("carol/step05_specular.glsl"),
    );
    // A near name, and a file that is not a shader at all.
    copy(
        &workspace.join("step05_specular/shaders/fragment.glsl"),
        &class.join("dave/step5.glsl"),
    );
    std::fs::write(class.join("dave/README.txt"), "my notes").unwrap();
    class
}

/// Runs `handout grade` on `class` into `out`; returns what it printed.
fn grade(class: &Path, out: &Path) -> String {
    let started = Instant::now();
    let output = Command::new(env!("CARGO_BIN_EXE_handout"))
        .arg("grade")
        .arg(class)
        .args(["--cap", "3", "--out"])
        .arg(out)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(
        output.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&output.stderr)
    );
    assert!(
        started.elapsed() < Duration::from_secs(120),
        "took {:?}",
        started.elapsed()
    );
    stdout.into_owned()
}

/// The grid's rows, a student each, as their cells' HTML.
fn student_rows(html: &str) -> Vec<Vec<String>> {
    let grid = &html[..html.find("</tbody>").unwrap()];
    let rows: Vec<Vec<String>> = (grid.split("<tr>").skip(2))
        .map(|row| row.split("<td").skip(1).map(str::to_string).collect())
        .collect();
    assert_eq!(rows.len(), 4, "{html}");
    rows
}

/// Each student's cells, columns step 4 and step 5 (the steps some student has a file
/// for).
fn assert_cells(rows: &[Vec<String>], compile_line: &str) {
    let [alice, bob, carol, dave] = rows else {
        panic!("four students, not {}", rows.len());
    };
    assert!(
        alice[0].contains("looks like the ambient light is added after the diffuse reflectance"),
        "{}",
        alice[0]
    );
    assert!(alice[0].contains("4. Ambient light"), "{}", alice[0]);
    assert!(
        alice[1].contains("<b>pass</b>") && alice[1].contains("alice/step05_specular.glsl"),
        "{}",
        alice[1]
    );
    assert!(
        bob[0].contains("does not compile") && bob[0].contains(compile_line),
        "{}",
        bob[0]
    );
    assert!(
        bob[1].contains("looks like the half vector is not normalized"),
        "{}",
        bob[1]
    );
    assert!(
        carol[0].contains("class=\"missing\"") && carol[0].contains("carol/step04_ambient.glsl"),
        "{}",
        carol[0]
    );
    assert!(
        carol[1].contains("too slow") && carol[1].contains("carol/step05_specular.glsl"),
        "{}",
        carol[1]
    );
    assert!(
        dave[1].contains("class=\"missing\"") && dave[1].contains("did you mean <b>step5.glsl</b>"),
        "{}",
        dave[1]
    );
}

/// Totals per student and per step, and the mistakes by how many made them.
fn assert_totals(html: &str, alice: &[String]) {
    assert!(alice[2].contains("1 of 2"), "{}", alice[2]);
    // Pass rates over the students who handed the step in.
    assert!(
        html.contains(
            "<td data-step=\"step04_ambient\">0 of 2 (0 %)<div class=\"note\">2 missing</div></td>"
        ),
        "{html}"
    );
    assert!(
        html.contains("<td data-step=\"step05_specular\">1 of 3 (33 %)<div class=\"note\">1 missing</div></td>"),
        "{html}"
    );
    assert!(
        html.contains("Mistakes by how many students made them"),
        "{html}"
    );
}

fn assert_not_graded(html: &str, stdout: &str) {
    // A file no step names is said, on the page and in the terminal, not skipped; so is
    // a near name, beside its cell's "did you mean".
    let not_graded = &html[html.find("Files not graded").expect("the list")..];
    assert!(
        not_graded.contains("<code>dave/README.txt</code></td><td>no step's name, even nearly"),
        "{not_graded}"
    );
    assert!(
        not_graded.contains("<code>dave/step5.glsl</code></td><td>its name is not step05_specular.glsl: did you mean it?"),
        "{not_graded}"
    );
    assert!(
        stdout.contains("not graded: dave/README.txt: no step's name"),
        "{stdout}"
    );
}

fn assert_reports(out: &Path, bob: &[String]) {
    // Each cell that was checked links to its report, which shows its heat maps.
    let report = out.join("reports/bob-step05_specular/report.html");
    let report_html = std::fs::read_to_string(&report).unwrap();
    assert!(report_html.contains("00-default-heat.png"), "{report_html}");
    assert!(out
        .join("reports/bob-step05_specular/00-default-heat.png")
        .is_file());
    assert!(
        bob[1].contains("reports/bob-step05_specular/report.html"),
        "{}",
        bob[1]
    );
}

fn assert_gradebook(out: &Path, compile_line: &str) {
    // The gradebook: a header and a line per student and step.
    let csv = std::fs::read_to_string(out.join(handout::grade::GRADE_CSV)).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(
        lines[0],
        "student,step,file,result,mistake,hint,compiler message,notes,mean,max,seconds"
    );
    assert!(
        lines.iter().any(|l| l.starts_with(
            "bob,step05_specular,bob/step05_specular.glsl,fail,the half vector is not normalized,"
        )),
        "{csv}"
    );
    assert!(
        lines
            .iter()
            .any(|l| l.starts_with("carol,step05_specular,carol/step05_specular.glsl,too slow,")),
        "{csv}"
    );
    // The compiler's message is one quoted field, over the lines it takes.
    assert!(
        csv.contains(&format!(
            "bob,step04_ambient,bob/step04_ambient.glsl,does not compile,,\
             fix the first error the compiler names (file:line),\"{compile_line}"
        )),
        "{csv}"
    );
}

/// The files in `out/thumbnails`, sorted.
fn thumbnail_names(out: &Path) -> Vec<String> {
    let mut thumbnails: Vec<String> = std::fs::read_dir(out.join("thumbnails"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    thumbnails.sort();
    thumbnails
}

fn assert_thumbnails(out: &Path, html: &str) {
    // A thumbnail for each file that rendered, and no temporary files.
    let thumbnails = thumbnail_names(out);
    assert_eq!(
        thumbnails,
        [
            "alice-step04_ambient.png",
            "alice-step05_specular.png",
            "bob-step05_specular.png"
        ]
    );
    for thumbnail in &thumbnails {
        assert!(
            html.contains(&format!("thumbnails/{thumbnail}")),
            "{thumbnail}"
        );
    }
}

/// Student folders whose names are not UTF-8 or not URL-safe get distinct thumbnails
/// and links that work, and the page renders in a real browser at 1400 px.
#[test]
fn odd_student_names_get_their_own_files_and_the_page_shows_in_chromium() {
    use std::os::unix::ffi::OsStrExt;
    let dir = scratch_dir("grade-names");
    let workspace = handout::workspace_dir();
    let class = dir.join("class");
    let own = workspace.join("step04_ambient/shaders/fragment.glsl");
    let names: [&[u8]; 3] = [b"caf\xe9", b"caf\xe8", b"a#b?c%d"];
    for name in names {
        let folder = class.join(std::ffi::OsStr::from_bytes(name));
        copy(&own, &folder.join("step04_ambient.glsl"));
    }
    let out = dir.join("out");
    // TMPDIR naming a file: the frames go to another temporary folder.
    let not_a_folder = dir.join("tmpdir-is-a-file");
    std::fs::write(&not_a_folder, "").unwrap();
    let output = Command::new(env!("CARGO_BIN_EXE_handout"))
        .arg("grade")
        .arg(&class)
        .args(["--cap", "10", "--out"])
        .arg(&out)
        .env("TMPDIR", &not_a_folder)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    assert_eq!(stdout.matches(": pass (").count(), 3, "{stdout}");
    let thumbnails = thumbnail_names(&out);
    assert_eq!(
        thumbnails,
        [
            "a~23b~3Fc~25d-step04_ambient.png",
            "caf~E8-step04_ambient.png",
            "caf~E9-step04_ambient.png"
        ]
    );
    let html = std::fs::read_to_string(out.join(handout::grade::GRADE_HTML)).unwrap();
    // `~` is URL-safe, so each src is the file's own name.
    for thumbnail in &thumbnails {
        assert!(
            html.contains(&format!("src=\"thumbnails/{thumbnail}\"")),
            "{thumbnail}"
        );
    }
    // In headless Chromium at 1400 px: the page renders, with the passing cells' green.
    assert_shows_in_chromium(
        &out.join(handout::grade::GRADE_HTML),
        &out.join("grade-1400.png"),
    );
}

/// `page` in headless Chromium at 1400 px, screenshot to `shot`, shows the passing
/// cells' green.
fn assert_shows_in_chromium(page: &Path, shot: &Path) {
    let Some(chromium) = ["chromium", "chromium-browser"]
        .into_iter()
        .find(|c| Command::new(c).arg("--version").output().is_ok())
    else {
        return tests::cannot_run(
            "the grade page in a browser",
            "no chromium or chromium-browser on PATH (apt-get install chromium)",
        );
    };
    let status = Command::new(chromium)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--hide-scrollbars",
        ])
        .arg("--window-size=1400,900")
        .arg(format!("--screenshot={}", shot.display()))
        .arg(format!("file://{}", page.display()))
        .output()
        .unwrap();
    assert!(
        shot.is_file(),
        "{}",
        String::from_utf8_lossy(&status.stderr)
    );
    let image = image::open(shot).unwrap().to_rgb8();
    assert_eq!(image.width(), 1400);
    let green = image.pixels().filter(|p| p.0 == [0xcc, 0xff, 0xcc]).count();
    assert!(green > 1000, "{green} pixels of the pass colour");
}
