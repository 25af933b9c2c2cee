//! A cell in words, the same on the page, in the CSV and in the terminal: the result,
//! the mistake, a hint of what to do, and the compiler's message.

use lab_check::exercise::child::Failure;
use lab_check::exercise::verdict::Verdict;

use super::{Cell, Graded};

/// What a failing cell that no known mistake explains says.
pub const NO_KNOWN_MISTAKE: &str = "no known mistake";

/// The cell of a checked file.
pub(super) fn cell_of(verdict: &Verdict, thumbnail: String) -> Cell {
    if verdict.pass {
        return Cell::Pass { thumbnail };
    }
    let differences = verdict.views.iter().map(|v| v.difference);
    Cell::Fail {
        thumbnail,
        looks_like: (verdict.looks_like.as_ref())
            .map(|l| (l.candidate.title.clone(), l.candidate.section.clone())),
        differs: verdict.differs.clone(),
        failed_views: verdict.views.iter().filter(|v| !v.passes()).count(),
        views: verdict.views.len(),
        mean: differences.clone().map(|d| d.mean).sum::<f64>() / verdict.views.len().max(1) as f64,
        max: differences.map(|d| d.max).max().unwrap_or(0),
    }
}

/// The result: `pass`, `fail`, `missing`, `empty file`, `does not compile`, `too slow`,
/// `not a file` or `no picture`.
pub fn result(cell: &Cell) -> &'static str {
    match cell {
        Cell::Pass { .. } => "pass",
        Cell::Fail { .. } => "fail",
        Cell::Missing { .. } => "missing",
        Cell::Empty => "empty file",
        Cell::Error(Failure::Compile(_)) => "does not compile",
        Cell::Error(Failure::Timeout { .. }) => "too slow",
        Cell::Error(Failure::NotAFile(..)) => "not a file",
        Cell::Error(_) => "no picture",
    }
}

/// The mistake of a failing picture: the named one, or [`NO_KNOWN_MISTAKE`]; empty for
/// every other result.
pub fn mistake(cell: &Cell) -> String {
    match cell {
        Cell::Fail {
            looks_like: Some((title, _)),
            ..
        } => title.clone(),
        Cell::Fail { .. } => NO_KNOWN_MISTAKE.to_string(),
        _ => String::new(),
    }
}

/// What the student (or the teacher) could do next, in a line.
pub fn hint(graded: &Graded) -> String {
    let expected = graded
        .file
        .file_name()
        .unwrap_or_default()
        .to_string_lossy();
    match &graded.cell {
        Cell::Pass { .. } => String::new(),
        Cell::Fail {
            looks_like: Some((_, section)),
            ..
        } => format!("see the lab's section {section}"),
        Cell::Fail {
            differs,
            failed_views,
            views,
            ..
        } => {
            let what = if differs.is_empty() {
                String::new()
            } else {
                format!(": {}", differs.join("; "))
            };
            format!(
                "{failed_views} of {views} views differ{what}; the report's heat maps show where"
            )
        }
        Cell::Missing { near: Some(near) } => {
            format!("did you mean {}? Rename it to {expected}", near.display())
        }
        Cell::Missing { near: None } => String::new(),
        Cell::Empty => "the file is empty: was the shader saved into it?".to_string(),
        Cell::Error(Failure::Compile(_)) => {
            "fix the first error the compiler names (file:line)".to_string()
        }
        Cell::Error(Failure::Timeout { .. }) => {
            "a loop that runs far longer than the step's own shader?".to_string()
        }
        Cell::Error(other) => other.to_string(),
    }
}

/// The compiler's message, for a file that does not compile; else empty.
pub fn compiler_message(cell: &Cell) -> String {
    match cell {
        Cell::Error(Failure::Compile(log)) => log.trim_end().to_string(),
        _ => String::new(),
    }
}

/// A cell in a line, for the terminal.
pub fn cell_words(cell: &Cell) -> String {
    match cell {
        Cell::Pass { .. } => "pass".to_string(),
        Cell::Fail {
            looks_like: Some((title, section)),
            ..
        } => {
            format!("fail: looks like {title} (lab section {section})")
        }
        Cell::Fail {
            failed_views,
            views,
            ..
        } => format!("fail: {NO_KNOWN_MISTAKE} ({failed_views} of {views} views differ)"),
        Cell::Missing { near: Some(near) } => {
            format!("missing: did you mean {}?", near.display())
        }
        Cell::Missing { near: None } => "missing".to_string(),
        Cell::Empty => "fail: empty file".to_string(),
        Cell::Error(failure) => match failure {
            Failure::Compile(log) => format!(
                "fail: does not compile: {}",
                log.lines().next().unwrap_or("")
            ),
            other => format!("fail: {other}"),
        },
    }
}

/// What else the teacher should know of a cell's file: that it came from a folder
/// under the student's, that it is a link (and to where), the other files about the
/// step beside it.
pub fn notes(graded: &Graded) -> Vec<String> {
    let mut notes = Vec::new();
    if let Some(handed) = &graded.files.graded {
        if let Some(folder) = handed
            .relative
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
        {
            notes.push(format!("from the folder {}/", folder.display()));
        }
        if let Some(link) = &handed.link {
            let answer = link.answer_of.map_or(String::new(), |step| {
                format!(" (the lab's own answer for {step})")
            });
            let place = if link.outside {
                "outside the class folder"
            } else {
                "inside the class folder"
            };
            notes.push(format!(
                "a link to {}, {place}{answer}: graded as the file it leads to",
                link.target.display()
            ));
        }
    }
    if !graded.files.others.is_empty() {
        let others: Vec<String> = (graded.files.others.iter())
            .map(|p| p.display().to_string())
            .collect();
        notes.push(format!(
            "also in the folder, not graded: {}",
            others.join(", ")
        ));
    }
    notes
}
