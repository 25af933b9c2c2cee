//! The window's mouse and keys, as `lab_scene::cli::CONTROLS` lists them for `--help` and the
//! panel: the same list as the README's table (`cargo run -p handout -- keys` prints it)
//! and the handout's cover, so that a key is written down once.

use std::fmt::Write as _;

use crate::highlight::escape;

/// The list, read from its text: a heading line, rows indented by two spaces (the keys,
/// two or more spaces, what they do), and notes below.
#[derive(Debug, PartialEq)]
pub struct Controls {
    /// The first line, without its colon: "In the window (over the 3D view)".
    pub heading: String,
    /// (keys, what they do), in the list's order.
    pub rows: Vec<(String, String)>,
    /// The lines that are neither heading nor row.
    pub notes: Vec<String>,
}

/// The window's list, `lab_scene::cli::CONTROLS`.
pub fn controls() -> Controls {
    parse(lab_scene::cli::CONTROLS)
}

/// Reads a list written as `CONTROLS` is (the panel reads it the same way).
pub fn parse(text: &str) -> Controls {
    let mut controls = Controls {
        heading: String::new(),
        rows: Vec::new(),
        notes: Vec::new(),
    };
    for line in text.lines().filter(|l| !l.trim().is_empty()) {
        if line.starts_with("  ") {
            let (keys, what) = line.trim().split_once("  ").unwrap_or((line.trim(), ""));
            controls
                .rows
                .push((keys.to_string(), what.trim().to_string()));
        } else if controls.heading.is_empty() && controls.rows.is_empty() {
            controls.heading = line.trim().trim_end_matches(':').to_string();
        } else {
            controls.notes.push(line.trim().to_string());
        }
    }
    controls
}

/// The rows as a Markdown table, as the README holds it (a `|` in a cell escaped).
pub fn markdown_table(controls: &Controls) -> String {
    let cell = |text: &str| text.replace('|', "\\|");
    let mut table = format!("| {} | does |\n|---|---|\n", cell(&controls.heading));
    for (keys, what) in &controls.rows {
        let _ = writeln!(table, "| {} | {} |", cell(keys), cell(what));
    }
    table
}

/// The rows and notes as HTML, for the handout's cover.
pub fn html_table(controls: &Controls) -> String {
    let mut html = format!(
        "<table class=\"keys\">\n<tr><th colspan=\"2\">{}</th></tr>\n",
        escape(&controls.heading)
    );
    for (keys, what) in &controls.rows {
        let _ = writeln!(
            html,
            "<tr><td><kbd>{}</kbd></td><td>{}</td></tr>",
            escape(keys),
            escape(what)
        );
    }
    html.push_str("</table>\n");
    for note in &controls.notes {
        let _ = writeln!(html, "<p class=\"note\">{}</p>", escape(note));
    }
    html
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_list_reads_as_heading_rows_and_notes() {
        let text =
            "Over the view:\n  left-drag     orbit it\n  A | B  either\nKeys go to a text field.";
        let controls = parse(text);
        assert_eq!(
            controls,
            Controls {
                heading: "Over the view".into(),
                rows: vec![
                    ("left-drag".into(), "orbit it".into()),
                    ("A | B".into(), "either".into()),
                ],
                notes: vec!["Keys go to a text field.".into()],
            }
        );
        assert_eq!(
            markdown_table(&controls),
            "| Over the view | does |\n|---|---|\n| left-drag | orbit it |\n| A \\| B | either |\n"
        );
        assert_eq!(
            html_table(&controls),
            "<table class=\"keys\">\n<tr><th colspan=\"2\">Over the view</th></tr>\n\
             <tr><td><kbd>left-drag</kbd></td><td>orbit it</td></tr>\n\
             <tr><td><kbd>A | B</kbd></td><td>either</td></tr>\n</table>\n\
             <p class=\"note\">Keys go to a text field.</p>\n"
        );
    }

    #[test]
    fn every_row_of_the_window_list_has_keys_and_what_they_do() {
        // A row written with one space between its keys and its text would lose the text.
        let controls = controls();
        assert_eq!(controls.heading, "In the window (over the 3D view)");
        assert!(controls.rows.len() >= 5, "{controls:?}");
        for (keys, what) in &controls.rows {
            assert!(!keys.is_empty() && !what.is_empty(), "{keys:?}: {what:?}");
        }
    }
}
