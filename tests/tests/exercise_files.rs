//! Exercise mode's files, no rendering: each mistake file is its step's shader with its
//! one replacement, starting an exercise copies the previous step and never overwrites,
//! the exercises folder can be chosen, and a check's report never lands in the source tree.

use lab_check::exercise;
use lab_check::exercise::mistakes;

#[test]
fn each_mistake_file_is_its_steps_shader_with_its_one_replacement() {
    let mut count = 0;
    let titles: Vec<&str> = tests::all_steps().iter().map(|s| s.title).collect();
    for step in tests::all_steps() {
        let folder = step.folder().to_path_buf();
        let shader = std::fs::read_to_string(folder.join("shaders/fragment.glsl")).unwrap();
        for mistake in mistakes::own(&folder).unwrap() {
            let file = std::fs::read_to_string(&mistake.path).unwrap();
            let made = mistake.apply(&shader);
            assert_eq!(
                made.as_deref(),
                Some(mistakes::without_header(&file).as_str()),
                "{}: not {}'s shader with `{}` replaced by `{}`",
                mistake.path.display(),
                folder.display(),
                mistake.replace,
                mistake.with
            );
            assert!(
                titles
                    .iter()
                    .any(|t| t.eq_ignore_ascii_case(&mistake.section)),
                "{}: section `{}` is not one of the lab's ({titles:?})",
                mistake.path.display(),
                mistake.section
            );
            count += 1;
        }
    }
    // The ones the lab text warns about, and others students make.
    assert_eq!(count, 25, "mistake files in the nine steps");
    assert_eq!(mistakes::up_to(&tests::step(9)).unwrap().len(), 25);
}

#[test]
fn starting_an_exercise_copies_the_previous_step_and_never_overwrites() {
    let dir = tests::scratch_dir("exercise-start");
    let path = dir.join("exercises/step05_specular.glsl");
    exercise::start_at(&tests::step(5), &path).unwrap();
    let previous = std::fs::read_to_string(tests::step(4).fragment_shader).unwrap();
    assert_eq!(std::fs::read_to_string(&path).unwrap(), previous);
    std::fs::write(&path, "// my work").unwrap();
    exercise::start_at(&tests::step(5), &path).unwrap();
    assert_eq!(std::fs::read_to_string(&path).unwrap(), "// my work");
    let first = dir.join("exercises/step01_basic.glsl");
    exercise::start_at(&tests::step(1), &first).unwrap();
    let template = std::fs::read_to_string(exercise::template_path()).unwrap();
    assert_eq!(std::fs::read_to_string(&first).unwrap(), template);
    let names: Vec<_> = std::fs::read_dir(dir.join("exercises"))
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names.len(), 2, "no temporary files left: {names:?}");
}

#[test]
fn a_checks_report_never_lands_in_the_source_tree() {
    // Beside a file in an exercises folder.
    let dir = tests::scratch_dir("report-place");
    let exercise = dir.join("exercises/step05_specular.glsl");
    assert_eq!(
        exercise::default_report_dir(&tests::step(5), &exercise),
        dir.join("exercises/step05_specular-check")
    );
    // A step's own shader, checked from inside the workspace (the tests' working
    // directory): the system's temporary folder, not beside the shader.
    let own = tests::step(5).fragment_shader;
    let report = exercise::default_report_dir(&tests::step(5), &own);
    assert!(
        report.starts_with(std::env::temp_dir()),
        "{}",
        report.display()
    );
    assert!(
        !report.starts_with(own.parent().unwrap()),
        "{}",
        report.display()
    );
}

#[test]
fn the_exercises_folder_can_be_chosen() {
    let step = tests::step(3);
    let default = exercise::exercise_path(&step);
    assert!(
        default.ends_with("exercises/step03_lambert.glsl"),
        "{}",
        default.display()
    );
    let chosen = tests::scratch_dir("chosen-exercises");
    std::env::set_var(exercise::EXERCISES_VARIABLE, &chosen);
    let path = exercise::exercise_path(&step);
    std::env::remove_var(exercise::EXERCISES_VARIABLE);
    assert_eq!(path, chosen.join("step03_lambert.glsl"));
}

/// The check's render child runs under a memory cap, and a child that dies of a signal
/// (as a compiler out of memory does) is said to have run out of memory or crashed.
#[cfg(unix)]
#[test]
fn the_render_child_has_a_memory_cap_and_a_signal_is_explained() {
    use lab_check::exercise::child::{self, Failure, MEMORY_CAP_BYTES};
    use std::path::Path;
    use std::process::Command;
    use std::time::Duration;

    let dir = tests::scratch_dir("child_memory_cap");
    let shader = dir.join("any.glsl");
    std::fs::write(&shader, "void main() {}\n").unwrap();
    let shell = |script: &'static str| {
        move |_: &Path, _: &Path| {
            let mut command = Command::new("sh");
            command.args(["-c", script]);
            command
        }
    };
    let limit = shell("echo \"data limit: $(ulimit -d)\" >&2; exit 1");
    match child::render(&limit, &shader, &[], Duration::from_secs(20)) {
        Err(Failure::Crashed(said)) => {
            let kib = MEMORY_CAP_BYTES / 1024;
            assert!(said.contains(&format!("data limit: {kib}")), "{said}");
        }
        _ => panic!("the shell child did not fail as it was told to"),
    }
    let killed = shell("kill -SEGV $$");
    match child::render(&killed, &shader, &[], Duration::from_secs(20)) {
        Err(failure @ Failure::Crashed(_)) => {
            let message = failure.to_string();
            assert!(
                message.contains("ran out of its 3 GiB of memory"),
                "{message}"
            );
        }
        _ => panic!("a child killed by SIGSEGV was not reported as crashed"),
    }
}
