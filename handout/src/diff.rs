//! Unified diffs of two texts, as `diff -u` prints them, and the diffs between steps.

use similar::TextDiff;

use crate::source::StepSource;

/// Lines of context around each change, as `diff -u`.
const CONTEXT_LINES: usize = 3;

/// The unified diff of one file between two versions.
#[derive(Clone, Debug)]
pub struct FileDiff {
    pub old_name: String,
    pub new_name: String,
    /// The whole diff, `---`/`+++` header included; empty when the texts are equal.
    pub unified: String,
}

/// What a line of a unified diff is, from its first character.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LineKind {
    /// `--- old` or `+++ new`.
    FileHeader,
    /// `@@ -a,b +c,d @@`.
    Hunk,
    Added,
    Removed,
    Context,
    /// `\ No newline at end of file`.
    Note,
}

impl FileDiff {
    pub fn new(old_name: &str, old: &str, new_name: &str, new: &str) -> FileDiff {
        let diff = TextDiff::from_lines(old, new);
        let unified = if old == new {
            String::new()
        } else {
            diff.unified_diff()
                .context_radius(CONTEXT_LINES)
                .header(old_name, new_name)
                .to_string()
        };
        FileDiff {
            old_name: old_name.to_string(),
            new_name: new_name.to_string(),
            unified,
        }
    }

    pub fn is_empty(&self) -> bool {
        self.unified.is_empty()
    }

    /// Each line with its kind. The text keeps its `+`, `-` or space prefix.
    pub fn lines(&self) -> impl Iterator<Item = (LineKind, &str)> {
        self.unified.lines().enumerate().map(|(index, line)| {
            // Only the first two lines are headers: a removed line may start with "--".
            let kind = if index < 2 && (line.starts_with("--- ") || line.starts_with("+++ ")) {
                LineKind::FileHeader
            } else {
                match line.chars().next() {
                    Some('@') => LineKind::Hunk,
                    Some('+') => LineKind::Added,
                    Some('-') => LineKind::Removed,
                    Some('\\') => LineKind::Note,
                    _ => LineKind::Context,
                }
            };
            (kind, line)
        })
    }

    /// Lines added and removed.
    pub fn counts(&self) -> (usize, usize) {
        let count = |wanted| self.lines().filter(|(kind, _)| *kind == wanted).count();
        (count(LineKind::Added), count(LineKind::Removed))
    }
}

/// The changes from one step to another: the fragment shader and `src/lib.rs`.
#[derive(Clone, Debug)]
pub struct StepDiff {
    pub shader: FileDiff,
    pub rust: FileDiff,
    /// Whether `lib.rs` changes in more than the doc line and the step's names, i.e.
    /// whether the step adds setup code of its own.
    pub rust_setup_changes: bool,
}

pub fn diff_steps(old: &StepSource, new: &StepSource) -> StepDiff {
    StepDiff {
        shader: FileDiff::new(
            &old.shader_name(),
            &old.shader,
            &new.shader_name(),
            &new.shader,
        ),
        rust: FileDiff::new(
            &old.lib_rs_name(),
            &same_previous(&old.lib_rs, &new.lib_rs),
            &new.lib_rs_name(),
            &new.lib_rs,
        ),
        rust_setup_changes: old.setup_code() != new.setup_code(),
    }
}

/// `old` with its `.after(…)` line (the step it builds on) as `new` has it: that each
/// step builds on the one before is no part of the lesson, so the diff does not show it.
fn same_previous(old: &str, new: &str) -> String {
    let after = |text: &str| {
        text.lines()
            .find(|l| l.trim_start().starts_with(".after("))
            .map(str::to_string)
    };
    match (after(old), after(new)) {
        (Some(from), Some(to)) => old.replacen(&from, &to, 1),
        _ => old.to_string(),
    }
}

#[cfg(test)]
mod unit_tests {
    use super::*;

    #[test]
    fn unified_diff_has_headers_hunks_and_kinds() {
        let diff = FileDiff::new("a.glsl", "one\ntwo\nthree\n", "b.glsl", "one\n2\nthree\n");
        assert_eq!(
            diff.unified,
            "--- a.glsl\n+++ b.glsl\n@@ -1,3 +1,3 @@\n one\n-two\n+2\n three\n"
        );
        let kinds: Vec<LineKind> = diff.lines().map(|(kind, _)| kind).collect();
        use LineKind::*;
        assert_eq!(
            kinds,
            [FileHeader, FileHeader, Hunk, Context, Removed, Added, Context]
        );
        assert_eq!(diff.counts(), (1, 1));
    }

    #[test]
    fn equal_texts_have_an_empty_diff() {
        assert!(FileDiff::new("a", "x\n", "b", "x\n").is_empty());
    }

    #[test]
    fn a_removed_line_starting_with_dashes_is_not_a_header() {
        let diff = FileDiff::new("a", "-- x\n", "b", "y\n");
        let kinds: Vec<LineKind> = diff.lines().map(|(kind, _)| kind).collect();
        assert_eq!(kinds[3], LineKind::Removed);
    }
}
