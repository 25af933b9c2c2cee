//! The teacher's edition of a step's sheet: the answers. The default view with the
//! pixel of the table ringed, what changed on screen, the uniforms, the lab's figures,
//! one pixel term by term, the exercise and the mistakes its check recognises, and the
//! diffs since the previous step.

use std::fmt::Write as _;

use crate::code::{diff_blocks, heading_lines, listing_blocks, pre};
use crate::highlight::{escape, Language};
use crate::layout::{self, Block, Edition, CONTENT_WIDTH_MM, H3_MM};
use crate::model::{FigureShot, Image, StepPage};
use crate::pieces::{self, figure, fit, THIRD_MM};
use crate::sheet;

pub fn blocks(page: &StepPage, step_count: usize) -> Vec<Block> {
    let mut blocks = vec![sheet::header_block(page, step_count, Edition::Teacher)];
    blocks.push(top_row(page));
    blocks.extend(crate::pixel_table::block(page));
    blocks.extend(figure_blocks(page));
    let (html, text) = sheet::exercise(page);
    blocks.push(pieces::paragraph(
        &html,
        &text,
        layout::NOTE,
        "note",
        "the exercise",
    ));
    blocks.extend(mistake_blocks(page));
    blocks.extend(crate::trades::block(page));
    blocks.extend(code_blocks(page));
    blocks
}

/// The lab's figures and the close-up, titles only: the captions are the student's
/// edition's questions.
fn figure_blocks(page: &StepPage) -> Vec<Block> {
    let source = &page.source;
    let closeup = page.images.get(1).map(|image| FigureShot {
        name: "close-up".into(),
        title: "Close-up".into(),
        caption: "The same step with the handout's --closeup settings.".into(),
        image: image.clone(),
    });
    if page.figure_rows.is_empty() && closeup.is_none() {
        return Vec::new();
    }
    let text = format!(
        "The lab's figures (see one with cargo run -p {} -- --figure NAME; their captions are in the student's edition)",
        source.name
    );
    let html = format!(
        "The lab's figures <span class=\"counts\">(see one with <code>cargo run -p {} \
         -- --figure NAME</code>; their captions are in the student's edition)</span>",
        escape(&source.name)
    );
    sheet::figure_grid(page, closeup, &html, &text, 5, |shot| {
        (
            format!(
                "<b>{}</b> <code>{}</code>",
                escape(&shot.title),
                escape(&shot.name)
            ),
            format!("{} {}", shot.title, shot.name),
        )
    })
}

/// The code: the first step's shader in full, each later step's diffs since the one
/// before (the Rust setup's only where it changed).
fn code_blocks(page: &StepPage) -> Vec<Block> {
    let source = &page.source;
    let Some(diff) = &page.diff else {
        let heading = format!("The fragment shader: {}", source.shader_name());
        let note = "The Rust side of the first step only names the step and its shader.";
        let html = format!(
            "<h3>The fragment shader: <code>{}</code></h3>\n<p class=\"note\">{note}</p>\n",
            escape(&source.shader_name())
        );
        return listing_blocks(
            &html,
            H3_MM * heading_lines(&heading) as f64 + layout::NOTE.height(note, CONTENT_WIDTH_MM),
            &source.shader,
            Language::Glsl,
            "the fragment shader",
        );
    };
    let previous = source.number - 1;
    let mut blocks = diff_blocks(
        &format!("Fragment shader since step {previous}"),
        &diff.shader,
        "the fragment shader's diff",
    );
    if diff.rust_setup_changes {
        blocks.extend(diff_blocks(
            &format!("Rust setup since step {previous}"),
            &diff.rust,
            "the Rust setup's diff",
        ));
    } else {
        let text = format!(
            "Rust setup: unchanged ({} differs from step {previous}'s only in the doc \
             line and the step's names).",
            source.lib_rs_name()
        );
        let html = escape(&text).replacen(
            &escape(&source.lib_rs_name()),
            &format!("<code>{}</code>", escape(&source.lib_rs_name())),
            1,
        );
        blocks.push(pieces::paragraph(
            &html,
            &text,
            layout::NOTE,
            "note",
            "the Rust note",
        ));
    }
    blocks
}

/// The default view with the table's pixel ringed, what changed on screen, and the
/// uniforms, side by side.
fn top_row(page: &StepPage) -> Block {
    let mut cells = Vec::new();
    if let Some(image) = page.images.first() {
        cells.push(default_view(page, image));
    }
    cells.extend(sheet::change_cell(page, THIRD_MM));
    cells.push(uniform_cell(page, THIRD_MM));
    let (html, height) = pieces::row(&cells);
    Block::new(
        format!("<div class=\"blk\">{html}</div>\n"),
        height,
        "the default view, what changed and the uniforms",
    )
}

fn default_view(page: &StepPage, image: &Image) -> (String, f64) {
    let size = fit(image, THIRD_MM, THIRD_MM * 2.0 / 3.0);
    let (overlay, caption) = match &page.pixel {
        Some(pixel) => (
            crate::pixel_table::ring(pixel, image, size),
            format!(
                "Default view; ringed: pixel ({}, {}), the one of the table",
                pixel.x, pixel.y
            ),
        ),
        None => (String::new(), "Default view".to_string()),
    };
    figure(
        image,
        &format!("{}, default view", page.source.name),
        &escape(&caption),
        &caption,
        THIRD_MM,
        THIRD_MM * 2.0 / 3.0,
        &overlay,
    )
}

fn uniform_cell(page: &StepPage, width: f64) -> (String, f64) {
    let mut html = format!(
        "<div style=\"width: {width:.2}mm; flex: none\">\n<h3>Uniforms the shader reads</h3>\n"
    );
    let heading = crate::layout::Font {
        size_pt: 11.0,
        line_pt: 12.0,
        mono: false,
    };
    let mut height = heading.height("Uniforms the shader reads", width) + 1.0;
    if page.uniforms.is_empty() {
        html.push_str("<p class=\"note\">None.</p>\n</div>\n");
        return (html, height + layout::NOTE.line_mm());
    }
    html.push_str("<ul class=\"uniforms\">\n");
    let mut any_new = false;
    for uniform in &page.uniforms {
        // Like a diff: a `+` marks what the previous step's shader did not read.
        let new = uniform.new;
        any_new |= new;
        let line = format!(
            "{} {} {}",
            if new { "+" } else { " " },
            uniform.glsl_type,
            uniform.name
        );
        let _ = writeln!(
            html,
            "<li{}><code>{} <span class=\"ty\">{}</span> {}</code></li>",
            if new { " class=\"new\"" } else { "" },
            if new { "+" } else { "&nbsp;" },
            escape(&uniform.glsl_type),
            escape(&uniform.name)
        );
        height += layout::CODE.height(&line, width - 2.0);
    }
    html.push_str("</ul>\n");
    if any_new {
        html.push_str("<p class=\"note\">+ new in this step</p>\n");
        height += layout::NOTE.line_mm();
    }
    html.push_str("</div>\n");
    (html, height)
}

/// The mistakes the check can first name at this step, each with the replacement that
/// makes it and its explanation from the file's `//!` header.
fn mistake_blocks(page: &StepPage) -> Vec<Block> {
    let mistakes = lab_check::exercise::mistakes::own(&page.source.crate_dir).unwrap_or_default();
    let heading = "Mistakes the check recognises from this step on";
    mistakes
        .iter()
        .enumerate()
        .map(|(i, mistake)| {
            let file = format!("{}.glsl", mistake.name);
            let explanation = explanation(&mistake.path);
            let text = format!(
                "{} {explanation} (§{}, {file})",
                mistake.title, mistake.section
            );
            let mut html = String::from("<div class=\"blk mistake\">");
            let mut height = 0.0;
            if i == 0 {
                let _ = writeln!(html, "<h3>{heading}</h3>");
                height += H3_MM;
            }
            let _ = writeln!(
                html,
                "<p class=\"note\"><b>{}.</b> {} (§{}, <code>{}</code>)</p>",
                escape(&mistake.title),
                escape(&explanation),
                escape(&mistake.section),
                escape(&file)
            );
            height += layout::NOTE.height(&text, CONTENT_WIDTH_MM);
            let removed = format!("-{}", mistake.replace);
            let added = format!("+{}", mistake.with);
            let lines = [
                (
                    "del",
                    format!("<span class=\"mark\">-</span>{}", escape(&mistake.replace)),
                ),
                (
                    "add",
                    format!("<span class=\"mark\">+</span>{}", escape(&mistake.with)),
                ),
            ];
            let (code, code_height) = pre(&lines, &[&removed, &added], CONTENT_WIDTH_MM);
            html.push_str(&code);
            height += code_height;
            html.push_str("</div>\n");
            Block::new(html, height, format!("the mistake {}", mistake.name))
        })
        .collect()
}

/// The `//!` lines of a mistake's header after its fields, up to the sentence every
/// mistake file ends its header with.
fn explanation(path: &std::path::Path) -> String {
    let text = std::fs::read_to_string(path).unwrap_or_default();
    let fields = ["mistake:", "section:", "replace:", "with:"];
    let mut lines = Vec::new();
    for line in text.lines() {
        let Some(rest) = line.strip_prefix("//!") else {
            continue;
        };
        let rest = rest.trim();
        if rest.starts_with("This file is") {
            break;
        }
        if !fields.iter().any(|f| rest.starts_with(f)) && !rest.is_empty() {
            lines.push(rest);
        }
    }
    lines.join(" ")
}
