//! The handout as one self-contained HTML page: inline CSS, no scripts, images by
//! relative links, so it opens offline from file:// and prints one step per A4 page.

use std::fmt::Write as _;

use crate::diff::{FileDiff, LineKind};
use crate::highlight::{escape, highlight_line, Language};
use crate::{Handout, StepPage};

/// Light colours only: the page is meant to be printed.
const STYLE: &str = r#"
@page { size: A4; margin: 12mm 12mm 13mm; }
* { -webkit-print-color-adjust: exact; print-color-adjust: exact; box-sizing: border-box; }
body { font: 10pt/1.4 "DejaVu Sans", "Helvetica Neue", Arial, sans-serif; color: #1f2328;
       background: #fff; margin: 0 auto; max-width: 186mm; padding: 6mm 0; }
@media print { body { max-width: none; padding: 0; } }
section { break-after: page; page-break-after: always; }
section:last-child { break-after: auto; page-break-after: auto; }
@media screen { section { border-bottom: 1px solid #d0d7de; padding-bottom: 6mm; margin-bottom: 6mm; } }
h1 { font-size: 22pt; margin: 0 0 2mm; }
h2 { font-size: 15pt; margin: 0; }
h3 { font-size: 10.5pt; margin: 4mm 0 1.5mm; color: #24292f; }
h3 .counts { font-weight: normal; color: #57606a; font-size: 9pt; }
code, pre { font-family: "DejaVu Sans Mono", Menlo, Consolas, monospace; }
p { margin: 1mm 0 2mm; }
.kicker { color: #57606a; font-size: 9pt; margin: 0 0 1mm; }
.summary { font-size: 11.5pt; font-style: italic; margin: 1mm 0 3mm; }
.note { color: #57606a; font-size: 9pt; }
.top { display: flex; gap: 5mm; align-items: flex-start; }
.figures { display: flex; gap: 3mm; flex: 1 1 0; }
figure { margin: 0; flex: 1 1 0; }
aside { flex: 0 0 60mm; }
aside h3 { margin-top: 0; }
figure img { display: block; width: 100%; height: auto; border: 1px solid #d0d7de; }
figcaption { font-size: 8.5pt; color: #57606a; margin-top: 0.8mm; }
pre.code { font-size: 7.6pt; line-height: 1.3; margin: 0; padding: 1.5mm 0;
           border: 1px solid #d0d7de; border-radius: 2px; white-space: pre-wrap;
           overflow-wrap: anywhere; break-inside: avoid; }
pre.code span.line { display: block; padding: 0 2mm; }
.line.add { background: #e6ffec; }
.line.del { background: #ffebe9; }
.line.hunk { background: #ddf4ff; color: #0550ae; }
.line.file { color: #57606a; font-weight: bold; }
.kw { color: #8250df; font-weight: bold; }
.ty { color: #0550ae; }
.cm { color: #6e7781; font-style: italic; }
.nu { color: #953800; }
.pp { color: #116329; }
.st { color: #0a3069; }
h3 { break-after: avoid; page-break-after: avoid; }
ul.uniforms { list-style: none; padding: 0; margin: 0; font-size: 7.6pt; line-height: 1.45; }
ul.uniforms li { white-space: nowrap; padding: 0 1mm; }
ul.uniforms li.new { background: #e6ffec; }
.contents { display: grid; grid-template-columns: repeat(3, 1fr); gap: 4mm; margin-top: 4mm; }
.contents a { color: inherit; text-decoration: none; font-size: 8.5pt; }
.contents img { display: block; width: 100%; height: auto; border: 1px solid #d0d7de; }
.contents b { display: block; margin-top: 0.8mm; }
.figrow { display: flex; gap: 3mm; margin-bottom: 2mm; break-inside: avoid; page-break-inside: avoid; }
.figrow figure { flex: 0 1 calc((100% - 6mm) / 3); }
.figrow figcaption b { color: #1f2328; }
.pixel { display: flex; gap: 4mm; align-items: flex-start; break-inside: avoid; page-break-inside: avoid; }
.pixel figure { flex: 0 0 70mm; position: relative; }
.pixel svg { position: absolute; left: 0; top: 0; width: 100%; height: auto; }
table.terms { border-collapse: collapse; font-size: 7.6pt; line-height: 1.35; }
table.terms td { padding: 0 1.5mm; white-space: nowrap; }
table.terms tr.input td { color: #57606a; }
.swatch { display: inline-block; width: 3.2mm; height: 3.2mm; border: 1px solid #8c959f;
          vertical-align: middle; }
"#;

/// The whole `index.html`.
pub fn document(handout: &Handout) -> String {
    let mut html = String::new();
    html.push_str("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n");
    html.push_str("<title>Shading Lab — course handout</title>\n<style>");
    html.push_str(STYLE);
    html.push_str("</style>\n</head>\n<body>\n");
    cover(&mut html, handout);
    for page in &handout.pages {
        step_page(&mut html, page, handout.pages.len());
    }
    html.push_str("</body>\n</html>\n");
    html
}

fn cover(html: &mut String, handout: &Handout) {
    let size = format!("{}×{}", handout.size.width, handout.size.height);
    let closeup = match &handout.closeup {
        Some(path) => format!(
            ", and a close-up with the settings in <code>{}</code>",
            escape(&file_name(path))
        ),
        None => String::new(),
    };
    let renderer = if handout.renderer.is_empty() {
        String::new()
    } else {
        format!(" by {}", escape(&handout.renderer))
    };
    let _ = write!(
        html,
        "<section class=\"cover\">\n<h1>Shading Lab</h1>\n\
         <p class=\"summary\">Real-time shading in nine steps: Rust and OpenGL 3.3 core.</p>\n\
         <p>One page per step: the lab section it covers, the shader ball rendered with it, \
         the change to the fragment shader since the previous step (as <code>diff -u</code> \
         shows it), the change to the Rust setup where there is one, the uniforms the \
         shader reads, and one pixel's quantities, term by term.</p>\n\
         <p class=\"note\">Made by <code>cargo run -p handout</code> from the step crates' \
         files. Images: the default view at {size}{closeup}, rendered headless{renderer}. \
         To see one change in a terminal: <code>cargo run -p handout -- diff 4 5</code>.</p>\n\
         <p class=\"note\">Exercises: <code>cargo run -p step05_specular -- --exercise</code> \
         starts step 5 from step 4's shader in <code>exercises/</code> and checks each save \
         against the step's own shader, naming the mistake it looks like; a teacher grades \
         a class with <code>cargo run -p handout -- grade DIR</code> (see the README).</p>\n\
         <div class=\"contents\">\n"
    );
    for page in &handout.pages {
        let source = &page.source;
        let _ = write!(html, "<a href=\"#{}\">", escape(&source.name));
        if let Some(image) = page.images.first() {
            let _ = write!(
                html,
                "<img src=\"{}\" width=\"{}\" height=\"{}\" alt=\"{}\">",
                escape(&image.file),
                image.width,
                image.height,
                escape(&source.name)
            );
        }
        let _ = writeln!(
            html,
            "<b>{}</b>{}</a>",
            escape(&source.title),
            escape(&source.summary)
        );
    }
    html.push_str("</div>\n</section>\n");
}

fn step_page(html: &mut String, page: &StepPage, step_count: usize) {
    let source = &page.source;
    let _ = write!(
        html,
        "<section class=\"step\" id=\"{name}\">\n\
         <p class=\"kicker\">Step {number} of {step_count} · <code>{name}</code></p>\n\
         <h2>{title}</h2>\n<p class=\"summary\">{summary}</p>\n\
         <div class=\"top\">\n<div class=\"figures\">\n",
        name = escape(&source.name),
        number = source.number,
        title = escape(&source.title),
        summary = escape(&source.summary),
    );
    for image in &page.images {
        let _ = writeln!(
            html,
            "<figure><img src=\"{file}\" width=\"{w}\" height=\"{h}\" alt=\"{name}, {caption}\">\
             <figcaption>{caption}</figcaption></figure>",
            file = escape(&image.file),
            w = image.width,
            h = image.height,
            name = escape(&source.name),
            caption = escape(&image.caption),
        );
    }
    html.push_str("</div>\n");
    uniform_list(html, page);
    html.push_str("</div>\n");
    lab_figures(html, page);
    crate::pixel::html(html, page);
    exercise_note(html, source);

    match &page.diff {
        None => {
            let _ = writeln!(
                html,
                "<h3>The fragment shader: <code>{}</code></h3>",
                escape(&source.shader_name())
            );
            listing(html, &source.shader, Language::Glsl);
            html.push_str(
                "<p class=\"note\">The Rust side of the first step only names the step \
                 and its shader.</p>\n",
            );
        }
        Some(diff) => {
            let previous = source.number - 1;
            diff_block(
                html,
                &format!("Fragment shader since step {previous}"),
                &diff.shader,
            );
            if diff.rust_setup_changes {
                diff_block(
                    html,
                    &format!("Rust setup since step {previous}"),
                    &diff.rust,
                );
            } else {
                let _ = writeln!(
                    html,
                    "<p class=\"note\">Rust setup: unchanged (<code>{}</code> differs from \
                     step {previous}'s only in the doc line and the step's names).</p>",
                    escape(&source.lib_rs_name())
                );
            }
        }
    }
    html.push_str("</section>\n");
}

/// How to do the step as an exercise, and the mistakes its check can first name here.
fn exercise_note(html: &mut String, source: &crate::source::StepSource) {
    let start = match source.number {
        1 => "the lab's template shader".to_string(),
        n => format!("step {}'s shader", n - 1),
    };
    let _ = write!(
        html,
        "<p class=\"note\"><b>Exercise:</b> <code>cargo run -p {name} -- --exercise</code> \
         opens <code>exercises/{name}.glsl</code> (made from {start}) and checks each save; \
         <code>cargo run -p {name} -- --check FILE</code> checks a file.",
        name = escape(&source.name),
    );
    let mistakes = common::exercise::mistakes::own(&source.crate_dir).unwrap_or_default();
    if !mistakes.is_empty() {
        html.push_str(" From this step on, the check recognises these mistakes:");
        for (i, mistake) in mistakes.iter().enumerate() {
            let separator = if i == 0 { " " } else { "; " };
            let _ = write!(
                html,
                "{separator}{} (§{})",
                escape(&mistake.title),
                escape(&mistake.section)
            );
        }
        html.push('.');
    }
    html.push_str("</p>\n");
}

/// What changed on screen since the previous step, and the lab's figures for the step,
/// each comparison on a row of its own.
fn lab_figures(html: &mut String, page: &StepPage) {
    let figure = |html: &mut String, image: &crate::Image, caption: &str| {
        let _ = writeln!(
            html,
            "<figure><img src=\"{file}\" width=\"{w}\" height=\"{h}\" alt=\"{alt}\">\
             <figcaption>{caption}</figcaption></figure>",
            file = escape(&image.file),
            w = image.width,
            h = image.height,
            alt = escape(&image.caption),
        );
    };
    if let Some(change) = &page.change {
        html.push_str("<h3>What changed on screen</h3>\n<div class=\"figrow\">\n");
        figure(html, change, &escape(&change.caption));
        html.push_str("</div>\n");
    }
    if page.figure_rows.is_empty() {
        return;
    }
    let _ = writeln!(
        html,
        "<h3>The lab's figures <span class=\"counts\">(see one with <code>cargo run -p {} \
         -- --figure NAME</code>, or the panel's Figure combo)</span></h3>",
        escape(&page.source.name)
    );
    for row in &page.figure_rows {
        html.push_str("<div class=\"figrow\">\n");
        for shot in row {
            let caption = format!(
                "<b>{}</b> {} <code>{}</code>",
                escape(&shot.title),
                escape(&shot.caption),
                escape(&shot.name)
            );
            figure(html, &shot.image, &caption);
        }
        html.push_str("</div>\n");
    }
}

fn diff_block(html: &mut String, heading: &str, diff: &FileDiff) {
    let (added, removed) = diff.counts();
    let _ = writeln!(
        html,
        "<h3>{} <span class=\"counts\">+{added} −{removed}</span></h3>",
        escape(heading)
    );
    if diff.is_empty() {
        let _ = writeln!(
            html,
            "<p class=\"note\">No change: <code>{}</code> and <code>{}</code> are the same.</p>",
            escape(&diff.old_name),
            escape(&diff.new_name)
        );
        return;
    }
    let language = language_of(&diff.new_name);
    html.push_str("<pre class=\"code diff\">");
    for (kind, line) in diff.lines() {
        let class = match kind {
            LineKind::FileHeader => "file",
            LineKind::Hunk => "hunk",
            LineKind::Added => "add",
            LineKind::Removed => "del",
            LineKind::Context | LineKind::Note => "ctx",
        };
        let _ = write!(html, "<span class=\"line {class}\">");
        match kind {
            LineKind::Added | LineKind::Removed | LineKind::Context if !line.is_empty() => {
                // The first character is diff's marker; the rest is code.
                html.push_str(&escape(&line[..1]));
                html.push_str(&highlight_line(&line[1..], language));
            }
            _ => html.push_str(&escape(line)),
        }
        html.push_str("\n</span>");
    }
    html.push_str("</pre>\n");
}

fn listing(html: &mut String, text: &str, language: Language) {
    html.push_str("<pre class=\"code\">");
    for line in text.lines() {
        let _ = write!(
            html,
            "<span class=\"line\">{}\n</span>",
            highlight_line(line, language)
        );
    }
    html.push_str("</pre>\n");
}

fn uniform_list(html: &mut String, page: &StepPage) {
    html.push_str("<aside>\n<h3>Uniforms the shader reads</h3>\n");
    if page.uniforms.is_empty() {
        html.push_str("<p class=\"note\">None.</p>\n</aside>\n");
        return;
    }
    html.push_str("<ul class=\"uniforms\">\n");
    let mut any_new = false;
    for uniform in &page.uniforms {
        // Like a diff: a `+` marks what the previous step's shader did not read.
        let new = uniform.new;
        any_new |= new;
        let _ = writeln!(
            html,
            "<li{}><code>{} <span class=\"ty\">{}</span> {}</code></li>",
            if new { " class=\"new\"" } else { "" },
            if new { "+" } else { "&nbsp;" },
            escape(&uniform.glsl_type),
            escape(&uniform.name)
        );
    }
    html.push_str("</ul>\n");
    if any_new {
        html.push_str("<p class=\"note\">+ new in this step</p>\n");
    }
    html.push_str("</aside>\n");
}

pub fn language_of(file: &str) -> Language {
    if file.ends_with(".rs") {
        Language::Rust
    } else {
        Language::Glsl
    }
}

fn file_name(path: &std::path::Path) -> String {
    path.file_name()
        .map(|name| name.to_string_lossy().into_owned())
        .unwrap_or_else(|| path.display().to_string())
}
