//! Decoding PNG and JPEG files to RGBA8, with the size an image declares checked before
//! anything is allocated.

use std::panic::AssertUnwindSafe;
use std::path::Path;

use anyhow::{bail, Result};

use lab_scene::files::{self, Kind};

/// The largest side an image may declare when no GL limit applies (as `--size`).
pub const MAX_IMAGE_SIDE: u32 = 16384;

/// Decodes an image file to RGBA8; the error names the file.
pub fn read_rgba(path: &Path) -> Result<image::RgbaImage> {
    read_rgba_within(path, MAX_IMAGE_SIDE)
}

/// [`read_rgba`] for an image no wider or taller than `max_side` (a GL limit): the size
/// its header declares is checked before anything is allocated, so a small file that
/// claims to be 100000×100000 is an error, not an abort. A panic in the decoder is
/// caught here and is an error naming the file too.
pub fn read_rgba_within(path: &Path, max_side: u32) -> Result<image::RgbaImage> {
    let bytes = files::read(path, Kind::Image)?;
    let decoded = std::panic::catch_unwind(AssertUnwindSafe(|| decode_rgba(&bytes, max_side)));
    match decoded {
        Ok(Ok(image)) => Ok(image),
        Ok(Err(Failure::TooLarge(width, height))) => bail!(
            "image {} is {width}×{height}: larger than the {max_side}×{max_side} a texture may be here",
            path.display()
        ),
        // The image error's own text already has its cause: printed once, not twice.
        Ok(Err(Failure::Image(e))) => bail!(
            "cannot load image {}: {} (is it a PNG or JPEG?)",
            path.display(),
            e.to_string().trim_end()
        ),
        Err(_) => bail!(
            "cannot load image {}: the decoder failed on it (is the file damaged?)",
            path.display()
        ),
    }
}

enum Failure {
    TooLarge(u32, u32),
    Image(image::ImageError),
}

impl From<image::ImageError> for Failure {
    fn from(e: image::ImageError) -> Failure {
        Failure::Image(e)
    }
}

fn decode_rgba(bytes: &[u8], max_side: u32) -> Result<image::RgbaImage, Failure> {
    use image::ImageDecoder;
    let mut reader = image::ImageReader::new(std::io::Cursor::new(bytes))
        .with_guessed_format()
        .map_err(image::ImageError::IoError)?;
    let mut limits = image::Limits::default();
    // The decoder's own buffers: at most what the largest allowed image takes.
    limits.max_alloc = Some(4 * max_side as u64 * max_side as u64 + (64 << 20));
    reader.limits(limits);
    let decoder = reader.into_decoder()?;
    let (width, height) = decoder.dimensions();
    if width > max_side || height > max_side || width == 0 || height == 0 {
        return Err(Failure::TooLarge(width, height));
    }
    let texels = width as usize * height as usize;
    // 8-bit RGB (any colour JPEG) and RGBA are decoded straight into the RGBA buffer:
    // for a big cube map, each extra copy of the faces costs more than the decoding.
    let mut rgba = vec![0u8; texels * 4];
    match decoder.color_type() {
        image::ColorType::Rgb8 => {
            decoder.read_image(&mut rgba[..texels * 3])?;
            kernels::texels::spread_rgb_to_rgba(&mut rgba, texels);
        }
        image::ColorType::Rgba8 => decoder.read_image(&mut rgba)?,
        _ => return Ok(image::DynamicImage::from_decoder(decoder)?.to_rgba8()),
    }
    Ok(image::RgbaImage::from_raw(width, height, rgba).expect("decoded size"))
}
