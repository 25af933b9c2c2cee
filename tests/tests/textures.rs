//! Texture loading: the fast decode gives what `image` gives, the CPU mipmaps are the
//! exactly rounded box filter (and close to llvmpipe's `glGenerateMipmap`), and GL gets
//! every level; cube-map faces keep the one-by-one error rules.

use common::glow::{self, HasContext};
use lab_render::headless::HeadlessContext;
use lab_render::texture::{self, with_mip_levels, ColourSpace, CUBE_FACES};
use tests::scratch_dir;

/// A test image with every code in every channel, in no particular order.
fn noisy(width: u32, height: u32, seed: u32) -> image::RgbaImage {
    image::RgbaImage::from_fn(width, height, |x, y| {
        let h =
            (x.wrapping_mul(73856093) ^ y.wrapping_mul(19349663) ^ seed).wrapping_mul(2654435761);
        image::Rgba([(h >> 24) as u8, (h >> 16) as u8, (h >> 8) as u8, h as u8])
    })
}

fn srgb_to_linear(code: u8) -> f64 {
    let c = code as f64 / 255.0;
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

fn srgb_code(v: f64) -> u8 {
    let e = if v <= 0.0031308 {
        v * 12.92
    } else {
        1.055 * v.powf(1.0 / 2.4) - 0.055
    };
    (e * 255.0).round() as u8
}

/// The next level by the definition, in f64: a 2×2 mean in linear light (the last row
/// or column of an odd size left out), exactly rounded back to sRGB; alpha as stored.
fn reference_halve(above: &image::RgbaImage) -> image::RgbaImage {
    let (w, h) = above.dimensions();
    let (width, height) = ((w / 2).max(1), (h / 2).max(1));
    image::RgbaImage::from_fn(width, height, |x, y| {
        let (x0, y0) = (2 * x, 2 * y);
        let (x1, y1) = ((x0 + 1).min(w - 1), (y0 + 1).min(h - 1));
        let texels = [
            above[(x0, y0)],
            above[(x1, y0)],
            above[(x0, y1)],
            above[(x1, y1)],
        ];
        let mut out = [0u8; 4];
        for c in 0..3 {
            let sum: f64 = texels.iter().map(|t| srgb_to_linear(t[c])).sum();
            out[c] = srgb_code(sum * 0.25);
        }
        out[3] = ((texels.iter().map(|t| t[3] as u32).sum::<u32>() + 2) / 4) as u8;
        image::Rgba(out)
    })
}

#[test]
fn mip_levels_are_the_exactly_rounded_box_filter() {
    for (width, height) in [(64, 64), (37, 19), (1, 9), (8, 1), (1, 1)] {
        let levels = with_mip_levels(noisy(width, height, width * 31 + height), ColourSpace::Srgb);
        let last = levels.last().unwrap();
        assert_eq!(last.dimensions(), (1, 1), "{width}×{height} ends at 1×1");
        for (k, pair) in levels.windows(2).enumerate() {
            let want = reference_halve(&pair[0]);
            assert_eq!(
                pair[1].dimensions(),
                want.dimensions(),
                "{width}×{height} level {}",
                k + 1
            );
            let off = pair[1]
                .pixels()
                .zip(want.pixels())
                .filter(|(a, b)| a != b)
                .count();
            assert_eq!(
                off,
                0,
                "{width}×{height} level {}: {off} texels differ",
                k + 1
            );
        }
    }
}

#[test]
fn linear_maps_are_averaged_as_stored() {
    let level0 = noisy(16, 16, 3);
    let levels = with_mip_levels(level0.clone(), ColourSpace::Linear);
    let texel = |x: u32, y: u32, c: usize| level0[(x, y)][c] as u32;
    let mean = levels[1][(1, 2)];
    for (c, &value) in mean.0.iter().enumerate() {
        let sum = texel(2, 4, c) + texel(3, 4, c) + texel(2, 5, c) + texel(3, 5, c);
        assert_eq!(value as u32, (sum + 2) / 4);
    }
}

#[test]
fn decoding_gives_what_image_gives() {
    let dir = scratch_dir("texture_decode");
    let rgb = image::DynamicImage::ImageRgba8(noisy(33, 17, 1)).to_rgb8();
    let files = [
        ("rgb.png", image::DynamicImage::ImageRgb8(rgb.clone())),
        ("rgb.jpg", image::DynamicImage::ImageRgb8(rgb.clone())),
        ("rgba.png", image::DynamicImage::ImageRgba8(noisy(5, 7, 2))),
        (
            "grey.png",
            image::DynamicImage::ImageLuma8(image::DynamicImage::ImageRgb8(rgb).to_luma8()),
        ),
        (
            "deep.png",
            image::DynamicImage::ImageRgba16(
                image::DynamicImage::ImageRgba8(noisy(4, 4, 3)).to_rgba16(),
            ),
        ),
    ];
    for (name, image) in files {
        let path = dir.join(name);
        image.save(&path).unwrap();
        let want = image::open(&path).unwrap().to_rgba8();
        assert_eq!(texture::read_rgba(&path).unwrap(), want, "{name}");
    }
}

/// Reads back every level of a texture (for a cube map, of one face).
fn read_levels(
    gl: &glow::Context,
    target: u32,
    bind: u32,
    texture: glow::Texture,
    levels: &[image::RgbaImage],
) -> Vec<Vec<u8>> {
    // SAFETY: `texture` is a live texture of this context, made for `bind`.
    unsafe {
        gl.bind_texture(bind, Some(texture));
        gl.pixel_store_i32(glow::PACK_ALIGNMENT, 1);
    }
    let read = levels
        .iter()
        .enumerate()
        .map(|(level, image)| {
            let level = level as i32;
            let size = [glow::TEXTURE_WIDTH, glow::TEXTURE_HEIGHT].map(|p| {
                // SAFETY: reads a size of the texture bound above.
                unsafe { gl.get_tex_level_parameter_i32(target, level, p) as u32 }
            });
            // GL writes the whole level, unchecked: `texels` must hold it.
            assert_eq!(size, [image.width(), image.height()], "level {level}");
            let mut texels = vec![0u8; image.as_raw().len()];
            let pack = glow::PixelPackData::Slice(Some(&mut texels));
            // SAFETY: `texels` holds this level's RGBA bytes (its size is checked above),
            // packed with no row padding (PACK_ALIGNMENT 1).
            unsafe { gl.get_tex_image(target, level, glow::RGBA, glow::UNSIGNED_BYTE, pack) };
            texels
        })
        .collect();
    // SAFETY: unbinding needs only the current context.
    unsafe { gl.bind_texture(bind, None) };
    read
}

#[test]
fn gl_gets_every_level_and_they_are_close_to_llvmpipes_own() {
    let context = HeadlessContext::new().unwrap();
    let gl = &context.gl;
    let dir = scratch_dir("texture_levels");
    let path = dir.join("colour.png");
    noisy(64, 32, 9).save(&path).unwrap();
    let mut flipped = texture::read_rgba(&path).unwrap();
    image::imageops::flip_vertical_in_place(&mut flipped);
    let levels = with_mip_levels(flipped.clone(), ColourSpace::Srgb);
    let ours = texture::load_texture(gl, &path, ColourSpace::Srgb).unwrap();
    let uploaded = read_levels(gl, glow::TEXTURE_2D, glow::TEXTURE_2D, *ours, &levels);
    for (level, (read, want)) in uploaded.iter().zip(&levels).enumerate() {
        assert_eq!(read, want.as_raw(), "level {level} as uploaded");
    }

    // The same image through glGenerateMipmap: the driver may round each level its own
    // way (GL leaves it open), so a few codes either way, never more. (Sizes that are
    // not powers of two differ more: GL leaves their filter open too, and llvmpipe
    // samples between texels where this leaves the odd row or column out.)
    // SAFETY: making a texture needs only the current context.
    let theirs = unsafe { gl.create_texture() }.unwrap();
    let texels = glow::PixelUnpackData::Slice(Some(flipped.as_raw()));
    assert_eq!(flipped.dimensions(), (64, 32));
    // SAFETY: `theirs` was made just above, and `texels` holds the 64×32 RGBA bytes
    // the upload reads (checked above), in rows that meet the default unpack alignment.
    unsafe {
        gl.bind_texture(glow::TEXTURE_2D, Some(theirs));
        gl.tex_image_2d(
            glow::TEXTURE_2D,
            0,
            glow::SRGB8_ALPHA8 as i32,
            64,
            32,
            0,
            glow::RGBA,
            glow::UNSIGNED_BYTE,
            texels,
        );
        gl.generate_mipmap(glow::TEXTURE_2D);
    }
    let generated = read_levels(gl, glow::TEXTURE_2D, glow::TEXTURE_2D, theirs, &levels);
    for (level, (theirs, ours)) in generated.iter().zip(&uploaded).enumerate().skip(1) {
        let worst = theirs
            .iter()
            .zip(ours)
            .map(|(a, b)| a.abs_diff(*b))
            .max()
            .unwrap();
        assert!(
            worst <= 4,
            "level {level}: glGenerateMipmap differs by up to {worst} codes"
        );
    }
}

#[test]
fn a_cube_map_gets_every_level_of_every_face() {
    let context = HeadlessContext::new().unwrap();
    let gl = &context.gl;
    let dir = scratch_dir("cube_levels");
    for (k, face) in CUBE_FACES.iter().enumerate() {
        noisy(16, 16, k as u32)
            .save(dir.join(format!("{face}.png")))
            .unwrap();
    }
    let cube = texture::load_cube_map(gl, &dir).unwrap();
    let faces = lab_render::texture::read_cube_faces(&dir).unwrap();
    for (k, face) in faces.into_iter().enumerate() {
        let levels = with_mip_levels(face, ColourSpace::Srgb);
        let target = glow::TEXTURE_CUBE_MAP_POSITIVE_X + k as u32;
        let read = read_levels(gl, target, glow::TEXTURE_CUBE_MAP, *cube, &levels);
        for (level, (read, want)) in read.iter().zip(&levels).enumerate() {
            assert_eq!(read, want.as_raw(), "face {} level {level}", CUBE_FACES[k]);
        }
    }
}

#[test]
fn cube_map_errors_name_the_first_bad_face_in_order() {
    let context = HeadlessContext::new().unwrap();
    let dir = scratch_dir("cube_errors");
    let save = |face: &str, size: u32| {
        noisy(size, size, 0)
            .save(dir.join(format!("{face}.png")))
            .unwrap()
    };
    for face in CUBE_FACES {
        save(face, 8);
    }
    let error = |dir: &std::path::Path| {
        format!(
            "{:#}",
            texture::load_cube_map(&context.gl, dir).unwrap_err()
        )
    };
    // Later faces are bad in other ways; the first bad one in order is named.
    save("posz", 4);
    std::fs::write(dir.join("negz.png"), b"garbage").unwrap();
    std::fs::remove_file(dir.join("posy.png")).unwrap();
    assert!(error(&dir).contains("posy"), "{}", error(&dir));
    save("posy", 8);
    assert!(
        error(&dir).contains("posz.png is 4×4 but posx is 8×8"),
        "{}",
        error(&dir)
    );
    save("posz", 8);
    assert!(error(&dir).contains("negz.png"), "{}", error(&dir));
    image::RgbaImage::new(8, 4)
        .save(dir.join("posx.png"))
        .unwrap();
    assert!(
        error(&dir).contains("posx.png is 8×4: faces must be square"),
        "{}",
        error(&dir)
    );
}
