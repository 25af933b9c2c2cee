//! The small pieces every page is built of: an image scaled to fit, a figure with its
//! caption, a row of cells, a paragraph block, and the widths they are laid out at. They
//! know nothing of steps or editions.

use crate::highlight::escape;
use crate::layout::{self, Block, Font, CONTENT_WIDTH_MM};
use crate::model::Image;

/// Three images a row across the page.
pub const THIRD_MM: f64 = (CONTENT_WIDTH_MM - 2.0 * 3.0) / 3.0;

/// The width of each of `n` figures side by side across the page, 3 mm apart.
pub fn cell_width(n: usize) -> f64 {
    (CONTENT_WIDTH_MM - 3.0 * (n as f64 - 1.0)) / n as f64
}

/// An image scaled to fit `max_w` × `max_h` millimetres, keeping its shape.
pub fn fit(image: &Image, max_w: f64, max_h: f64) -> (f64, f64) {
    let aspect = image.height.max(1) as f64 / image.width.max(1) as f64;
    let w = max_w.min(max_h / aspect);
    (w, w * aspect)
}

/// An `<img>` of `w` × `h` millimetres.
pub fn img(image: &Image, alt: &str, (w, h): (f64, f64)) -> String {
    format!(
        "<img src=\"{}\" width=\"{}\" height=\"{}\" alt=\"{}\" style=\"width: {w:.2}mm; height: {h:.2}mm\">",
        escape(&image.file),
        image.width,
        image.height,
        escape(alt)
    )
}

/// A figure `width` mm wide, its image at most `max_h` mm tall, with a caption whose
/// plain text is `caption_text`; its HTML and height.
pub fn figure(
    image: &Image,
    alt: &str,
    caption_html: &str,
    caption_text: &str,
    width: f64,
    max_h: f64,
    overlay: &str,
) -> (String, f64) {
    let size = fit(image, width, max_h);
    let html = format!(
        "<figure style=\"width: {width:.2}mm\">{}{overlay}<figcaption>{caption_html}</figcaption></figure>\n",
        img(image, alt, size)
    );
    let caption = if caption_text.is_empty() {
        0.0
    } else {
        0.8 + layout::CAPTION.height(caption_text, width)
    };
    (html, size.1 + caption)
}

/// A row of cells (HTML, height) side by side, as one block's content.
pub fn row(cells: &[(String, f64)]) -> (String, f64) {
    let mut html = String::from("<div class=\"row\">\n");
    for (cell, _) in cells {
        html.push_str(cell);
    }
    html.push_str("</div>\n");
    (html, cells.iter().map(|c| c.1).fold(0.0, f64::max))
}

/// A paragraph block of `html` whose plain text is `text`, in `font`.
pub fn paragraph(html: &str, text: &str, font: Font, class: &str, what: &str) -> Block {
    Block::new(
        format!("<div class=\"blk\"><p class=\"{class}\">{html}</p></div>\n"),
        font.height(text, CONTENT_WIDTH_MM),
        what,
    )
}

/// The last part of a path, as the page names a file.
pub fn file_name(path: &std::path::Path) -> String {
    path.file_name()
        .map(|name| name.to_string_lossy().into_owned())
        .unwrap_or_else(|| path.display().to_string())
}
