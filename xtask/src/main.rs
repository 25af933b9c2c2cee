//! The workspace's tools, one binary: `cargo xtask TASK [ARGS]` (an alias in
//! `.cargo/config.toml` for `cargo run --release -p xtask -- TASK [ARGS]`).

mod bench;
mod gen_assets;
mod tradeoffs;

use std::process::ExitCode;

const USAGE: &str = "usage: cargo xtask TASK [ARGS]

tasks:
  bench        measure start-up, frames, loads and shader reloads; writes docs/performance.md
               (flags: see xtask/src/bench/mod.rs, e.g. --only frame,reload --no-write)
  tradeoffs    measure the lab's speed-for-accuracy choices; writes docs/tradeoffs.md
               (--frames N, --output PATH, --no-write)
  gen-assets   regenerate the bundled assets under common/assets/ (or [OUTPUT_DIR])";

fn main() -> ExitCode {
    let mut args = std::env::args().skip(1);
    let task = args.next();
    let args: Vec<String> = args.collect();
    let result = match task.as_deref() {
        Some("bench") => bench::main(args),
        Some("tradeoffs") => tradeoffs::main(args),
        Some("gen-assets") => gen_assets::main(args),
        Some("help" | "--help" | "-h") => {
            println!("{USAGE}");
            return ExitCode::SUCCESS;
        }
        Some(other) => {
            eprintln!("error: no task named {other:?}\n\n{USAGE}");
            return ExitCode::FAILURE;
        }
        None => {
            eprintln!("{USAGE}");
            return ExitCode::FAILURE;
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) => {
            eprintln!("error: {error:#}");
            ExitCode::FAILURE
        }
    }
}
