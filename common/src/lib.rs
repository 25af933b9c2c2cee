//! The shared code of the Shading Lab: what the original lab kept in `lab_utils` and
//! `magic`. A step crate names its fragment shader and its section's setup in a
//! [`Step`] and calls [`run`]; tests and tools use [`Lab`] and [`headless`] directly.

pub mod cli;
pub mod exercise;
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
    let mut options = Options::parse();
    if let [shader, dir] = options.check_render.as_slice() {
        return ExitCode::from(exercise::child::serve(step, shader, dir) as u8);
    }
    if let Some(shader) = &options.check {
        return match exercise::run_check(step, shader, options.report.as_deref()) {
            Ok(true) => ExitCode::SUCCESS,
            Ok(false) => ExitCode::FAILURE,
            Err(error) => {
                eprintln!("error: {error:#}");
                ExitCode::from(2)
            }
        };
    }
    let result = if options.exercise {
        exercise::start(&step).and_then(|path| {
            options.fragment_shader = Some(path);
            window::run(step, options)
        })
    } else if options.list_figures {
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
