//! Texel layout conversions.

/// Puts the rows of an image, `row_bytes` each, in the opposite order, in place.
pub fn flip_rows(pixels: &mut [u8], row_bytes: usize) {
    if row_bytes == 0 {
        return;
    }
    let rows = pixels.len() / row_bytes;
    for top in 0..rows / 2 {
        let bottom = rows - 1 - top;
        let (upper, lower) = pixels.split_at_mut(bottom * row_bytes);
        upper[top * row_bytes..(top + 1) * row_bytes].swap_with_slice(&mut lower[..row_bytes]);
    }
}

/// Turns the `texels` RGB triples at the start of `buffer` into RGBA with alpha 255, in
/// place. It works from the end in blocks that do not overlap their own source.
pub fn spread_rgb_to_rgba(buffer: &mut [u8], texels: usize) {
    let mut end = texels;
    while end >= 4 {
        // Texels start..end move from byte 3·start to 4·start: apart when 4·start ≥ 3·end.
        let start = (3 * end).div_ceil(4);
        let (head, tail) = buffer.split_at_mut(4 * start);
        let rgb = head[3 * start..3 * end].chunks_exact(3);
        for (out, rgb) in tail[..4 * (end - start)].chunks_exact_mut(4).zip(rgb) {
            out.copy_from_slice(&[rgb[0], rgb[1], rgb[2], 255]);
        }
        end = start;
    }
    for i in (0..end).rev() {
        let [r, g, b] = [buffer[3 * i], buffer[3 * i + 1], buffer[3 * i + 2]];
        buffer[4 * i..4 * i + 4].copy_from_slice(&[r, g, b, 255]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_are_flipped_in_place() {
        for rows in 0..6usize {
            let original: Vec<u8> = (0..rows * 3).map(|i| i as u8).collect();
            let mut flipped = original.clone();
            flip_rows(&mut flipped, 3);
            let expected: Vec<u8> = original.chunks(3).rev().flatten().copied().collect();
            assert_eq!(flipped, expected, "{rows} rows");
        }
    }
}
