//! Texel layout conversions.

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
