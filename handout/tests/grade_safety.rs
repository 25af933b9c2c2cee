//! `handout grade` when things go wrong around it: Ctrl-C or SIGTERM during a regrade
//! leaves the last complete grade and no temporary files; a link at `grade.csv` (or at
//! `reports/`) is replaced, and what it pointed to is left alone; a write that fails (a
//! full quota, `ulimit -f`) is the grader's error, not a student's "no picture"; a full
//! stdout is an error, not a panic; `--cap 0` is refused, naming `--cap`.

use std::collections::BTreeMap;
use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use tests::scratch_dir;

const HANDOUT: &str = env!("CARGO_BIN_EXE_handout");

fn copy(from: &Path, to: &Path) {
    std::fs::create_dir_all(to.parent().unwrap()).unwrap();
    std::fs::copy(from, to)
        .unwrap_or_else(|e| panic!("{} → {}: {e}", from.display(), to.display()));
}

/// A class of `students` whose step 4 files are the step's own shader.
fn class(dir: &Path, students: &[&str]) -> PathBuf {
    let answer = handout::workspace_dir().join("step04_ambient/shaders/fragment.glsl");
    let class = dir.join("class");
    for student in students {
        copy(&answer, &class.join(student).join("step04_ambient.glsl"));
    }
    class
}

fn grade(class: &Path, out: &Path, tmp: &Path) -> Command {
    std::fs::create_dir_all(tmp).unwrap();
    let mut command = Command::new(HANDOUT);
    command
        .arg("grade")
        .arg(class)
        .args(["--cap", "10", "--out"])
        .arg(out)
        .env("TMPDIR", tmp);
    command
}

/// Every file under `dir` (links as their target's path), with its bytes.
fn snapshot(dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    let mut files = BTreeMap::new();
    let mut folders = vec![dir.to_path_buf()];
    while let Some(folder) = folders.pop() {
        for entry in std::fs::read_dir(&folder).unwrap() {
            let entry = entry.unwrap();
            let kind = entry.file_type().unwrap();
            let relative = entry.path().strip_prefix(dir).unwrap().to_path_buf();
            if kind.is_dir() {
                folders.push(entry.path());
            } else if kind.is_symlink() {
                let target = std::fs::read_link(entry.path()).unwrap();
                files.insert(relative, target.into_os_string().into_encoded_bytes());
            } else {
                files.insert(relative, std::fs::read(entry.path()).unwrap());
            }
        }
    }
    files
}

fn left_in(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect()
}

#[test]
fn a_signal_during_a_regrade_keeps_the_last_grade_and_no_temporary_files() {
    let dir = scratch_dir("grade-signal");
    let students = ["alice", "bob", "carol", "dave", "erin", "frank"];
    let class = class(&dir, &students);
    let (out, tmp) = (dir.join("out"), dir.join("tmp"));
    let first = grade(&class, &out, &tmp).output().unwrap();
    assert!(
        first.status.success(),
        "{}",
        String::from_utf8_lossy(&first.stderr)
    );
    let before = snapshot(&out);
    assert!(before.contains_key(Path::new("grade.csv")));
    assert!(String::from_utf8_lossy(&before[Path::new("grade.csv")])
        .contains("alice,step04_ambient,alice/step04_ambient.glsl,pass"),);
    // Every student now hands in a mistake: a regrade that finished would say fail.
    let mistake =
        handout::workspace_dir().join("step04_ambient/mistakes/ambient-after-diffuse.glsl");
    for student in students {
        copy(&mistake, &class.join(student).join("step04_ambient.glsl"));
    }
    for signal in ["-INT", "-TERM"] {
        let mut child = grade(&class, &out, &tmp)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        // After the first student's line, the next student's render is under way.
        let mut lines = BufReader::new(child.stdout.take().unwrap()).lines();
        let line = lines.next().expect("a progress line").unwrap();
        assert!(line.starts_with("alice step04_ambient: fail"), "{line}");
        let killed = Command::new("kill")
            .arg(signal)
            .arg(child.id().to_string())
            .status()
            .unwrap();
        assert!(killed.success());
        let rest: Vec<String> = lines.map_while(Result::ok).collect();
        let output = child.wait_with_output().unwrap();
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(!output.status.success(), "{signal}: {rest:?}");
        assert!(stderr.contains("interrupted"), "{signal}: {stderr}");
        assert!(
            stderr.contains("still holds the last complete grade"),
            "{stderr}"
        );
        assert!(
            rest.len() < students.len() - 1,
            "{signal} stopped the grade: {rest:?}"
        );
        // Nothing left in the temporary folder, nor half a grade in the output.
        assert_eq!(left_in(&tmp), Vec::<String>::new(), "{signal}");
        assert!(snapshot(&out) == before, "{signal}: the old grade changed");
    }
}

#[test]
fn links_in_the_output_folder_are_replaced_and_what_they_name_left_alone() {
    let dir = scratch_dir("grade-links");
    let class = class(&dir, &["alice"]);
    let out = dir.join("out");
    std::fs::create_dir_all(&out).unwrap();
    let outside = dir.join("outside");
    std::fs::create_dir_all(outside.join("reports")).unwrap();
    std::fs::write(outside.join("grades.csv"), "the school's own gradebook\n").unwrap();
    std::fs::write(outside.join("index.html"), "<p>someone's page</p>\n").unwrap();
    std::fs::write(outside.join("reports/keep.txt"), "keep\n").unwrap();
    let link = |target: &str, at: &str| {
        std::os::unix::fs::symlink(outside.join(target), out.join(at)).unwrap()
    };
    link("grades.csv", "grade.csv");
    link("index.html", "grade.html");
    link("reports", "reports");
    let before = snapshot(&outside);
    let output = grade(&class, &out, &dir.join("tmp")).output().unwrap();
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    assert!(snapshot(&outside) == before, "a file outside was written");
    for name in ["grade.csv", "grade.html", "reports"] {
        let kind = std::fs::symlink_metadata(out.join(name))
            .unwrap()
            .file_type();
        assert!(!kind.is_symlink(), "{name} is still a link");
    }
    let csv = std::fs::read_to_string(out.join("grade.csv")).unwrap();
    assert!(
        csv.contains("alice,step04_ambient,alice/step04_ambient.glsl,pass"),
        "{csv}"
    );
    assert!(out
        .join("reports/alice-step04_ambient/report.html")
        .is_file());

    // A full stdout: an error naming it, not a panic; the grade above stays.
    let full = std::fs::File::create("/dev/full").unwrap();
    let before = snapshot(&out);
    let output = grade(&class, &out, &dir.join("tmp"))
        .stdout(full)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("cannot write the grade's progress to standard output"),
        "{stderr}"
    );
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(snapshot(&out) == before, "the grade changed");
}

#[test]
fn a_write_that_fails_is_the_graders_error_and_a_zero_cap_is_refused() {
    let dir = scratch_dir("grade-quota");
    let class = class(&dir, &["alice", "bob"]);
    let (out, tmp) = (dir.join("out"), dir.join("tmp"));
    std::fs::create_dir_all(&tmp).unwrap();
    // A quota of 20 KiB a file: the renders' frames cannot be written.
    let output = Command::new("sh")
        .arg("-c")
        .arg("ulimit -f 20 && exec \"$@\"")
        .arg("sh")
        .arg(HANDOUT)
        .arg("grade")
        .arg(&class)
        .args(["--cap", "10", "--out"])
        .arg(&out)
        .env("TMPDIR", &tmp)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&output.stdout);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{stdout}{stderr}");
    assert!(
        stderr.contains("cannot grade alice/step04_ambient.glsl")
            && stderr.contains("on the grader's side, not the student's")
            && stderr.contains("File too large"),
        "{stderr}"
    );
    assert!(
        stderr.contains(&tmp.display().to_string()),
        "the file that could not be written is named: {stderr}"
    );
    assert!(!stdout.contains("no picture"), "{stdout}");
    assert!(!out.join("grade.csv").exists() && !out.join("grade.html").exists());
    let left: Vec<String> = left_in(&out);
    assert_eq!(left, Vec::<String>::new(), "{left:?}");
    assert_eq!(left_in(&tmp), Vec::<String>::new());

    let output = Command::new(HANDOUT)
        .arg("grade")
        .arg(&class)
        .args(["--cap", "0"])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("--cap"), "{stderr}");
}
