//! A tiny 5×7 bitmap font with just the glyphs the debug cube map needs.

use image::{Rgb, RgbImage};

const WIDTH: u32 = 5;
const HEIGHT: u32 = 7;

/// Rows top to bottom; '#' is ink.
fn glyph(c: char) -> [&'static str; 7] {
    match c {
        '+' => [
            ".....", "..#..", "..#..", "#####", "..#..", "..#..", ".....",
        ],
        '-' => [
            ".....", ".....", ".....", "#####", ".....", ".....", ".....",
        ],
        'X' => [
            "#...#", "#...#", ".#.#.", "..#..", ".#.#.", "#...#", "#...#",
        ],
        'Y' => [
            "#...#", "#...#", ".#.#.", "..#..", "..#..", "..#..", "..#..",
        ],
        'Z' => [
            "#####", "....#", "...#.", "..#..", ".#...", "#....", "#####",
        ],
        _ => panic!("no glyph for {c:?}"),
    }
}

/// Size in pixels of `text` drawn at `scale`, with one empty column between glyphs.
pub fn text_size(text: &str, scale: u32) -> (u32, u32) {
    let glyphs = text.chars().count() as u32;
    let columns = glyphs * WIDTH + glyphs.saturating_sub(1);
    (columns * scale, HEIGHT * scale)
}

/// Draws `text` with its top-left corner at (left, top), each font pixel a
/// `scale` × `scale` block. Row 0 of the image is its top, as viewers show it.
pub fn draw_text(image: &mut RgbImage, text: &str, left: u32, top: u32, scale: u32, ink: Rgb<u8>) {
    for (index, c) in text.chars().enumerate() {
        let glyph_left = left + index as u32 * (WIDTH + 1) * scale;
        for (row, line) in glyph(c).iter().enumerate() {
            for (column, cell) in line.bytes().enumerate() {
                if cell != b'#' {
                    continue;
                }
                let x = glyph_left + column as u32 * scale;
                let y = top + row as u32 * scale;
                for dy in 0..scale {
                    for dx in 0..scale {
                        image.put_pixel(x + dx, y + dy, ink);
                    }
                }
            }
        }
    }
}
