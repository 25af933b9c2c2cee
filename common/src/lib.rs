//! The shared code of the Shading Lab: what the original lab kept in `lab_utils` and
//! `magic`. A step crate names its fragment shader and its section's setup in a
//! [`Step`] and calls [`run`]; everything else is in the crates beneath this one
//! (DEVELOPING.md draws them).

use std::process::ExitCode;

use clap::Parser;

pub use lab_render::model::TU_ENV_MAP;
pub use lab_render::shader::UniformValue;
pub use lab_render::{shader_path, Frame, Step};
pub use lab_scene::cli::Options;
pub use lab_scene::settings::{MaterialSettings, Settings};
pub use {glam, glow};

use lab_check::{exercise, oneshot};
use lab_render::figures;
use lab_scene::{files, trade};

/// A step binary's `main`: parses the command line, then runs the step.
pub fn run(step: Step) -> ExitCode {
    files::ignore_file_size_signal();
    let options = Options::parse();
    // The check's render child and `--check` answer with their own exit status.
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
    match run_with(step, options) {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) => {
            eprintln!("error: {error:#}");
            ExitCode::FAILURE
        }
    }
}

/// Opens a window or, with `--screenshot`, `--stats` or `--probe`, renders one frame
/// headless; `--list-figures` lists the step's figures. With `--exercise` the window
/// opens on the exercise file (`fragment_shader` if given, else `exercises/STEP.glsl`),
/// made first.
pub fn run_with(step: Step, mut options: Options) -> anyhow::Result<()> {
    let headless = options.screenshot.is_some() || options.stats || options.probe.is_some();
    let number = step.number() as usize;
    if trade::from_command_line(number, &options.trade, headless)? {
        return files::print(trade::list(number));
    }
    if options.exercise {
        let path =
            (options.fragment_shader.clone()).unwrap_or_else(|| exercise::exercise_path(&step));
        exercise::start_at(&step, &path)?;
        options.fragment_shader = Some(path);
        lab_window::run(step, options)
    } else if options.list_figures {
        files::print(figures::describe(&step)?)
    } else if headless {
        oneshot::run(step, &options)
    } else {
        lab_window::run(step, options)
    }
}
