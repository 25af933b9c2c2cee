//! The handout as one self-contained HTML page: inline CSS, no scripts, images by
//! relative links, so it opens offline from file:// and prints a cover page and each
//! step on one sheet ([`crate::layout`] decides the pages).

use std::fmt::Write as _;

use crate::highlight::escape;
use crate::layout::{self, Block, Edition, Pages, Paper, CONTENT_WIDTH_MM};
use crate::model::{Handout, Overflow, StepPage};

/// Light colours only: the page is meant to be printed. Every size that decides a
/// page's height is fixed here, in points or millimetres, and mirrored in
/// [`crate::layout`]'s fonts and the blocks' estimates.
const STYLE: &str = r#"
* { -webkit-print-color-adjust: exact; print-color-adjust: exact; box-sizing: border-box; }
body { font: 8.5pt/11pt "DejaVu Sans", "Helvetica Neue", Arial, sans-serif; color: #1f2328;
       background: #fff; margin: 0 auto; width: 186mm; }
@media screen { body { padding: 6mm 0; } section { border-bottom: 1px solid #d0d7de; padding-bottom: 6mm; margin-bottom: 6mm; }
                .pb { border-top: 1px dashed #d0d7de; padding-top: 2mm; } }
section { break-before: page; page-break-before: always; }
section.cover { break-before: auto; page-break-before: auto; }
.blk { break-inside: avoid; page-break-inside: avoid; margin: 0 0 1.5mm; }
.pb { break-before: page; page-break-before: always; }
h1 { font-size: 22pt; line-height: 26pt; margin: 0 0 2mm; }
h2 { font-size: 15pt; line-height: 18pt; margin: 0; }
h3 { font-size: 10pt; line-height: 12pt; margin: 0 0 1mm; color: #24292f; }
h3 .counts { font-weight: normal; color: #57606a; font-size: 8pt; }
p { margin: 0; }
code, pre { font-family: "DejaVu Sans Mono", Menlo, Consolas, monospace; }
code { font-size: 1em; }
.kicker, .note { font-size: 8pt; line-height: 10pt; color: #424a53; }
.summary { font-size: 10pt; line-height: 13pt; font-style: italic; }
.row { display: flex; gap: 3mm; align-items: flex-start; }
figure { margin: 0; flex: none; position: relative; }
figure img { display: block; border: 0.25mm solid #8c959f; }
figcaption { font-size: 6.5pt; line-height: 8pt; color: #424a53; margin-top: 0.8mm; }
figcaption b { color: #1f2328; }
figure svg { position: absolute; left: 0; top: 0; }
pre.code { font-size: 6.5pt; line-height: 7.5pt; margin: 0; padding: 0.4mm 0;
           border: 0.25mm solid #8c959f; white-space: pre-wrap; overflow-wrap: anywhere; }
pre.code span.line { display: block; padding: 0 1.5mm; }
pre.code .mark { font-weight: bold; }
.line.add { background: #e6ffec; }
.line.del { background: #ffebe9; text-decoration: line-through; text-decoration-color: #cf222e; }
.line.hunk { background: #ddf4ff; color: #0550ae; }
.line.file { color: #57606a; font-weight: bold; }
.line.blank { height: 5.5mm; border-bottom: 0.3mm solid #57606a; color: #57606a; }
.kw { color: #8250df; font-weight: bold; }
.ty { color: #0550ae; }
.cm { color: #57606a; font-style: italic; }
.nu { color: #953800; }
.pp { color: #116329; }
.st { color: #0a3069; }
ul.uniforms { list-style: none; padding: 0; margin: 0; font-size: 6.5pt; line-height: 7.5pt; }
ul.uniforms li { white-space: nowrap; padding: 0 1mm; }
ul.uniforms li.new { background: #e6ffec; font-weight: bold; }
.contents { display: flex; flex-wrap: wrap; gap: 3mm; }
.contents a { color: inherit; text-decoration: none; display: block; }
.legend { display: flex; align-items: center; gap: 0; margin-top: 0.8mm; font-size: 6.5pt; line-height: 3.2mm; }
.legend span { width: 9mm; height: 3.2mm; text-align: center; font-family: "DejaVu Sans Mono", monospace; }
.legend b { margin-left: 1.5mm; font-weight: normal; color: #424a53; }
table.terms { border-collapse: collapse; font-size: 6.5pt; line-height: 7.5pt; flex: none; }
table.terms td { padding: 0 1.2mm; white-space: nowrap; }
table.terms tr.input td { color: #57606a; }
.swatch { display: inline-block; width: 2mm; height: 2mm; border: 0.25mm solid #57606a;
          vertical-align: middle; margin-right: 1mm; }
table.keys { border-collapse: collapse; font-size: 8pt; line-height: 10pt; margin: 0 0 1mm; }
table.keys th { text-align: left; font-weight: bold; }
table.keys td, table.keys th { padding: 0; vertical-align: top; }
table.keys td:first-child, table.keys th:first-child { width: 28mm; white-space: nowrap; }
table.keys kbd { font: inherit; }
table.keys + p.note { margin-bottom: 2mm; }
.overflow { border: 0.5mm solid #000; padding: 1mm 1.5mm; }
.mistake pre.code { border-width: 0 0 0 0.8mm; }
"#;

/// The whole `index.html`.
pub fn document(handout: &Handout) -> String {
    render(handout).0
}

/// The page and what had to be left out of it, step by step.
pub fn render(handout: &Handout) -> (String, Vec<Overflow>) {
    let mut html = String::new();
    html.push_str("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n");
    let _ = write!(
        html,
        "<title>Shading Lab — course handout, {}</title>\n<style>\n@page {{ size: {}; margin: {}mm; }}",
        handout.edition.name(),
        handout.paper.css(),
        layout::MARGIN_MM
    );
    html.push_str(STYLE);
    html.push_str("</style>\n</head>\n<body>\n");
    crate::cover::cover(&mut html, handout);
    let mut overflows = Vec::new();
    for (index, page) in handout.pages.iter().enumerate() {
        let count = handout.pages.len();
        let blocks = match handout.edition {
            Edition::Teacher => crate::teacher::blocks(page, count),
            Edition::Student => {
                let previous = index
                    .checked_sub(1)
                    .map(|i| handout.pages[i].source.shader.as_str());
                crate::student::blocks(page, count, previous)
            }
        };
        let paginate = |blocks: Vec<Block>| {
            layout::paginate(
                blocks,
                handout.paper.content_height(),
                &continued(page, handout.edition),
                |left_out| notice(page, handout.paper, left_out),
            )
        };
        let mut pages = paginate(blocks.clone());
        // A sheet the trade table would overflow gets its one-line pointer instead.
        if let (false, Some(shorter)) = (pages.left_out.is_empty(), crate::trades::shorter(&blocks))
        {
            let again = paginate(shorter);
            if again.left_out.is_empty() {
                pages = again;
            }
        }
        if !pages.left_out.is_empty() {
            overflows.push(Overflow {
                step: page.source.name.clone(),
                left_out: pages.left_out.clone(),
            });
        }
        step_section(&mut html, page, &pages);
    }
    html.push_str("</body>\n</html>\n");
    (html, overflows)
}

fn step_section(html: &mut String, page: &StepPage, pages: &Pages) {
    let _ = writeln!(
        html,
        "<section class=\"step\" id=\"{}\">",
        escape(&page.source.name)
    );
    for block in &pages.front {
        html.push_str(&block.html);
    }
    for (i, block) in pages.back.iter().enumerate() {
        if i == 0 {
            // The back page begins here, at a page break of its own.
            html.push_str("<div class=\"pb\"></div>\n");
        }
        html.push_str(&block.html);
    }
    html.push_str("</section>\n");
}

/// The running head of a step's back page.
fn continued(page: &StepPage, edition: Edition) -> Block {
    let text = format!(
        "Step {} · {} (continued, back of the sheet) · {}",
        page.source.number,
        page.source.title,
        edition.name()
    );
    let html = format!(
        "<div class=\"blk\"><p class=\"kicker\">{}</p></div>\n",
        escape(&text)
    );
    Block::new(
        html,
        layout::NOTE.height(&text, CONTENT_WIDTH_MM),
        "the running head",
    )
}

/// The note that replaces what does not fit on the step's sheet.
fn notice(page: &StepPage, paper: Paper, left_out: &[String]) -> Block {
    const LISTED: usize = 6;
    let mut what = left_out
        .iter()
        .take(LISTED)
        .cloned()
        .collect::<Vec<_>>()
        .join("; ");
    if left_out.len() > LISTED {
        let _ = write!(what, "; and {} more", left_out.len() - LISTED);
    }
    let number = page.source.number;
    let diff = match number {
        0 | 1 => "cargo run -p handout -- diff 1 2".to_string(),
        n => format!("cargo run -p handout -- diff {} {n}", n - 1),
    };
    let text = format!(
        "Step {number} ({}) is more than one sheet on {}, so this is left out: {what}. \
         {diff} prints the step's diffs in full, and the step's files have the rest.",
        page.source.name,
        paper.name()
    );
    let html = format!(
        "<div class=\"blk overflow\"><p><b>Does not fit.</b> {}</p></div>\n",
        escape(&text).replacen(&diff, &format!("<code>{diff}</code>"), 1)
    );
    let text = format!("Does not fit. {text}");
    // The border and padding: 3 mm.
    let height = layout::TEXT.height(&text, CONTENT_WIDTH_MM - 4.0) + 3.0;
    Block::new(html, height, "the note")
}
