//! A student's step binary as `cargo build --workspace` builds it carries none of the
//! tests' and tools' hooks (their variables are read by `lab_testkit`, which only
//! `lab_step` and the bench's `bench_step` link), and keeps the two marks that
//! measurements outside the project rely on.
//!
//! `cargo test` does not build a step's binary (a step has no integration test), so
//! this reads the one `cargo build --workspace` left beside this test's folder; .ci/run
//! builds it first. Where it is missing or older than the sources it is built from, the
//! test cannot tell: under CI that fails, elsewhere it is skipped, said on stderr.

use std::path::{Path, PathBuf};
use std::time::SystemTime;

use tests::cannot_run;

/// The hooks' variables, which no step binary may read.
const HOOKS: [&str; 4] = [
    "SHADING_LAB_MARK_PROBE",
    "SHADING_LAB_MARK_RELOAD",
    "SHADING_LAB_MARK_TRADE",
    "SHADING_LAB_DUMP_WIDGETS",
];

/// The marks a step binary keeps (docs/performance.md).
const MARKS: [&str; 2] = ["SHADING_LAB_MARK_FIRST_FRAME", "SHADING_LAB_MARK_FRAMES"];

/// The crates (folders from the workspace's root) that step 1's binary is built from.
const SOURCES: [&str; 9] = [
    "step01_basic",
    "common",
    "common/scene",
    "common/render",
    "common/check",
    "common/window",
    "kernels",
    "reference",
    "Cargo.lock",
];

#[test]
fn a_step_binary_has_no_test_hooks_and_keeps_the_frame_marks() {
    let test = "a_step_binary_has_no_test_hooks_and_keeps_the_frame_marks";
    let binary = step_binary("step01_basic");
    let built = std::fs::metadata(&binary).and_then(|m| m.modified()).ok();
    let Some(built) = built else {
        let why = format!(
            "{} is not built; `cargo build --workspace` builds it",
            binary.display()
        );
        return cannot_run(test, &why);
    };
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap();
    if let Some(newer) = SOURCES
        .iter()
        .find_map(|s| newer_than(&root.join(s), built))
    {
        let why = format!(
            "{} is older than {}; `cargo build --workspace` builds it again",
            binary.display(),
            newer.display()
        );
        return cannot_run(test, &why);
    }
    let bytes = std::fs::read(&binary).unwrap();
    let holds = |name: &&str| memchr::memmem::find(&bytes, name.as_bytes()).is_some();
    let hooks: Vec<&str> = HOOKS.into_iter().filter(holds).collect();
    let marks: Vec<&str> = MARKS.into_iter().filter(holds).collect();
    assert_eq!(
        (hooks, marks),
        (vec![], MARKS.to_vec()),
        "{}: (the test hooks in it, the frame marks in it)",
        binary.display()
    );
}

/// A step's binary as `cargo build` leaves it: beside the `deps` folder this test's
/// executable is in (`target/debug/deps/no_test_hooks-…`), whatever the target folder.
fn step_binary(name: &str) -> PathBuf {
    let exe = std::env::current_exe().unwrap();
    let profile = exe.parent().and_then(Path::parent).unwrap();
    profile.join(format!("{name}{}", std::env::consts::EXE_SUFFIX))
}

/// A file at or under `path` (a crate's `src` and `Cargo.toml`, or a file itself)
/// changed after `built`, if any.
fn newer_than(path: &Path, built: SystemTime) -> Option<PathBuf> {
    let metadata = std::fs::metadata(path).ok()?;
    if metadata.is_file() {
        return (metadata.modified().ok()? > built).then(|| path.to_path_buf());
    }
    let crate_files = [path.join("Cargo.toml"), path.join("src")];
    (crate_files.iter()).find_map(|p| match p.is_dir() {
        true => changed_under(p, built),
        false => newer_than(p, built),
    })
}

fn changed_under(folder: &Path, built: SystemTime) -> Option<PathBuf> {
    let entries = std::fs::read_dir(folder).ok()?;
    entries.flatten().find_map(|entry| {
        let path = entry.path();
        let metadata = entry.metadata().ok()?;
        match metadata.is_dir() {
            true => changed_under(&path, built),
            false => (metadata.modified().ok()? > built).then_some(path),
        }
    })
}
