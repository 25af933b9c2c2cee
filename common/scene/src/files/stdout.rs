//! What the program prints: `println!` panics when the standard output cannot take it
//! (`> /dev/full`, a full disk, a closed pipe), so what a command prints as its answer
//! goes through [`print`], whose failure is an error like any other.

use std::io::{ErrorKind, Write};

/// Prints `text` on the standard output and flushes it; a failure is an error that says
/// where the output was going and why it could not go there.
pub fn print(text: impl std::fmt::Display) -> anyhow::Result<()> {
    let mut out = std::io::stdout().lock();
    write!(out, "{text}")
        .and_then(|()| out.flush())
        .map_err(stdout_error)
}

/// A failed write to the standard output, in words, for a writer of its own.
pub fn stdout_error(error: std::io::Error) -> anyhow::Error {
    let why = match error.kind() {
        ErrorKind::BrokenPipe => "the program reading it (after a `|`) stopped reading".into(),
        _ => super::write::io_why(&error),
    };
    anyhow::anyhow!(
        "cannot print to the standard output (the terminal, or where `>` or `|` sends it): {why}"
    )
}
