//! The shared code of the Shading Lab: what the original lab kept in `lab_utils` and
//! `magic`. A step crate names its fragment shader and its section's setup in a
//! [`Step`] and calls [`run`]; tests and tools use [`Lab`] and [`headless`] directly.

/// Modules that no step (nor the handout) names: public with the `tools` feature, for
/// the tests and tools that take the lab apart; otherwise the lab's own, where what
/// only those call is unused.
macro_rules! tools_modules {
    ($($name:ident),* $(,)?) => {$(
        #[cfg(feature = "tools")]
        pub mod $name;
        #[cfg(not(feature = "tools"))]
        #[allow(dead_code, unused_imports)]
        mod $name;
    )*};
}

// What a step uses: its description and the frame it sets uniforms on.
pub mod step;
pub use step::{Frame, Step};
pub use {glam, glow};

// The lab itself: the scene, its settings, and what it is loaded from.
pub mod cli;
pub mod exercise;
pub mod figures;
pub mod files;
pub mod model;
pub mod probe;
pub mod settings;
pub mod trade;
pub use cli::Options;
pub use lab::Lab;

tools_modules!(
    camera,
    lab,
    light_sphere,
    limits,
    obj,
    reload,
    settings_file,
    shader,
    texture
);

// Where it is drawn: a window with the panel, or headless into an image.
pub mod headless;
mod ui;
mod window;

/// Not the lab: hooks for the workspace's tests and tools, behind the `tools` feature
/// that only they turn on, so a step's binary has none of it.
#[cfg(feature = "tools")]
pub mod tools;

mod clock;
mod marks;
mod threads;

use clap::Parser;
use std::process::ExitCode;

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

/// Opens a window or, with `--screenshot` or `--stats`, renders one frame headless;
/// `--list-figures` lists the step's figures. With `--exercise` the window opens on the
/// exercise file (`fragment_shader` if given, else `exercises/STEP.glsl`), made first.
pub fn run_with(step: Step, mut options: Options) -> anyhow::Result<()> {
    let headless = options.screenshot.is_some() || options.stats || options.probe.is_some();
    if trade::from_command_line(&step, &options.trade, headless)? {
        return files::print(trade::list(step.number() as usize));
    }
    if options.exercise {
        let path =
            (options.fragment_shader.clone()).unwrap_or_else(|| exercise::exercise_path(&step));
        exercise::start_at(&step, &path)?;
        options.fragment_shader = Some(path);
        window::run(step, options)
    } else if options.list_figures {
        files::print(figures::describe(&step)?)
    } else if options.screenshot.is_some() || options.stats || options.probe.is_some() {
        headless::run(step, &options)
    } else {
        window::run(step, options)
    }
}
