//! Code on the printed page: listings and diffs as blocks that never split, each
//! `<pre>` with its estimated height (see [`crate::layout`]).

use std::fmt::Write as _;

use crate::diff::{FileDiff, LineKind};
use crate::highlight::{escape, highlight_line, Language};
use crate::layout::{self, Block, Font, CONTENT_WIDTH_MM};

/// A `<pre>` of lines already in HTML, whose plain texts are `plain`; its HTML and height.
pub fn pre(lines: &[(&str, String)], plain: &[&str], width: f64) -> (String, f64) {
    let mut html = String::from("<pre class=\"code\">");
    for (class, line) in lines {
        let _ = write!(html, "<span class=\"line {class}\">{line}\n</span>");
    }
    html.push_str("</pre>\n");
    // The padding (1.5 mm a side, 0.4 mm above and below) and the borders.
    let height = layout::CODE.code_height(plain, width - 3.5) + 1.3;
    (html, height)
}

/// A diff as blocks: one per hunk, the first with the heading and the file names.
pub fn diff_blocks(heading: &str, diff: &FileDiff, what: &str) -> Vec<Block> {
    let (added, removed) = diff.counts();
    let heading_html = format!(
        "<h3>{} <span class=\"counts\">+{added} −{removed} lines</span></h3>\n",
        escape(heading)
    );
    let heading_text = format!("{heading} +{added} −{removed} lines");
    let heading_height = layout::H3_MM * heading_lines(&heading_text) as f64;
    if diff.is_empty() {
        let text = format!(
            "No change: {} and {} are the same.",
            diff.old_name, diff.new_name
        );
        let html = format!(
            "<div class=\"blk\">{heading_html}<p class=\"note\">{}</p></div>\n",
            escape(&text)
        );
        let height = heading_height + layout::NOTE.height(&text, CONTENT_WIDTH_MM);
        return vec![Block::new(html, height, what.to_string())];
    }
    let language = language_of(&diff.new_name);
    // Each hunk with its `@@` line; the file names go with the first.
    let mut hunks: Vec<Vec<(LineKind, &str)>> = vec![Vec::new()];
    for (kind, line) in diff.lines() {
        let current = hunks.last().map_or(&[][..], Vec::as_slice);
        if kind == LineKind::Hunk && !only_headers(current) {
            hunks.push(Vec::new());
        }
        if let Some(last) = hunks.last_mut() {
            last.push((kind, line));
        }
    }
    let count = hunks.len();
    hunks
        .iter()
        .enumerate()
        .map(|(i, hunk)| {
            let lines: Vec<(&str, String)> = hunk
                .iter()
                .map(|&(k, l)| diff_line(k, l, language))
                .collect();
            let plain: Vec<&str> = hunk.iter().map(|&(_, l)| l).collect();
            let (pre_html, pre_height) = pre(&lines, &plain, CONTENT_WIDTH_MM);
            let (head, head_height) = if i == 0 {
                (heading_html.as_str(), heading_height)
            } else {
                ("", 0.0)
            };
            let part = if count == 1 {
                what.to_string()
            } else {
                format!("{what}, hunk {} of {count}", i + 1)
            };
            Block::new(
                format!("<div class=\"blk\">{head}{pre_html}</div>\n"),
                head_height + pre_height,
                part,
            )
        })
        .collect()
}

fn only_headers(lines: &[(LineKind, &str)]) -> bool {
    lines.iter().all(|(kind, _)| *kind == LineKind::FileHeader)
}

/// The lines an `h3` of this text takes across the page.
pub fn heading_lines(text: &str) -> usize {
    Font {
        size_pt: 10.0 * 1.1,
        line_pt: 12.0,
        mono: false,
    }
    .lines(text, CONTENT_WIDTH_MM)
}

fn diff_line(kind: LineKind, line: &str, language: Language) -> (&'static str, String) {
    let class = match kind {
        LineKind::FileHeader => "file",
        LineKind::Hunk => "hunk",
        LineKind::Added => "add",
        LineKind::Removed => "del",
        LineKind::Context | LineKind::Note => "ctx",
    };
    let html = match kind {
        LineKind::Added | LineKind::Removed | LineKind::Context if !line.is_empty() => {
            // The first character is diff's marker, bold so it reads without colour.
            format!(
                "<span class=\"mark\">{}</span>{}",
                escape(&line[..1]),
                highlight_line(&line[1..], language)
            )
        }
        _ => escape(line),
    };
    (class, html)
}

/// A listing as blocks of whole paragraphs (runs of lines between blank lines), so a
/// long shader breaks between pages only where it has a blank line.
pub fn listing_blocks(
    heading_html: &str,
    heading_height: f64,
    text: &str,
    language: Language,
    what: &str,
) -> Vec<Block> {
    let lines: Vec<&str> = text.lines().collect();
    let mut chunks: Vec<&[&str]> = Vec::new();
    let mut start = 0;
    for (i, line) in lines.iter().enumerate() {
        // At least eight lines a chunk, so the listing does not become many small boxes.
        if line.trim().is_empty() && i + 1 - start >= 8 {
            chunks.push(&lines[start..=i]);
            start = i + 1;
        }
    }
    // A short tail (the end of `main`, say) stays with the paragraph before it.
    match chunks.last() {
        Some(last) if lines.len() - start < 8 => {
            let from = lines.len() - last.len() - (lines.len() - start);
            let merged = &lines[from..];
            chunks.pop();
            chunks.push(merged);
        }
        _ if start < lines.len() => chunks.push(&lines[start..]),
        _ => {}
    }
    let count = chunks.len();
    chunks
        .iter()
        .enumerate()
        .map(|(i, chunk)| {
            let html_lines: Vec<(&str, String)> = chunk
                .iter()
                .map(|l| ("ctx", highlight_line(l, language)))
                .collect();
            let (pre_html, height) = pre(&html_lines, chunk, CONTENT_WIDTH_MM);
            let (head, head_height) = if i == 0 {
                (heading_html, heading_height)
            } else {
                ("", 0.0)
            };
            let part = if count == 1 {
                what.to_string()
            } else {
                format!("{what}, part {} of {count}", i + 1)
            };
            Block::new(
                format!("<div class=\"blk\">{head}{pre_html}</div>\n"),
                head_height + height,
                part,
            )
        })
        .collect()
}

/// The language a step's file is highlighted as, by its name.
pub fn language_of(file: &str) -> Language {
    if file.ends_with(".rs") {
        Language::Rust
    } else {
        Language::Glsl
    }
}
