//! Mipmaps made on the CPU, as `glGenerateMipmap` would make them.
//!
//! llvmpipe's own `glGenerateMipmap` renders each level with a shader that it compiles
//! on first use, which delays the first texture of a run. This is plain arithmetic on
//! the threads that decode the faces (docs/performance.md has the start-up's phases).

/// `level0` followed by its mip levels down to 1×1. Each texel is the mean of a 2×2
/// block of the level above (the last row or column of an odd size is left out, a size
/// of 1 stays 1), in linear light for sRGB colour channels, then rounded to the nearest
/// 8-bit code; alpha and linear data (`srgb` false) are averaged as stored.
pub fn with_mip_levels(level0: image::RgbaImage, srgb: bool) -> Vec<image::RgbaImage> {
    let mut levels = vec![level0];
    while let Some(above) = levels.last().filter(|l| l.width() > 1 || l.height() > 1) {
        let next = halve(above, srgb);
        levels.push(next);
    }
    levels
}

fn halve(above: &image::RgbaImage, srgb: bool) -> image::RgbaImage {
    let (w, h) = (above.width() as usize, above.height() as usize);
    let (width, height) = ((w / 2).max(1), (h / 2).max(1));
    let tables = SrgbTables::get();
    let colour_channels = if srgb { 3 } else { 0 };
    let mean = |c: usize, block: [u8; 4]| {
        if c < colour_channels {
            tables.mean(block)
        } else {
            ((block.iter().map(|&v| v as u32).sum::<u32>() + 2) / 4) as u8
        }
    };
    let source = above.as_raw();
    let mut texels = vec![0u8; width * height * 4];
    for (y, out_row) in texels.chunks_exact_mut(width * 4).enumerate() {
        let row = |j: usize| &source[j * w * 4..(j + 1) * w * 4];
        let (row0, row1) = (row(2 * y), row((2 * y + 1).min(h - 1)));
        if w == 1 {
            for c in 0..4 {
                out_row[c] = mean(c, [row0[c], row0[c], row1[c], row1[c]]);
            }
            continue;
        }
        // Two texels of each row per output texel (an odd last column is left out).
        let pairs = row0.chunks_exact(8).zip(row1.chunks_exact(8));
        for (out, (a, b)) in out_row.chunks_exact_mut(4).zip(pairs) {
            for c in 0..4 {
                out[c] = mean(c, [a[c], a[c + 4], b[c], b[c + 4]]);
            }
        }
    }
    image::RgbaImage::from_raw(width as u32, height as u32, texels).expect("level size")
}

/// sRGB decoding and rounded encoding in integers, without `powf` per texel. Linear
/// values are fixed point with 24 fraction bits (finer than 1e-7), so a sum of four
/// fits a `u32` and is compared with the exact thresholds between codes.
struct SrgbTables {
    /// Code → linear value.
    linear: [u32; 256],
    /// The sum of four linear values from which their mean encodes to code k + 1.
    next_code_from: [u32; 256],
    /// The code of the sums `i << GUESS_SHIFT`. The encoding's steepest slope is under
    /// one code per `1 << GUESS_SHIFT`, so a sum in that bucket has this code or the next.
    guess: [u8; (4 << 24 >> GUESS_SHIFT) + 1],
}

const GUESS_SHIFT: u32 = 14;

impl SrgbTables {
    fn get() -> &'static SrgbTables {
        static TABLES: std::sync::OnceLock<SrgbTables> = std::sync::OnceLock::new();
        TABLES.get_or_init(|| {
            let decode = |c: f64| {
                if c <= 0.04045 {
                    c / 12.92
                } else {
                    ((c + 0.055) / 1.055).powf(2.4)
                }
            };
            let one = (1u32 << 24) as f64;
            let next_code_from: [u32; 256] = std::array::from_fn(|k| match k {
                255 => u32::MAX,
                _ => (4.0 * one * decode((k as f64 + 0.5) / 255.0)).ceil() as u32,
            });
            SrgbTables {
                linear: std::array::from_fn(|k| (one * decode(k as f64 / 255.0)).round() as u32),
                next_code_from,
                guess: std::array::from_fn(|i| {
                    let sum = (i as u32) << GUESS_SHIFT;
                    next_code_from.iter().filter(|&&t| t <= sum).count() as u8
                }),
            }
        })
    }

    /// The sRGB code of the linear mean of four sRGB codes.
    fn mean(&self, [a, b, c, d]: [u8; 4]) -> u8 {
        let l = &self.linear;
        let sum = l[a as usize] + l[b as usize] + l[c as usize] + l[d as usize];
        let code = self.guess[(sum >> GUESS_SHIFT) as usize];
        code + (sum >= self.next_code_from[code as usize]) as u8
    }
}
