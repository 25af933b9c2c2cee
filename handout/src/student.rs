//! The student's edition of a step's sheet: no answers. What the render should look
//! like and what changes on screen, the exercise, questions from the step's title,
//! summary and figures, the figures to reproduce, and the step's fragment shader with
//! the section's new lines of code left blank (its new comments stay, as hints).

use std::fmt::Write as _;

use similar::{ChangeTag, TextDiff};

use crate::code::heading_lines;
use crate::highlight::{escape, highlight_line, Language};
use crate::layout::{self, Block, Edition, CODE, CONTENT_WIDTH_MM, H3_MM};
use crate::model::StepPage;
use crate::pieces::{self, figure, THIRD_MM};
use crate::sheet;

/// The height of a blank line to write in, in millimetres (the style sheet's).
const BLANK_MM: f64 = 5.5;

/// Unchanged lines kept around each change, as `diff -u` keeps them.
const CONTEXT_LINES: usize = 3;

/// A line of the student's shader: shown, or left blank to fill in.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Line {
    /// As in the shader the exercise starts from.
    Shown(String),
    /// New in the step, but a comment or empty: shown, as a hint.
    New(String),
    /// The indentation of the hidden line, and its number among the blanks.
    Blank { indent: String, number: usize },
    /// This many unchanged lines left out, far from any change.
    Skipped(usize),
}

/// The step's shader with the lines the step adds to `start` (the exercise's starting
/// shader) blanked, except comments and empty lines; unchanged runs more than
/// [`CONTEXT_LINES`] from a change are [`Line::Skipped`].
pub fn with_blanks(start: &str, shader: &str) -> Vec<Line> {
    let mut lines = Vec::new();
    let mut number = 0;
    for change in TextDiff::from_lines(start, shader).iter_all_changes() {
        let text = change.value().trim_end_matches(['\n', '\r']);
        match change.tag() {
            ChangeTag::Delete => {}
            ChangeTag::Equal => lines.push(Line::Shown(text.to_string())),
            ChangeTag::Insert => {
                let trimmed = text.trim_start();
                if trimmed.is_empty() || trimmed.starts_with("//") {
                    lines.push(Line::New(text.to_string()));
                } else {
                    number += 1;
                    let indent = text[..text.len() - trimmed.len()].to_string();
                    lines.push(Line::Blank { indent, number });
                }
            }
        }
    }
    collapse(lines)
}

fn collapse(lines: Vec<Line>) -> Vec<Line> {
    let changed: Vec<usize> = (lines.iter().enumerate())
        .filter(|(_, line)| !matches!(line, Line::Shown(_)))
        .map(|(i, _)| i)
        .collect();
    let near = |i: usize| changed.iter().any(|&c| c.abs_diff(i) <= CONTEXT_LINES);
    let mut out = Vec::new();
    let mut skipped = 0;
    for (i, line) in lines.into_iter().enumerate() {
        if matches!(line, Line::Shown(_)) && !near(i) {
            skipped += 1;
            continue;
        }
        if skipped > 0 {
            out.push(Line::Skipped(std::mem::take(&mut skipped)));
        }
        out.push(line);
    }
    if skipped > 0 {
        out.push(Line::Skipped(skipped));
    }
    out
}

/// The shader the step's exercise starts from: the previous step's, or the template.
pub fn start_shader(previous: Option<&str>) -> String {
    match previous {
        Some(text) => text.to_string(),
        None => std::fs::read_to_string(lab_check::exercise::template_path()).unwrap_or_default(),
    }
}

pub fn blocks(page: &StepPage, step_count: usize, previous: Option<&str>) -> Vec<Block> {
    let source = &page.source;
    let mut blocks = vec![sheet::header_block(page, step_count, Edition::Student)];
    let lines = with_blanks(&start_shader(previous), &source.shader);
    let blanks = lines
        .iter()
        .filter(|l| matches!(l, Line::Blank { .. }))
        .count();

    let mut cells = Vec::new();
    if let Some(image) = page.images.first() {
        let caption = "What your render should look like: the step's default view";
        cells.push(figure(
            image,
            &format!("{}, default view", source.name),
            caption,
            caption,
            THIRD_MM,
            THIRD_MM * 2.0 / 3.0,
            "",
        ));
    }
    cells.extend(sheet::change_cell(page, THIRD_MM));
    let (exercise_html, exercise_text) = sheet::exercise(page);
    let task = format!(
        "Write the {blanks} line{} left blank in the shader below; its comments say what \
         they do. {exercise_text}",
        if blanks == 1 { "" } else { "s" }
    );
    let task_html = format!(
        "Write the {blanks} line{} left blank in the shader below; its comments say what \
         they do. {exercise_html}",
        if blanks == 1 { "" } else { "s" }
    );
    cells.push((
        format!(
            "<div style=\"width: {THIRD_MM:.2}mm; flex: none\"><h3>Your task</h3><p class=\"note\">{task_html}</p></div>\n"
        ),
        H3_MM * 2.0 + layout::NOTE.height(&task, THIRD_MM),
    ));
    let (html, height) = pieces::row(&cells);
    blocks.push(Block::new(
        format!("<div class=\"blk\">{html}</div>\n"),
        height,
        "the default view, what changed and the task",
    ));
    blocks.push(questions(page));

    if !page.figure_rows.is_empty() {
        let text = format!(
            "Figures to reproduce (the lab's own: cargo run -p {} -- --figure NAME)",
            source.name
        );
        let html = format!(
            "Figures to reproduce <span class=\"counts\">(the lab's own: <code>cargo run -p {} \
             -- --figure NAME</code>)</span>",
            escape(&source.name)
        );
        blocks.extend(sheet::figure_grid(page, None, &html, &text, 4, |shot| {
            (
                format!(
                    "<b>{}</b> {} <code>--figure {}</code>",
                    escape(&shot.title),
                    escape(&shot.caption),
                    escape(&shot.name)
                ),
                format!("{} {} --figure {}", shot.title, shot.caption, shot.name),
            )
        }));
    }
    blocks.extend(shader_blocks(page, &lines));
    blocks
}

/// Questions from what the repository says of the step: its summary, its figures and
/// the uniforms its shader starts to read.
fn questions(page: &StepPage) -> Block {
    let source = &page.source;
    let mut items = vec![format!(
        "The section in one line: {} Which lines of the shader make this, and what does \
         each compute?",
        source.summary
    )];
    let new: Vec<&str> = (page.uniforms.iter())
        .filter(|u| u.new)
        .map(|u| u.name.as_str())
        .collect();
    if !new.is_empty() {
        items.push(format!(
            "The shader starts to read {}: what does each hold, and in which space?",
            new.join(", ")
        ));
    }
    let figures: Vec<&str> = (page.figure_rows.iter().flatten())
        .map(|shot| shot.title.as_str())
        .collect();
    match figures.len() {
        0 => {}
        1 => items.push(format!(
            "Make your shader show the figure below, “{}”: what do you see, and why?",
            figures[0]
        )),
        n => items.push(format!(
            "Make your shader show each of the {n} figures below, from “{}” to “{}”: what \
             does each show, and why? Where two stand side by side, what makes them differ?",
            figures[0],
            figures[n - 1]
        )),
    }
    let mut html = String::from(
        "<div class=\"blk\"><h3>Questions</h3>\n<ol style=\"margin: 0; padding-left: 5mm\">\n",
    );
    let mut height = H3_MM;
    for item in &items {
        let _ = writeln!(html, "<li class=\"note\">{}</li>", escape(item));
        height += layout::NOTE.height(item, CONTENT_WIDTH_MM - 5.0);
    }
    html.push_str("</ol></div>\n");
    Block::new(html, height, "the questions")
}

/// The shader with its blanks, in blocks of whole paragraphs.
fn shader_blocks(page: &StepPage, lines: &[Line]) -> Vec<Block> {
    let name = page.source.shader_name();
    let from = match page.source.number {
        0 | 1 => "the template".to_string(),
        n => format!("step {}'s shader", n - 1),
    };
    let heading = format!("Your shader: {name}, this step's new lines left blank");
    let heading_html = format!(
        "<h3>Your shader: <code>{}</code>, this step's new lines left blank</h3>\n",
        escape(&name)
    );
    let mut chunks: Vec<&[Line]> = Vec::new();
    let mut start = 0;
    for (i, line) in lines.iter().enumerate() {
        let empty = match line {
            Line::Shown(text) | Line::New(text) => text.trim().is_empty(),
            Line::Skipped(_) => true,
            Line::Blank { .. } => false,
        };
        if empty && i + 1 - start >= 8 {
            chunks.push(&lines[start..=i]);
            start = i + 1;
        }
    }
    if start < lines.len() {
        chunks.push(&lines[start..]);
    }
    let count = chunks.len();
    let width = CONTENT_WIDTH_MM - 3.5;
    chunks
        .iter()
        .enumerate()
        .map(|(i, chunk)| {
            let mut html = String::from("<div class=\"blk\">");
            let mut height = 1.3;
            if i == 0 {
                html.push_str(&heading_html);
                height += H3_MM * heading_lines(&heading) as f64;
            }
            html.push_str("<pre class=\"code\">");
            for line in chunk.iter() {
                match line {
                    Line::Skipped(count) => {
                        let text = format!("… {count} lines as in {from} …");
                        let _ = write!(html, "<span class=\"line hunk\">{}\n</span>", escape(&text));
                        height += CODE.height(&text, width);
                    }
                    Line::Shown(text) | Line::New(text) => {
                        let _ = write!(
                            html,
                            "<span class=\"line\">{}\n</span>",
                            highlight_line(text, Language::Glsl)
                        );
                        height += CODE.height(text, width);
                    }
                    Line::Blank { indent, number } => {
                        let _ = write!(
                            html,
                            "<span class=\"line blank\">{indent}<span class=\"cm\">({number})</span>\n</span>"
                        );
                        height += BLANK_MM;
                    }
                }
            }
            html.push_str("</pre></div>\n");
            let what = if count == 1 {
                "the shader".to_string()
            } else {
                format!("the shader, part {} of {count}", i + 1)
            };
            Block::new(html, height, what)
        })
        .collect()
}

#[cfg(test)]
mod unit_tests {
    use super::*;

    #[test]
    fn new_code_lines_are_blanks_and_new_comments_stay() {
        let start = "void main()\n{\n    a = 1;\n}\n";
        let shader = "void main()\n{\n    // the new term\n    b = 2;\n\n    a = b;\n}\n";
        let lines = with_blanks(start, shader);
        let blank = |number| Line::Blank {
            indent: "    ".into(),
            number,
        };
        assert_eq!(
            lines,
            [
                Line::Shown("void main()".into()),
                Line::Shown("{".into()),
                Line::New("    // the new term".into()),
                blank(1),
                Line::New("".into()),
                blank(2),
                Line::Shown("}".into()),
            ]
        );
    }

    #[test]
    fn unchanged_lines_far_from_a_change_are_skipped() {
        let start: String = (1..=20).map(|i| format!("line{i};\n")).collect();
        let shader = start.replace("line10;\n", "line10;\nnew();\n");
        let lines = with_blanks(&start, &shader);
        assert_eq!(lines[0], Line::Skipped(7));
        assert_eq!(lines[1], Line::Shown("line8;".into()));
        assert!(lines.contains(&Line::Blank {
            indent: String::new(),
            number: 1
        }));
        assert_eq!(lines.last(), Some(&Line::Skipped(7)));
        assert_eq!(lines.len(), 1 + 3 + 1 + 3 + 1);
    }
}
