//! The workspace's tools, one binary: `cargo xtask TASK [ARGS]` (an alias in
//! `.cargo/config.toml` for `cargo run --release -p xtask -- TASK [ARGS]`).

mod bench;
mod gen_assets;
mod tradeoffs;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// The workspace's tools: the benchmark, the trade-off report, the bundled assets.
#[derive(Parser)]
#[command(name = "xtask", bin_name = "cargo xtask")]
struct Cli {
    #[command(subcommand)]
    task: Task,
}

#[derive(Subcommand)]
enum Task {
    /// Measure start-up, frames, loads and shader reloads; writes docs/performance.md
    Bench(bench::Arguments),
    /// Measure the lab's speed-for-accuracy choices; writes docs/tradeoffs.md
    Tradeoffs(tradeoffs::Arguments),
    /// Regenerate the bundled assets under common/scene/assets/ (or OUTPUT_DIR)
    GenAssets(gen_assets::Arguments),
}

fn main() -> ExitCode {
    let result = match Cli::parse().task {
        Task::Bench(arguments) => bench::main(arguments),
        Task::Tradeoffs(arguments) => tradeoffs::main(arguments),
        Task::GenAssets(arguments) => gen_assets::main(arguments),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) => {
            eprintln!("error: {error:#}");
            ExitCode::FAILURE
        }
    }
}
