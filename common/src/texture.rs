//! Textures and cube maps: colour maps are sRGB, data maps linear, all mipmapped.
//!
//! Loading is tuned for big cube maps (six 2048² JPEGs is 100 MB of texels): the faces
//! are decoded on worker threads straight into RGBA buffers, their mipmaps made there
//! too (by the `kernels` crate, optimised even in debug builds), and each texture's
//! storage is allocated once.

mod decode;
mod limits;

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc;

use anyhow::{anyhow, bail, Result};
use glow::HasContext;

use decode::read_rgba_within;
pub use decode::{read_rgba, MAX_IMAGE_SIDE};
pub use limits::gl_limit;
use limits::{check_cube_map_fits, check_texture_fits, check_upload, clear_gl_errors};
/// `level0` followed by its mip levels down to 1×1, each texel the mean of a 2×2 block
/// of the level above: in linear light for an sRGB texture's colour channels, as stored
/// for alpha and data.
pub fn with_mip_levels(level0: image::RgbaImage, space: ColourSpace) -> Vec<image::RgbaImage> {
    kernels::mipmap::with_mip_levels(level0, space == ColourSpace::Srgb)
}

/// How the texels are to be read: colours are stored sRGB-encoded, data is not.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ColourSpace {
    Srgb,
    Linear,
}

/// The six faces in GL's order (`TEXTURE_CUBE_MAP_POSITIVE_X + i`).
pub const CUBE_FACES: [&str; 6] = ["posx", "negx", "posy", "negy", "posz", "negz"];

/// Uploads a 2D texture, mipmapped, LINEAR_MIPMAP_LINEAR and REPEAT, as the lab's ObjModel.
pub fn load_texture(gl: &glow::Context, path: &Path, space: ColourSpace) -> Result<glow::Texture> {
    let max_side = gl_limit(gl, glow::MAX_TEXTURE_SIZE);
    check_texture_fits(gl, path, max_side)?;
    let mut image = read_rgba_within(path, max_side)?;
    // OBJ texture coordinates have v = 0 at the bottom, images store the top row first.
    let (width, height) = image.dimensions();
    kernels::texels::flip_rows(&mut image, width as usize * 4);
    let levels = with_mip_levels(image, space);
    clear_gl_errors(gl);
    let texture = upload_2d(gl, &levels, space);
    if let Err(e) = check_upload(gl) {
        unsafe { gl.delete_texture(texture) };
        bail!(
            "texture {} ({width}×{height}) could not be uploaded: {e}",
            path.display()
        );
    }
    Ok(texture)
}

/// A 1×1 texture of one colour, for maps a material does not have.
pub fn solid_texture(gl: &glow::Context, rgba: [u8; 4], space: ColourSpace) -> glow::Texture {
    let image = image::RgbaImage::from_raw(1, 1, rgba.to_vec()).expect("one texel");
    upload_2d(gl, &[image], space)
}

/// White as a colour map: 1 wherever it is sampled, like [`solid_texture`], but sRGB and
/// mipmapped (2×2 and 1×1) like the colour maps it stands in for. llvmpipe compiles a
/// program once per combination of texture kinds it is drawn with, so a model whose
/// materials mix a real map and this default then costs one compile, not two: half the
/// wait after a shader edit, and at start-up.
pub fn white_colour_map(gl: &glow::Context) -> glow::Texture {
    let image = image::RgbaImage::from_pixel(2, 2, image::Rgba([255; 4]));
    upload_2d(
        gl,
        &with_mip_levels(image, ColourSpace::Srgb),
        ColourSpace::Srgb,
    )
}

/// Uploads every level given, level 0 first.
fn upload_2d(gl: &glow::Context, levels: &[image::RgbaImage], space: ColourSpace) -> glow::Texture {
    unsafe {
        let texture = gl.create_texture().expect("create texture");
        gl.bind_texture(glow::TEXTURE_2D, Some(texture));
        let storage = allocate(gl, glow::TEXTURE_2D, levels, space);
        for (level, image) in levels.iter().enumerate() {
            upload_level(gl, glow::TEXTURE_2D, level, image, space, storage);
        }
        let parameters = [
            (glow::TEXTURE_MIN_FILTER, glow::LINEAR_MIPMAP_LINEAR),
            (glow::TEXTURE_MAG_FILTER, glow::LINEAR),
            (glow::TEXTURE_WRAP_S, glow::REPEAT),
            (glow::TEXTURE_WRAP_T, glow::REPEAT),
        ];
        for (name, value) in parameters {
            gl.tex_parameter_i32(glow::TEXTURE_2D, name, value as i32);
        }
        gl.bind_texture(glow::TEXTURE_2D, None);
        texture
    }
}

/// Allocates all levels at once where the context can (GL 4.2 or ARB_texture_storage):
/// Mesa otherwise allocates per image, then again when the texture is first drawn and
/// copies it all (for a big cube map, much more memory touched). `false` when it
/// cannot, and each level is then specified with `glTexImage2D`.
unsafe fn allocate(
    gl: &glow::Context,
    target: u32,
    levels: &[image::RgbaImage],
    space: ColourSpace,
) -> bool {
    let version = gl.version();
    let has_storage = (version.major, version.minor) >= (4, 2)
        || gl.supported_extensions().contains("GL_ARB_texture_storage");
    if has_storage {
        let (width, height) = levels[0].dimensions();
        let count = levels.len() as i32;
        let format = internal_format(space);
        gl.tex_storage_2d(target, count, format, width as i32, height as i32);
    }
    has_storage
}

unsafe fn upload_level(
    gl: &glow::Context,
    target: u32,
    level: usize,
    image: &image::RgbaImage,
    space: ColourSpace,
    allocated: bool,
) {
    let (width, height) = (image.width() as i32, image.height() as i32);
    let texels = glow::PixelUnpackData::Slice(Some(image.as_raw()));
    let (format, kind) = (glow::RGBA, glow::UNSIGNED_BYTE);
    if allocated {
        gl.tex_sub_image_2d(
            target,
            level as i32,
            0,
            0,
            width,
            height,
            format,
            kind,
            texels,
        );
    } else {
        let internal = internal_format(space) as i32;
        gl.tex_image_2d(
            target,
            level as i32,
            internal,
            width,
            height,
            0,
            format,
            kind,
            texels,
        );
    }
}

fn internal_format(space: ColourSpace) -> u32 {
    match space {
        ColourSpace::Srgb => glow::SRGB8_ALPHA8,
        ColourSpace::Linear => glow::RGBA8,
    }
}

/// The file of one face in a cube-map folder: `posx.png` or `posx.jpg` (or `.jpeg`), in
/// any case (`POSX.PNG`, as some tools write). The error says what is there instead:
/// no folder (with the bundled cube maps' names), a folder or a broken link where the
/// face should be, or a face in a format that is not read.
pub fn cube_face_path(folder: &Path, face: &str) -> Result<PathBuf> {
    let expected = format!("a cube map folder needs all of {}", CUBE_FACES.join(" "));
    let entries = match std::fs::read_dir(folder) {
        Ok(entries) => entries,
        Err(_) => return Err(folder_not_found(folder)),
    };
    let mut candidates: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.file_stem().is_some_and(|s| s.eq_ignore_ascii_case(face)))
        .collect();
    candidates.sort();
    let readable = |p: &Path| {
        let extension = p
            .extension()
            .map(|e| e.to_string_lossy().to_ascii_lowercase());
        matches!(extension.as_deref(), Some("png" | "jpg" | "jpeg"))
    };
    if let Some(path) = candidates.iter().find(|p| readable(p) && p.is_file()) {
        return Ok(path.clone());
    }
    match candidates.first() {
        Some(path) if readable(path) && path.is_dir() => bail!(
            "cube map face {} is a folder, not an image ({expected})",
            path.display()
        ),
        Some(path) if readable(path) => bail!(
            "cube map face {} is a link that loops or whose target is missing ({expected})",
            path.display()
        ),
        Some(path) => bail!(
            "cube map face {}: this format is not read; convert it to .png or .jpg ({expected})",
            path.display()
        ),
        None => bail!(
            "cube map face missing: {} (expected {face}.png or {face}.jpg; {expected})",
            folder.join(format!("{face}.png")).display(),
        ),
    }
}

/// A cube map folder that is not there, with the bundled cube maps' names.
fn folder_not_found(folder: &Path) -> anyhow::Error {
    let names = crate::lab::bundled_environments();
    let meant = (names.iter())
        .find(|n| n.eq_ignore_ascii_case(&folder.to_string_lossy()))
        .map_or(String::new(), |n| format!("; did you mean `{n}`?"));
    anyhow!(
        "cube map folder not found: `{}`: give a folder with {} (.png or .jpg), or a \
         bundled cube map: {}{meant}",
        folder.display(),
        CUBE_FACES.join(" "),
        names.join(", ")
    )
}

/// Reads the six faces of a cube-map folder, checking they are square and of one size.
pub(crate) fn read_cube_faces(folder: &Path) -> Result<Vec<image::RgbaImage>> {
    let mut faces = Vec::new();
    read_cube_levels(folder, false, MAX_IMAGE_SIDE, |_, levels| {
        faces.extend(levels);
        Ok(())
    })?;
    Ok(faces)
}

/// Uploads a cube map from a folder of six sRGB faces, mipmapped. Faces are used as
/// stored (top row first): that is the orientation GL's cube-map convention expects.
pub fn load_cube_map(gl: &glow::Context, folder: &Path) -> Result<glow::Texture> {
    let max_side = gl_limit(gl, glow::MAX_CUBE_MAP_TEXTURE_SIZE);
    check_cube_map_fits(gl, folder, max_side)?;
    clear_gl_errors(gl);
    let texture = unsafe { gl.create_texture().map_err(|e| anyhow!(e))? };
    let mut storage = false;
    let uploaded = read_cube_levels(folder, true, max_side, |face, levels| {
        unsafe {
            gl.bind_texture(glow::TEXTURE_CUBE_MAP, Some(texture));
            if face == 0 {
                storage = allocate(gl, glow::TEXTURE_CUBE_MAP, &levels, ColourSpace::Srgb);
            }
            let target = glow::TEXTURE_CUBE_MAP_POSITIVE_X + face as u32;
            for (level, image) in levels.iter().enumerate() {
                upload_level(gl, target, level, image, ColourSpace::Srgb, storage);
            }
        }
        let size = levels[0].width();
        check_upload(gl).map_err(|e| {
            anyhow!(
                "cube map {}: its {size}×{size} faces could not be uploaded: {e}; \
                 try smaller faces (this driver allows at most {max_side}×{max_side}, memory permitting)",
                folder.display()
            )
        })
    });
    unsafe {
        if let Err(e) = uploaded {
            gl.bind_texture(glow::TEXTURE_CUBE_MAP, None);
            gl.delete_texture(texture);
            return Err(e);
        }
        let parameters = [
            (glow::TEXTURE_MIN_FILTER, glow::LINEAR_MIPMAP_LINEAR),
            (glow::TEXTURE_MAG_FILTER, glow::LINEAR),
            (glow::TEXTURE_WRAP_S, glow::CLAMP_TO_EDGE),
            (glow::TEXTURE_WRAP_T, glow::CLAMP_TO_EDGE),
            (glow::TEXTURE_WRAP_R, glow::CLAMP_TO_EDGE),
        ];
        for (name, value) in parameters {
            gl.tex_parameter_i32(glow::TEXTURE_CUBE_MAP, name, value as i32);
        }
        gl.bind_texture(glow::TEXTURE_CUBE_MAP, None);
    }
    Ok(texture)
}

type DecodedFace = Result<(PathBuf, Vec<image::RgbaImage>)>;

/// Decodes the six faces (and, with `mips`, makes their mip levels) on one worker
/// thread per core, taking faces in order, and hands each face's levels to `use_face`
/// on this thread (the GL one) in face order, as soon as it and those before it are
/// ready. The checks and errors are those of reading the faces one by one: the first
/// face in order that is missing, undecodable, not square or not the size of the first.
fn read_cube_levels(
    folder: &Path,
    mips: bool,
    max_side: u32,
    mut use_face: impl FnMut(usize, Vec<image::RgbaImage>) -> Result<()>,
) -> Result<()> {
    if !folder.is_dir() {
        return Err(folder_not_found(folder));
    }
    let cores = std::thread::available_parallelism().map_or(2, |n| n.get());
    let next_face = AtomicUsize::new(0);
    let failed = AtomicBool::new(false);
    let (sender, decoded) = mpsc::channel::<(usize, DecodedFace)>();
    std::thread::scope(|scope| {
        for _ in 0..cores.min(CUBE_FACES.len()) {
            let (sender, next_face, failed) = (sender.clone(), &next_face, &failed);
            scope.spawn(move || loop {
                let face = next_face.fetch_add(1, Ordering::Relaxed);
                if face >= CUBE_FACES.len() || failed.load(Ordering::Relaxed) {
                    break;
                }
                let result = cube_face_path(folder, CUBE_FACES[face]).and_then(|path| {
                    let image = read_rgba_within(&path, max_side)?;
                    let levels = match mips {
                        true => with_mip_levels(image, ColourSpace::Srgb),
                        false => vec![image],
                    };
                    Ok((path, levels))
                });
                if sender.send((face, result)).is_err() {
                    break;
                }
            });
        }
        drop(sender);
        let result = use_in_order(decoded, &mut use_face);
        // Stop the workers early on an error (they finish the face in hand).
        failed.store(result.is_err(), Ordering::Relaxed);
        result
    })
}

fn use_in_order(
    decoded: mpsc::Receiver<(usize, DecodedFace)>,
    use_face: &mut impl FnMut(usize, Vec<image::RgbaImage>) -> Result<()>,
) -> Result<()> {
    let mut waiting: Vec<Option<DecodedFace>> = CUBE_FACES.iter().map(|_| None).collect();
    let mut next = 0;
    let mut first_size = None;
    for (face, result) in decoded {
        waiting[face] = Some(result);
        while let Some(result) = waiting.get_mut(next).and_then(Option::take) {
            let (path, levels) = result?;
            let (width, height) = levels[0].dimensions();
            if width != height {
                bail!(
                    "cube map face {} is {width}×{height}: faces must be square",
                    path.display()
                );
            }
            let first = *first_size.get_or_insert(width);
            if width != first {
                bail!(
                    "cube map face {} is {width}×{height} but {} is {first}×{first}: all faces must be the same size",
                    path.display(),
                    CUBE_FACES[0],
                );
            }
            use_face(next, levels)?;
            next += 1;
        }
    }
    // Fewer faces only when a worker panicked; the scope passes that panic on.
    Ok(())
}
