//! "One pixel, term by term" on the page: the table of the step's quantities at the
//! chosen pixel ([`crate::pixel_terms`] chooses it and computes them), the ring over the
//! default view, and the same section in `handout.md`.

use std::fmt::Write as _;

use crate::highlight::escape;
use crate::layout::{Block, CODE, CONTENT_WIDTH_MM, H3_MM, MM_PER_PT, NOTE};
use crate::model::{Image, StepPage};
use crate::pixel_terms::{OnePixel, Row};

/// The pixel's command line: the same numbers from the step itself.
fn probe_command(page: &StepPage, pixel: &OnePixel) -> String {
    let size = page.images.first().map_or(String::new(), |image| {
        format!(" --size {}x{}", image.width, image.height)
    });
    format!(
        "cargo run -p {} -- --probe {},{}{size}",
        page.source.name, pixel.x, pixel.y
    )
}

fn hex([r, g, b]: [u8; 3]) -> String {
    format!("#{r:02x}{g:02x}{b:02x}")
}

/// The ring around the pixel, an SVG over an image shown at `size` millimetres.
pub fn ring(pixel: &OnePixel, image: &Image, (w, h): (f64, f64)) -> String {
    // The ring's radius in image pixels: about 2.5 mm on paper, whatever the size.
    let r = 2.5 * image.width as f64 / w.max(1.0);
    format!(
        "<svg viewBox=\"0 0 {iw} {ih}\" style=\"width: {w:.2}mm; height: {h:.2}mm\" aria-hidden=\"true\">\
         <circle cx=\"{cx}\" cy=\"{cy}\" r=\"{r:.1}\" fill=\"none\" stroke=\"#000\" stroke-width=\"{outer:.1}\"/>\
         <circle cx=\"{cx}\" cy=\"{cy}\" r=\"{r:.1}\" fill=\"none\" stroke=\"#fff\" stroke-width=\"{inner:.1}\"/></svg>",
        iw = image.width,
        ih = image.height,
        cx = pixel.x as f64 + 0.5,
        cy = pixel.y as f64 + 0.5,
        outer = r * 0.35,
        inner = r * 0.18,
    )
}

/// The swatch's label: the colour's 8-bit sRGB codes.
pub fn codes([r, g, b]: [u8; 3]) -> String {
    format!("{r:>3} {g:>3} {b:>3}")
}

/// The page's section: the table of the pixel ringed on the default view, with the
/// rule that chose it beside it.
pub fn block(page: &StepPage) -> Option<Block> {
    let (Some(pixel), Some(_)) = (&page.pixel, page.images.first()) else {
        return None;
    };
    let (note, note_html) = note(page, pixel);
    let (table, table_width, table_height) = table(pixel);
    let id = escape(&page.source.name);
    let heading = "<h3>One pixel, term by term</h3>\n";
    let note_width = CONTENT_WIDTH_MM - table_width - 3.0;
    // The heading and the note beside the table where there is room, else above it.
    let (html, height) = if note_width >= 45.0 {
        (
            format!(
                "<div class=\"row\">{table}<div style=\"width: {note_width:.2}mm\">{heading}<p class=\"note\">{note_html}</p></div></div>\n"
            ),
            table_height.max(H3_MM * 2.0 + NOTE.height(&note, note_width)),
        )
    } else {
        (
            format!(
                "{heading}<p class=\"note\" style=\"margin-bottom: 1mm\">{note_html}</p>\n{table}"
            ),
            H3_MM + NOTE.height(&note, CONTENT_WIDTH_MM) + 1.0 + table_height,
        )
    };
    Some(Block::new(
        format!("<div class=\"blk\" id=\"{id}-pixel\">{html}</div>\n"),
        height,
        "one pixel, term by term",
    ))
}

/// The note beside the table: which pixel, why, and the command that prints the same
/// numbers; (plain text, HTML).
fn note(page: &StepPage, pixel: &OnePixel) -> (String, String) {
    let command = probe_command(page, pixel);
    let material = (pixel.rows.iter())
        .find(|row| row.name == "material")
        .map_or(String::new(), |row| format!(" on {}", row.value));
    let note = format!(
        "The pixel ringed on the default view, ({x}, {y}){material}, is {rule}. The table gives the \
         step's quantities there, computed by the reference renderer in the order of the \
         shader, with its GLSL names, each colour with a swatch and its 8-bit sRGB codes; \
         the screen shows ({r}, {g}, {b}) there. {command} prints them, beside what the \
         GPU drew.",
        x = pixel.x,
        y = pixel.y,
        rule = pixel.rule,
        r = pixel.screen[0],
        g = pixel.screen[1],
        b = pixel.screen[2],
    );
    let note_html = escape(&note).replacen(
        &escape(&command),
        &format!("<code>{}</code>", escape(&command)),
        1,
    );
    (note, note_html)
}

/// The table of quantities, the step's own terms apart from its inputs; its HTML, width
/// and height in millimetres.
fn table(pixel: &OnePixel) -> (String, f64, f64) {
    let mut table = String::from("<table class=\"terms\">\n");
    let terms: Vec<&Row> = pixel.terms().collect();
    let mut widest = 0;
    // The pixel and its material are in the note.
    let rows: Vec<&Row> = (pixel.rows.iter())
        .filter(|row| row.name != "pixel" && row.name != "material")
        .collect();
    for &row in &rows {
        let class = if terms.contains(&row) {
            "term"
        } else {
            "input"
        };
        let swatch = row.swatch.map_or(String::new(), |code| {
            format!(
                "<span class=\"swatch\" style=\"background: {}\"></span>{}",
                hex(code),
                codes(code).replace(' ', "&nbsp;")
            )
        });
        widest = widest.max(row.name.chars().count() + 12 + row.value.chars().count());
        let _ = writeln!(
            table,
            "<tr class=\"{class}\"><td><code>{}</code></td><td><code>{swatch}</code></td>\
             <td><code>{}</code></td></tr>",
            escape(&row.name),
            escape(&row.value)
        );
    }
    table.push_str("</table>\n");
    // Three cells of padding, the swatch and its margin.
    let width = widest as f64 * 0.61 * CODE.size_pt * MM_PER_PT + 6.0 * 1.2 + 3.4;
    let height = rows.len() as f64 * CODE.line_mm();
    (table, width, height)
}

/// The section in `handout.md`: the pixel and the table (Markdown has no overlay).
pub fn markdown(md: &mut String, page: &StepPage) {
    let Some(pixel) = &page.pixel else {
        return;
    };
    let _ = writeln!(
        md,
        "### One pixel, term by term\n\nPixel ({}, {}) of the default view: {}. \
         `{}` prints these.\n\n| quantity | value |\n|---|---|",
        pixel.x,
        pixel.y,
        pixel.rule,
        probe_command(page, pixel)
    );
    for row in &pixel.rows {
        let _ = writeln!(md, "| `{}` | `{}` |", row.name, row.value);
    }
    md.push('\n');
}
