//! Exercise mode's files, no rendering: each mistake file is its step's shader with its
//! one replacement, starting an exercise copies the previous step and never overwrites,
//! the exercises folder can be chosen, and a check's report never lands in the source tree.

use common::exercise::{self, mistakes};

#[test]
fn each_mistake_file_is_its_steps_shader_with_its_one_replacement() {
    let workspace = mistakes::workspace_of(&tests::step(1))
        .unwrap()
        .to_path_buf();
    let mut count = 0;
    let titles: Vec<&str> = tests::all_steps().iter().map(|s| s.title).collect();
    for folder in mistakes::step_folders(&workspace) {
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
    assert_eq!(count, 25, "mistake files in {}", workspace.display());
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
        exercise::default_report_dir(&exercise),
        dir.join("exercises/step05_specular-check")
    );
    // A step's own shader, checked from inside the workspace (the tests' working
    // directory): the system's temporary folder, not beside the shader.
    let own = tests::step(5).fragment_shader;
    let report = exercise::default_report_dir(&own);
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
