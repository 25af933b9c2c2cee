//! A step as its own binary would run it, chosen by `SHADING_LAB_BENCH_STEP` (1 to 9),
//! watched: the bench's window rows start this (built as the step binaries are, in the
//! release and the dev profile) for the marks a step binary does not print,
//! `SHADING_LAB_MARK_RELOAD` and `SHADING_LAB_MARK_PROBE`
//! (`lab_testkit::watch_from_environment`). The tests' `lab_step` is the same program.

use std::process::ExitCode;

fn main() -> ExitCode {
    let variable = "SHADING_LAB_BENCH_STEP";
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
