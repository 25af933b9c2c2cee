//! `handout grade DIR`: a class with a passing file, a mistake, a file that does not
//! compile, a missing file and a runaway shader gets one cell each, and the runaway
//! one is a timeout rather than a hang.

use std::path::Path;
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
    let out = dir.join("out");
    let started = Instant::now();
    let output = Command::new(env!("CARGO_BIN_EXE_handout"))
        .arg("grade")
        .arg(&class)
        .args(["--cap", "3", "--out"])
        .arg(&out)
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
    let html = std::fs::read_to_string(out.join(handout::grade::GRADE_HTML)).unwrap();
    let rows: Vec<&str> = html.split("<tr>").skip(2).collect();
    assert_eq!(rows.len(), 3, "{html}");
    let cells =
        |row: &str| -> Vec<String> { row.split("<td").skip(1).map(str::to_string).collect() };
    let (alice, bob, carol) = (cells(rows[0]), cells(rows[1]), cells(rows[2]));
    // Columns: step 4, step 5 (the steps some student has a file for).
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
    let compile_line = format!("{}:35:", class.join("bob/step04_ambient.glsl").display());
    assert!(
        bob[0].contains("does not compile") && bob[0].contains(&compile_line),
        "{}",
        bob[0]
    );
    assert!(
        bob[1].contains("looks like the half vector is not normalized"),
        "{}",
        bob[1]
    );
    assert!(
        carol[0].contains("missing") && carol[0].contains("carol/step04_ambient.glsl"),
        "{}",
        carol[0]
    );
    assert!(
        carol[1].contains("timeout") && carol[1].contains("carol/step05_specular.glsl"),
        "{}",
        carol[1]
    );
    // A thumbnail for each file that rendered, and no temporary files.
    let mut thumbnails: Vec<String> = std::fs::read_dir(out.join("thumbnails"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    thumbnails.sort();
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
