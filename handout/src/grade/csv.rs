//! `grade.csv`, for a gradebook: a line per student and step (RFC 4180 quoting).

use std::fmt::Write as _;

use super::{compiler_message, hint, mistake, result, Grades};

/// The header line's columns.
pub const COLUMNS: &str =
    "student,step,file,result,mistake,hint,compiler message,notes,mean,max,seconds";

/// One CSV field, quoted when it must be.
fn field(text: &str) -> String {
    if text.contains([',', '"', '\n', '\r']) || text.starts_with(' ') || text.ends_with(' ') {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text.to_string()
    }
}

/// The file as the CSV names it: under the class folder (`alice/lab4/step05….glsl`),
/// empty when there is none.
fn file(graded: &super::Graded) -> String {
    if graded.handed_in() {
        graded.shown.clone()
    } else {
        String::new()
    }
}

/// `grade.csv`: student, step, file, result, mistake (or "no known mistake"), hint,
/// compiler message, notes (a link, other files for the step), mean, max, seconds.
pub fn csv(grades: &Grades) -> String {
    let mut text = format!("{COLUMNS}\n");
    for (student, row) in grades.students.iter().zip(&grades.cells) {
        for (step, graded) in grades.steps.iter().zip(row) {
            let (mean, max) = match &graded.cell {
                super::Cell::Fail { mean, max, .. } => (format!("{mean:.3}"), max.to_string()),
                _ => (String::new(), String::new()),
            };
            let seconds = graded.seconds.map_or(String::new(), |s| format!("{s:.2}"));
            let fields = [
                field(student),
                field(step.name),
                field(&file(graded)),
                field(result(&graded.cell)),
                field(&mistake(&graded.cell)),
                field(&hint(graded)),
                field(&compiler_message(&graded.cell)),
                field(&super::words::notes(graded).join("; ")),
                mean,
                max,
                seconds,
            ];
            let _ = writeln!(text, "{}", fields.join(","));
        }
    }
    text
}
