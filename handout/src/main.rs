//! `cargo run -p handout`: writes the course handout; `cargo run -p handout -- diff 4 5`
//! prints what one step changes.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use anstream::ColorChoice;
use anyhow::Result;
use clap::{Parser, Subcommand, ValueEnum};
use lab_scene::cli::{parse_size, Size};

#[derive(Parser)]
#[command(
    about = "The Shading Lab's course handout and step diffs, made from the step crates' files.",
    long_about = "The Shading Lab's course handout and step diffs, made from the step crates' files.\n\n\
        Without a command, renders every step headless and writes index.html (a cover, then \
        each step on one sheet of --paper) with the PNGs beside it into --out; --pdf also \
        prints it to a PDF."
)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,

    /// Size of each image, WIDTHxHEIGHT [default: 640x427].
    #[arg(long, value_name = "WxH", value_parser = parse_size)]
    size: Option<Size>,

    /// A settings file (TOML, as for a step's --settings) for a second, close-up image of
    /// every step, e.g. handout/closeup.toml.
    #[arg(long, value_name = "FILE")]
    closeup: Option<PathBuf>,

    /// Folder to write into [default: <workspace>/target/handout, for grade its grade/].
    #[arg(long, value_name = "DIR", global = true)]
    out: Option<PathBuf>,

    /// Also write the handout as Markdown (handout.md, with the same PNGs).
    #[arg(long)]
    markdown: bool,

    /// Which handout: the students' (questions, the shader with blanks, no answers) or
    /// the teacher's (the answers, diffs, mistakes and the pixel table).
    #[arg(long, value_name = "EDITION", default_value = "teacher")]
    edition: handout::Edition,

    /// The paper the pages are laid out for.
    #[arg(long, value_name = "PAPER", default_value = "a4")]
    paper: handout::Paper,

    /// Also print the handout to handout-EDITION-PAPER.pdf in --out, through a Chromium or
    /// Chrome found on the machine (headless).
    #[arg(long)]
    pdf: bool,
}

#[derive(Subcommand)]
enum Command {
    /// Print the shader and Rust diff of two steps, e.g. `diff 4 5` or `diff step07 step08`.
    Diff {
        /// A step number (1 to 9) or name.
        from: String,
        /// A step number (1 to 9) or name.
        to: String,
        /// When to colour: auto (on a terminal, unless NO_COLOR is set), always or never.
        #[arg(long, value_name = "WHEN", default_value = "auto")]
        color: Colour,
    },
    /// Check a class's exercise files: DIR holds one folder per student with files
    /// named by step (e.g. alice/step05_specular.glsl). Writes grade.html, students ×
    /// steps, into --out.
    Grade {
        /// The class folder.
        dir: PathBuf,
        /// The longest one render may take before it counts as a timeout, in seconds
        /// (1 to 3600).
        #[arg(long, value_name = "SECONDS", default_value_t = 20,
              value_parser = clap::value_parser!(u64).range(1..=3600))]
        cap: u64,
    },
    /// Print the window's mouse and keys as the README's Markdown table (from the list
    /// `--help` and the panel show).
    Keys,
    /// Internal, for `grade`: render FILE with step STEP's setup on its check views into DIR.
    #[command(hide = true)]
    CheckRender {
        step: usize,
        file: PathBuf,
        dir: PathBuf,
    },
}

#[derive(Clone, Copy, ValueEnum)]
enum Colour {
    Auto,
    Always,
    Never,
}

impl Colour {
    fn choice(self) -> ColorChoice {
        match self {
            Colour::Auto => ColorChoice::Auto,
            Colour::Always => ColorChoice::Always,
            Colour::Never => ColorChoice::Never,
        }
    }
}

fn main() -> ExitCode {
    lab_scene::files::ignore_file_size_signal();
    match run(Cli::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) => {
            eprintln!("error: {error:#}");
            ExitCode::FAILURE
        }
    }
}

fn run(cli: Cli) -> Result<()> {
    let steps = all_steps::all_steps();
    if let Some(Command::CheckRender { step, file, dir }) = &cli.command {
        let step = (steps.get(step.wrapping_sub(1)).cloned())
            .ok_or_else(|| anyhow::anyhow!("no step {step}: the steps are 1 to 9"))?;
        std::process::exit(lab_check::exercise::child::serve(step, file, dir));
    }
    if let Some(Command::Grade { dir, cap }) = &cli.command {
        let out = cli
            .out
            .clone()
            .unwrap_or_else(|| handout::default_out_dir().join("grade"));
        let start = |step: usize, file: &std::path::Path, folder: &std::path::Path| {
            let mut command = std::process::Command::new(
                std::env::current_exe().unwrap_or_else(|_| "handout".into()),
            );
            command
                .arg("check-render")
                .arg(step.to_string())
                .arg(file)
                .arg(folder);
            command
        };
        let grades = handout::grade::grade(
            dir,
            &out,
            &steps,
            &start,
            std::time::Duration::from_secs(*cap),
        )?;
        let count = |n: usize, what: &str| format!("{n} {what}{}", if n == 1 { "" } else { "s" });
        handout::grade::say(&format!(
            "wrote {} ({} × {})",
            out.join(handout::grade::GRADE_HTML).display(),
            count(grades.students.len(), "student"),
            count(grades.steps.len(), "step")
        ))?;
        return Ok(());
    }
    if let Some(Command::Keys) = &cli.command {
        let table = handout::keys::markdown_table(&handout::keys::controls());
        return lab_scene::files::print(format_args!("{table}"));
    }
    if let Some(Command::Diff { from, to, color }) = &cli.command {
        let from = handout::find_step(&steps, from)?;
        let to = handout::find_step(&steps, to)?;
        return handout::terminal::print_diff(&from, &to, color.choice());
    }
    let started = Instant::now();
    let config = handout::Config {
        out_dir: cli.out.unwrap_or_else(handout::default_out_dir),
        size: cli.size.unwrap_or(handout::DEFAULT_SIZE),
        closeup: cli.closeup,
        markdown: cli.markdown,
        edition: cli.edition,
        paper: cli.paper,
        pdf: cli.pdf,
    };
    let handout = handout::generate(&steps, &config)?;
    let images: usize = handout.pages.iter().map(|page| page.images.len()).sum();
    lab_scene::files::print(format_args!(
        "wrote {} ({} steps, {images} images) in {:.1} s\n",
        config.out_dir.join(handout::INDEX_HTML).display(),
        handout.pages.len(),
        started.elapsed().as_secs_f64()
    ))?;
    if config.markdown {
        lab_scene::files::print(format_args!(
            "wrote {}\n",
            config.out_dir.join(handout::HANDOUT_MD).display()
        ))?;
    }
    if let Some(pdf) = &handout.pdf {
        println!("wrote {}", pdf.display());
    }
    Ok(())
}
