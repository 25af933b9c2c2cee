//! `handout diff A B`: the shader and Rust diffs of two steps, coloured on a terminal.

use std::fmt::Write as _;
use std::io::{IsTerminal, Write as _};

use anyhow::Result;
use common::Step;

use crate::diff::{diff_steps, FileDiff, LineKind};
use crate::source::StepSource;

const BOLD: &str = "\x1b[1m";
const RED: &str = "\x1b[31m";
const GREEN: &str = "\x1b[32m";
const CYAN: &str = "\x1b[36m";
const RESET: &str = "\x1b[0m";

/// Prints the diff of two steps to stdout, in colour when stdout is a terminal.
pub fn print_diff(old: &Step, new: &Step) -> Result<()> {
    // The numbers only matter for the handout's pages.
    let old = StepSource::read(0, old)?;
    let new = StepSource::read(0, new)?;
    let colour = std::io::stdout().is_terminal();
    let text = format_diff(&old, &new, colour);
    let mut stdout = std::io::stdout().lock();
    // A closed pipe (`| head`) is not an error worth a message.
    match stdout.write_all(text.as_bytes()) {
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        other => Ok(other?),
    }
}

/// The fragment shader's diff, then `src/lib.rs`'s, each under a header naming both files.
pub fn format_diff(old: &StepSource, new: &StepSource, colour: bool) -> String {
    let diff = diff_steps(old, new);
    let mut text = String::new();
    file_diff(&mut text, &diff.shader, colour);
    text.push('\n');
    file_diff(&mut text, &diff.rust, colour);
    text
}

fn file_diff(text: &mut String, diff: &FileDiff, colour: bool) {
    let header = format!("diff -u {} {}", diff.old_name, diff.new_name);
    let _ = writeln!(text, "{}", paint(&header, BOLD, colour));
    if diff.is_empty() {
        let _ = writeln!(text, "(no changes)");
        return;
    }
    for (kind, line) in diff.lines() {
        let style = match kind {
            LineKind::FileHeader => BOLD,
            LineKind::Hunk => CYAN,
            LineKind::Added => GREEN,
            LineKind::Removed => RED,
            LineKind::Context | LineKind::Note => "",
        };
        let _ = writeln!(text, "{}", paint(line, style, colour));
    }
}

fn paint(line: &str, style: &str, colour: bool) -> String {
    if colour && !style.is_empty() {
        format!("{style}{line}{RESET}")
    } else {
        line.to_string()
    }
}
