//! The parts both editions' step sheets share: the heading, the default view and what
//! changed on screen, the lab's figures and the exercise.

use std::fmt::Write as _;

use crate::code::heading_lines;
use crate::highlight::escape;
use crate::layout::{self, Block, Edition, Font, CONTENT_WIDTH_MM, H3_MM};
use crate::model::{FigureShot, StepPage};
use crate::pieces::{cell_width, figure, row};

/// The step's heading: the kicker, the title and the summary.
pub fn header_block(page: &StepPage, step_count: usize, edition: Edition) -> Block {
    let source = &page.source;
    let kicker = format!(
        "Step {} of {step_count} · {} · {}",
        source.number,
        source.name,
        edition.name()
    );
    let html = format!(
        "<div class=\"blk\"><p class=\"kicker\">Step {number} of {step_count} · <code>{name}</code> · {edition}</p>\n\
         <h2>{title}</h2>\n<p class=\"summary\">{summary}</p></div>\n",
        number = source.number,
        name = escape(&source.name),
        edition = edition.name(),
        title = escape(&source.title),
        summary = escape(&source.summary),
    );
    let h2 = Font {
        size_pt: 15.0 * 1.1,
        line_pt: 18.0,
        mono: false,
    };
    let summary = Font {
        size_pt: 10.0,
        line_pt: 13.0,
        mono: false,
    };
    let height = layout::NOTE.height(&kicker, CONTENT_WIDTH_MM)
        + h2.height(&source.title, CONTENT_WIDTH_MM)
        + summary.height(&source.summary, CONTENT_WIDTH_MM);
    Block::new(html, height, "the step's heading")
}

/// "What changed on screen" as a figure `width` mm wide with its legend, for a row.
pub fn change_cell(page: &StepPage, width: f64) -> Option<(String, f64)> {
    let change = page.change.as_ref()?;
    let caption = format!(
        "What changed on screen since step {}: {}",
        page.source.number - 1,
        crate::colour_map::scale()
    );
    let legend = crate::colour_map::legend_html();
    let (html, height) = figure(
        change,
        &caption,
        &format!("{legend}{}", escape(&caption)),
        &caption,
        width,
        width * 2.0 / 3.0,
        "",
    );
    // The legend's row: 3.2 mm and its margin.
    Some((html, height + 4.0))
}

/// The figures, `per_row` a row, each comparison (a chain of `beside`) kept together on a
/// row where it fits; a block per row, the first with the heading.
pub fn figure_grid(
    page: &StepPage,
    extra: Option<FigureShot>,
    heading_html: &str,
    heading_text: &str,
    per_row: usize,
    caption: impl Fn(&FigureShot) -> (String, String),
) -> Vec<Block> {
    let width = cell_width(per_row);
    let mut chains: Vec<Vec<FigureShot>> = Vec::new();
    if let Some(shot) = extra {
        chains.push(vec![shot]);
    }
    chains.extend(page.figure_rows.iter().cloned());
    let mut rows: Vec<Vec<FigureShot>> = Vec::new();
    for chain in chains {
        for piece in chain.chunks(per_row) {
            match rows.last_mut() {
                Some(last) if last.len() + piece.len() <= per_row => last.extend_from_slice(piece),
                _ => rows.push(piece.to_vec()),
            }
        }
    }
    let count = rows.len();
    rows.iter()
        .enumerate()
        .map(|(i, shots)| {
            let cells: Vec<(String, f64)> = shots
                .iter()
                .map(|shot| {
                    let (html, text) = caption(shot);
                    figure(
                        &shot.image,
                        &shot.title,
                        &html,
                        &text,
                        width,
                        width * 2.0 / 3.0,
                        "",
                    )
                })
                .collect();
            let (row_html, row_height) = row(&cells);
            let (head, head_height) = if i == 0 {
                (
                    format!("<h3>{heading_html}</h3>\n"),
                    H3_MM * heading_lines(heading_text) as f64,
                )
            } else {
                (String::new(), 0.0)
            };
            let names: Vec<&str> = shots.iter().map(|s| s.name.as_str()).collect();
            Block::new(
                format!("<div class=\"blk\">{head}{row_html}</div>\n"),
                head_height + row_height,
                format!(
                    "the figures {} (row {} of {count})",
                    names.join(", "),
                    i + 1
                ),
            )
        })
        .collect()
}

/// How to do the step as an exercise: (HTML, plain text).
pub fn exercise(page: &StepPage) -> (String, String) {
    let source = &page.source;
    let start = match source.number {
        1 => "the lab's template shader".to_string(),
        n => format!("step {}'s shader", n - 1),
    };
    let name = &source.name;
    let mut text = String::new();
    let _ = write!(
        text,
        "Exercise: cargo run -p {name} -- --exercise opens exercises/{name}.glsl (made from \
         {start}) and checks each save against the step's own shader; cargo run -p {name} \
         -- --check FILE checks a file."
    );
    let mut html = escape(&text);
    for command in [
        format!("cargo run -p {name} -- --exercise"),
        format!("exercises/{name}.glsl"),
        format!("cargo run -p {name} -- --check FILE"),
    ] {
        html = html.replacen(&command, &format!("<code>{command}</code>"), 1);
    }
    html = html.replacen("Exercise:", "<b>Exercise:</b>", 1);
    (html, text)
}
