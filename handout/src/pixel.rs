//! "One pixel, term by term": each step's page marks one pixel of its default view and
//! lists the step's quantities there, from the reference, in the shader's order (the
//! lab's Part 1: "the goal of it all is computing the colour for a single pixel").

use anyhow::Result;
use lab_check::probe::{reference_lines, reference_scene, TextureCache};
use lab_render::Lab;
use reference::pixel::Seen;
use reference::sampling::srgb_code;
use reference::scene::Surface;
use reference::shading::Value;

/// How far from a surface's edge the chosen pixel is, in pixels: its neighbours see the
/// same surface, so the pixel is not a blend of two.
pub const MARGIN: i64 = 2;

/// The rule, in the page's words, for step `number`.
pub fn rule(number: usize) -> String {
    let what = match number {
        0 | 1 => "the brightest pixel".to_string(),
        n => format!(
            "the pixel this step's image brightens most over step {}'s, in any channel \
             (on a tie the brighter, so the brightest where the step only darkens)",
            n - 1
        ),
    };
    format!("{what}, among those of an opaque surface of the model {MARGIN} pixels or more from its edges")
}

/// One quantity of the table: `name = value` as `--probe` prints it.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    pub name: String,
    pub value: String,
    /// For a colour: its 8-bit sRGB code, for a swatch.
    pub swatch: Option<[u8; 3]>,
}

/// The marked pixel of a page and the step's quantities there.
#[derive(Clone, Debug)]
pub struct OnePixel {
    /// In the page's image, origin top-left.
    pub x: u32,
    pub y: u32,
    /// The rule that chose it, in words.
    pub rule: String,
    /// The surface, its inputs, the shader's local variables and `fragmentColor`.
    pub rows: Vec<Row>,
    /// What the GPU drew there, as in the page's image.
    pub screen: [u8; 3],
}

impl OnePixel {
    /// The rows that are the shader's own local variables (not its inputs or output).
    pub fn terms(&self) -> impl Iterator<Item = &Row> {
        let inputs = [
            "pixel",
            "material",
            "note",
            "v2f_viewSpaceNormal",
            "length(v2f_viewSpaceNormal)",
            "v2f_viewSpacePosition",
            "v2f_texCoord",
            "fragmentColor",
        ];
        (self.rows.iter()).filter(move |r| !inputs.contains(&r.name.as_str()))
    }
}

/// Chooses the page's pixel by [`rule`] in `image` (the lab's frame) against the
/// previous step's image, and computes the step's terms there. None when no pixel of the
/// model qualifies.
pub fn one_pixel(
    lab: &Lab,
    image: &image::RgbImage,
    previous: Option<&image::RgbImage>,
) -> Result<Option<OnePixel>> {
    let (width, height) = image.dimensions();
    let mut scene = reference_scene(&lab.model.data, &lab.settings, width, height);
    let coverage = scene.coverage();
    // Per pixel, the opaque model surface it sees, if any.
    let surface_at = |x: i64, y: i64| -> Option<usize> {
        let hit = coverage.at(x, y)?;
        let surface = scene.triangle_surfaces[hit.triangle];
        match &scene.surfaces[surface] {
            Surface::Shaded {
                transparent: false, ..
            } => Some(surface),
            _ => None,
        }
    };
    let luma = |p: &image::Rgb<u8>| p.0.iter().map(|&c| c as u32).sum::<u32>();
    let mut best: Option<((u32, u32), u32, u32)> = None;
    for (x, y, p) in image.enumerate_pixels() {
        let (xi, yi) = (x as i64, y as i64);
        let Some(surface) = surface_at(xi, yi) else {
            continue;
        };
        let interior = (-MARGIN..=MARGIN)
            .all(|dy| (-MARGIN..=MARGIN).all(|dx| surface_at(xi + dx, yi + dy) == Some(surface)));
        if !interior {
            continue;
        }
        let change = previous.map_or(0, |previous| {
            let q = previous.get_pixel(x, y);
            (0..3)
                .map(|c| p[c].saturating_sub(q[c]) as u32)
                .max()
                .unwrap_or(0)
        });
        let key = (change, luma(p));
        if best.is_none_or(|(b, ..)| key > b) {
            best = Some((key, x, y));
        }
    }
    let Some((_, x, y)) = best else {
        return Ok(None);
    };
    let step = lab.step.number() as usize;
    let formulas = reference::Formulas::Guarded;
    let mut cache = TextureCache::default();
    let probe = reference::probe(&mut scene, step, formulas, x, y, &mut cache)?;
    let Seen::Surface(shaded) = &probe.seen else {
        return Ok(None);
    };
    let colour_of = |name: &str| match name {
        "fragmentColor" => Some(shaded.colour),
        _ => (shaded.terms.iter()).find_map(|(n, v)| match v {
            Value::Colour(c) if *n == name => Some(*c),
            _ => None,
        }),
    };
    let rows = (reference_lines(&probe).lines())
        .filter_map(|line| line.split_once(" = "))
        .map(|(name, value)| Row {
            name: name.to_string(),
            value: value.to_string(),
            swatch: colour_of(name).map(|c| [c.x, c.y, c.z].map(srgb_code)),
        })
        .collect();
    Ok(Some(OnePixel {
        x,
        y,
        rule: rule(if previous.is_none() { 1 } else { step }),
        rows,
        screen: image.get_pixel(x, y).0,
    }))
}

/// The pixel's command line: the same numbers from the step itself.
fn probe_command(page: &crate::StepPage, pixel: &OnePixel) -> String {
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
pub fn ring(pixel: &OnePixel, image: &crate::Image, (w, h): (f64, f64)) -> String {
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
pub fn block(page: &crate::StepPage) -> Option<crate::layout::Block> {
    use crate::highlight::escape;
    use crate::layout::{Block, CODE, CONTENT_WIDTH_MM, H3_MM, MM_PER_PT, NOTE};
    use std::fmt::Write as _;
    let (Some(pixel), Some(_)) = (&page.pixel, page.images.first()) else {
        return None;
    };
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
    let table_width = widest as f64 * 0.61 * CODE.size_pt * MM_PER_PT + 6.0 * 1.2 + 3.4;
    let table_height = rows.len() as f64 * CODE.line_mm();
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

/// The section in `handout.md`: the pixel and the table (Markdown has no overlay).
pub fn markdown(md: &mut String, page: &crate::StepPage) {
    use std::fmt::Write as _;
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
