//! `handout diff A B`: the shader and Rust diffs of two steps, coloured on a terminal.

use std::fmt::Write as _;
use std::io::Write as _;

use anstream::ColorChoice;
use anstyle::{AnsiColor, Style};
use anyhow::Result;
use common::Step;

use crate::diff::{diff_steps, FileDiff, LineKind};
use crate::source::StepSource;

const PLAIN: Style = Style::new();
const BOLD: Style = Style::new().bold();
const RED: Style = AnsiColor::Red.on_default();
const GREEN: Style = AnsiColor::Green.on_default();
const CYAN: Style = AnsiColor::Cyan.on_default();

/// Prints the diff of two steps to stdout. With `ColorChoice::Auto`, in colour on a
/// terminal unless `NO_COLOR` is set (or `CLICOLOR_FORCE` asks for it anyway).
pub fn print_diff(old: &Step, new: &Step, colour: ColorChoice) -> Result<()> {
    // The numbers only matter for the handout's pages.
    let old = StepSource::read(0, old)?;
    let new = StepSource::read(0, new)?;
    let text = format_diff(&old, &new, true);
    // anstream drops the colours where they are not wanted.
    let mut stdout = anstream::AutoStream::new(std::io::stdout().lock(), colour);
    // A closed pipe (`| head`) is not an error worth a message.
    match stdout
        .write_all(text.as_bytes())
        .and_then(|()| stdout.flush())
    {
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        other => other.map_err(lab_scene::files::stdout_error),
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
            LineKind::Context | LineKind::Note => PLAIN,
        };
        let _ = writeln!(text, "{}", paint(line, style, colour));
    }
}

fn paint(line: &str, style: Style, colour: bool) -> String {
    if colour && style != PLAIN {
        format!("{style}{line}{style:#}")
    } else {
        line.to_string()
    }
}
