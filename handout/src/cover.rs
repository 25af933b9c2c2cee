//! The handout's cover: what it is, which edition, and the nine steps as contents, on
//! one page (the thumbnails shrink until it fits).

use std::fmt::Write as _;

use crate::highlight::escape;
use crate::layout::{self, Edition, Font, CONTENT_WIDTH_MM};
use crate::model::{Handout, StepPage};
use crate::pieces::{file_name, fit, img};

/// Three steps a row.
const CARD_MM: f64 = (CONTENT_WIDTH_MM - 2.0 * 3.0) / 3.0;

pub fn cover(html: &mut String, handout: &Handout) {
    let (what, hand_out) = edition_texts(handout.edition);
    let made = made_by(handout);
    let exercise = "Exercises: cargo run -p step05_specular -- --exercise starts step 5 from \
                    step 4's shader in exercises/ and checks each save against the step's own \
                    shader, naming the mistake it looks like.";
    let paragraphs = [
        (
            "summary",
            "Real-time shading in nine steps: Rust and OpenGL 3.3 core.",
        ),
        ("", what),
        ("", hand_out),
        ("note", made.as_str()),
        ("note", exercise),
    ];
    let _ = write!(
        html,
        "<section class=\"cover\">\n<h1>Shading Lab <span class=\"counts\" style=\"font-size: 12pt\">{}</span></h1>\n",
        handout.edition.name()
    );
    let mut height = 26.0 * layout::MM_PER_PT + 2.0;
    for (class, text) in paragraphs {
        let _ = writeln!(
            html,
            "<p class=\"{class}\" style=\"margin-bottom: 2mm\">{}</p>",
            code_spans(text)
        );
        let font = match class {
            "summary" => Font {
                size_pt: 10.0,
                line_pt: 13.0,
                mono: false,
            },
            "note" => layout::NOTE,
            _ => layout::TEXT,
        };
        height += font.height(text, CONTENT_WIDTH_MM) + 2.0;
    }
    // The window's keys, from the list `--help` and the panel show.
    let keys = crate::keys::controls();
    html.push_str(&crate::keys::html_table(&keys));
    height += keys_height(&keys);
    contents(html, handout, handout.paper.content_height() - height);
    html.push_str("</section>\n");
}

/// What this edition is, and to whom to hand which.
fn edition_texts(edition: Edition) -> (&'static str, &'static str) {
    match edition {
        Edition::Teacher => (
            "Teacher's edition, with the answers. Each step on one sheet: the shader ball \
             it renders and what changed on screen, the uniforms its shader reads, the \
             lab's figures, one pixel term by term, how to do it as an exercise and the \
             mistakes the check recognises, and the change to the fragment shader (and to \
             the Rust setup) since the previous step.",
            "Hand the students the student's edition (cargo run -p handout -- --edition \
             student); keep this one.",
        ),
        Edition::Student => (
            "Student's edition. Each step on one sheet: what your render should look like \
             and what changes on screen, the exercise, the lab's figures to reproduce, and \
             the step's fragment shader with the section's new lines left blank for you to \
             write.",
            "The answers are in the teacher's edition (cargo run -p handout -- --edition \
             teacher).",
        ),
    }
}

/// The command that made this handout, and how its images were made.
fn made_by(handout: &Handout) -> String {
    let size = format!("{}×{}", handout.size.width, handout.size.height);
    let closeup = match &handout.closeup {
        Some(path) => format!(", and a close-up with the settings in {}", file_name(path)),
        None => String::new(),
    };
    let renderer = if handout.renderer.is_empty() {
        String::new()
    } else {
        format!(" by {}", handout.renderer)
    };
    format!(
        "Made by cargo run -p handout -- --edition {} --paper {} from the step crates' \
         files, for {} paper. Images: the default view at {size}{closeup}, rendered \
         headless{renderer}.",
        handout.edition.flag(),
        match handout.paper {
            layout::Paper::A4 => "a4",
            layout::Paper::Letter => "letter",
        },
        handout.paper.name()
    )
}

/// The steps as cards, three a row, with the largest thumbnails that leave the contents
/// in the `room` (mm) left on the page.
fn contents(html: &mut String, handout: &Handout, room: f64) {
    let rows = handout.pages.len().div_ceil(3) as f64;
    let card_text = |page: &StepPage| {
        let bold = Font {
            size_pt: 8.0 * 1.1,
            line_pt: 10.0,
            mono: false,
        };
        0.8 + bold.height(&page.source.title, CARD_MM)
            + layout::NOTE.height(&page.source.summary, CARD_MM)
    };
    let text_rows: f64 = (handout.pages.chunks(3))
        .map(|row| row.iter().map(card_text).fold(0.0, f64::max))
        .sum();
    let thumb_h = ((room - text_rows - rows * 3.0) / rows).clamp(8.0, CARD_MM * 2.0 / 3.0);
    html.push_str("<div class=\"contents\">\n");
    for page in &handout.pages {
        let source = &page.source;
        let _ = write!(
            html,
            "<a href=\"#{}\" style=\"width: {CARD_MM:.2}mm\">",
            escape(&source.name)
        );
        if let Some(image) = page.images.first() {
            html.push_str(&img(image, &source.name, fit(image, CARD_MM, thumb_h)));
        }
        let _ = writeln!(
            html,
            "<b style=\"display: block; margin-top: 0.8mm; line-height: 10pt\">{}</b>\
             <span class=\"note\" style=\"display: block\">{}</span></a>",
            escape(&source.title),
            escape(&source.summary)
        );
    }
    html.push_str("</div>\n");
}

/// The keys column of the cover's table of keys (`table.keys` in the style).
const KEYS_COLUMN_MM: f64 = 28.0;

/// The table of keys' height: the heading row, each row as its text wraps, the notes.
fn keys_height(keys: &crate::keys::Controls) -> f64 {
    let what = CONTENT_WIDTH_MM - KEYS_COLUMN_MM;
    let rows: f64 = (keys.rows.iter())
        .map(|(_, text)| layout::NOTE.height(text, what))
        .sum();
    let notes: f64 = (keys.notes.iter())
        .map(|note| layout::NOTE.height(note, CONTENT_WIDTH_MM))
        .sum();
    layout::NOTE.height(&keys.heading, what) + rows + notes + 2.0
}

/// The text with each `cargo run …` command in `<code>`: up to the first `;`, `)`,
/// " starts " or " from " after it, or the end.
fn code_spans(text: &str) -> String {
    let mut html = String::new();
    let mut rest = text;
    while let Some(start) = rest.find("cargo run") {
        html.push_str(&escape(&rest[..start]));
        let command = &rest[start..];
        let end = [";", ")", " starts ", " from "]
            .iter()
            .filter_map(|stop| command.find(stop))
            .min()
            .unwrap_or(command.len());
        let _ = write!(html, "<code>{}</code>", escape(&command[..end]));
        rest = &command[end..];
    }
    html.push_str(&escape(rest));
    html
}
