//! The shared code of the Shading Lab: what the original lab kept in `lab_utils` and
//! `magic`. A step crate names its fragment shader and its section's setup in a
//! [`Step`] and calls [`run`]; tests and tools use [`Lab`] and [`headless`] directly.

pub mod cli;
pub mod figures;
pub mod files;
pub mod headless;
pub mod lab;
pub mod light_sphere;
pub mod model;
pub mod obj;
pub mod reload;
pub mod settings;
pub mod settings_file;
pub mod shader;
pub mod step;
pub mod texture;
pub mod ui;
pub mod window;

pub use cli::Options;
pub use lab::Lab;
pub use step::{Frame, Step};
pub use {glam, glow};

use clap::Parser;
use std::process::ExitCode;

/// A step binary's `main`: parses the command line, then opens a window or, with
/// `--screenshot`, renders one frame headless.
pub fn run(step: Step) -> ExitCode {
    let options = Options::parse();
    let result = if options.list_figures {
        figures::describe(&step).map(|text| print!("{text}"))
    } else if options.screenshot.is_some() || options.stats {
        headless::run(step, &options)
    } else {
        window::run(step, options)
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) => {
            eprintln!("error: {error:#}");
            ExitCode::FAILURE
        }
    }
}
