//! The shared code of the Shading Lab: what the original lab kept in `lab_utils` and
//! `magic`. A step crate names its fragment shader and its section's setup in a
//! [`Step`] and calls [`run`]; tests and tools use [`Lab`] and [`headless`] directly.

// What a step uses: its description and the frame it sets uniforms on.
pub mod step;
pub use step::{Frame, Step};
pub use {glam, glow};

// The lab itself: the scene, its settings, and what it is loaded from.
pub mod cli;
pub mod figures;
pub mod files;
pub mod lab;
pub mod light_sphere;
pub mod model;
pub mod obj;
pub mod reload;
pub mod settings;
pub mod settings_file;
pub mod shader;
pub mod texture;
pub use cli::Options;
pub use lab::Lab;

// Where it is drawn: a window with the panel, or headless into an image.
pub mod headless;
mod ui;
mod window;

/// Not the lab: hooks for the workspace's tests and tools.
pub mod tools;

use clap::Parser;
use std::process::ExitCode;

/// A step binary's `main`: parses the command line, then runs the step.
pub fn run(step: Step) -> ExitCode {
    match run_with(step, Options::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) => {
            eprintln!("error: {error:#}");
            ExitCode::FAILURE
        }
    }
}

/// Opens a window or, with `--screenshot` or `--stats`, renders one frame headless;
/// `--list-figures` lists the step's figures.
pub fn run_with(step: Step, options: Options) -> anyhow::Result<()> {
    if options.list_figures {
        figures::describe(&step).map(|text| print!("{text}"))
    } else if options.screenshot.is_some() || options.stats {
        headless::run(step, &options)
    } else {
        window::run(step, options)
    }
}
