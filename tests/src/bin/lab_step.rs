//! Any step as its own binary would run it, chosen by `SHADING_LAB_TEST_STEP` (1 to 9):
//! the window tests start this as the student's program, with the real command line, so
//! that what it starts again (the check's render child) is a step binary too. Unlike a
//! step binary it watches the lab: the test hooks' variables
//! (`lab_testkit::watch_from_environment`) turn on their marks and the widget file.

use std::process::ExitCode;

fn main() -> ExitCode {
    let variable = "SHADING_LAB_TEST_STEP";
    let number = std::env::var(variable).ok().and_then(|v| v.parse().ok());
    match number {
        Some(n @ 1..=9) => {
            lab_testkit::watch_from_environment();
            common::run(all_steps::step(n))
        }
        _ => {
            eprintln!("error: set {variable} to a step's number, 1 to 9");
            ExitCode::from(2)
        }
    }
}
