//! The tools moved from here to the xtask crate. The old commands
//! (`cargo run --release -p tests --bin bench`, …) say so and run the new one.

use std::process::{Command, ExitCode};

pub fn forward(task: &str) -> ExitCode {
    eprintln!("note: this tool moved to the xtask crate; running `cargo xtask {task}`");
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let status = Command::new(cargo)
        .args(["xtask", task])
        .args(std::env::args_os().skip(1))
        .current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
        .status();
    match status {
        Ok(status) if status.success() => ExitCode::SUCCESS,
        Ok(_) => ExitCode::FAILURE,
        Err(error) => {
            eprintln!("error: cannot run cargo: {error}");
            ExitCode::FAILURE
        }
    }
}
