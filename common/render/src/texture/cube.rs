//! Cube maps: a folder of six faces, decoded on worker threads (which may start before
//! there is a GL context) and uploaded face by face on the GL thread, each face's texels
//! freed as soon as the driver has its copy.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{mpsc, Arc, Mutex};

use anyhow::{anyhow, bail, Result};

use super::limits::{check_cube_map_fits, clear_gl_errors, declared_size};
use crate::gl_name::GlName;

mod upload;
use super::{gl_limit, read_rgba_within, with_mip_levels, ColourSpace};
pub use upload::{CubeMapUpload, Uploading};

/// The six faces in GL's order (`TEXTURE_CUBE_MAP_POSITIVE_X + i`).
pub use reference::faces::CUBE_FACES;
use reference::faces::{FaceFile, FaceProblem};

/// Faces up to this side are decoded before the GL context exists; a bigger one waits
/// for the driver's own size checks, so that a face it refuses is never decoded.
const EARLY_DECODE_SIDE: u32 = 4096;

/// The file of one face in a cube-map folder: `posx.png` or `posx.jpg` (or `.jpeg`), in
/// any case (`POSX.PNG`, as some tools write), by the rule the reference follows too
/// ([`reference::faces::face_file`]). The error says what is there instead: no folder
/// (with the bundled cube maps' names), a folder or a broken link where the face should
/// be, or a face in a format that is not read.
pub fn cube_face_path(folder: &Path, face: &str) -> Result<PathBuf> {
    cube_face_file(folder, face).map(|file| file.path)
}

/// As [`cube_face_path`], with the face's other files that are not used.
fn cube_face_file(folder: &Path, face: &str) -> Result<FaceFile> {
    reference::faces::face_file(folder, face).map_err(|problem| match problem {
        FaceProblem::NoFolder => folder_not_found(folder),
        problem => anyhow!("{problem}"),
    })
}

/// Whether a folder looks like a cube map (it is a folder and has all six face files)
/// without decoding anything: what choosing a cube map costs when no shader samples it.
/// The warnings name the faces that exist more than once, and the files used.
pub fn check_cube_map_folder(folder: &Path) -> Result<Vec<String>> {
    if !folder.is_dir() {
        return Err(folder_not_found(folder));
    }
    let mut doubled = Vec::new();
    for face in CUBE_FACES {
        let file = cube_face_file(folder, face)?;
        if !file.ignored.is_empty() {
            let name = |p: &Path| {
                p.file_name()
                    .unwrap_or_default()
                    .to_string_lossy()
                    .into_owned()
            };
            let ignored: Vec<String> = file.ignored.iter().map(|p| name(p)).collect();
            doubled.push(format!(
                "{} (used) and {}",
                name(&file.path),
                ignored.join(" and ")
            ));
        }
    }
    if doubled.is_empty() {
        return Ok(Vec::new());
    }
    Ok(vec![format!(
        "warning: cube map folder {} has a face more than once: {}. The lab and its probe \
         use .png before .jpg, lower case first; remove or rename the files not used so \
         that the folder says which sky it is",
        folder.display(),
        doubled.join("; ")
    )])
}

/// A cube map folder that is not there, with the bundled cube maps' names.
fn folder_not_found(folder: &Path) -> anyhow::Error {
    let names = lab_scene::assets::bundled_environments();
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
pub fn read_cube_faces(folder: &Path) -> Result<Vec<image::RgbaImage>> {
    let mut faces = Vec::new();
    read_cube_levels(folder, false, super::MAX_IMAGE_SIDE, |_, levels| {
        faces.extend(levels);
        Ok(())
    })?;
    Ok(faces)
}

/// Uploads a cube map from a folder of six sRGB faces, mipmapped. Faces are used as
/// stored (top row first): that is the orientation GL's cube-map convention expects.
pub fn load_cube_map(gl: &Arc<glow::Context>, folder: &Path) -> Result<GlName<glow::Texture>> {
    let max_side = gl_limit(gl, glow::MAX_CUBE_MAP_TEXTURE_SIZE);
    check_cube_map_fits(gl, folder, max_side)?;
    CubeMapDecode::start(folder, max_side).upload(gl)
}

enum Decoded {
    Face(usize, Vec<image::RgbaImage>),
    Done(Result<()>),
}

/// What a decoding thread calls after each face it hands over: the window's wake-up.
type Wake = Arc<Mutex<Option<Arc<dyn Fn() + Send + Sync>>>>;

/// A cube map's faces and mip levels being decoded on worker threads.
pub struct CubeMapDecode {
    folder: PathBuf,
    decoded: mpsc::Receiver<Decoded>,
    wake: Wake,
}

impl CubeMapDecode {
    /// Starts decoding the folder's faces now; [`Self::upload`] takes them.
    pub fn start(folder: &Path, max_side: u32) -> CubeMapDecode {
        CubeMapDecode::start_with(folder, max_side, false)
    }

    fn start_with(folder: &Path, max_side: u32, background: bool) -> CubeMapDecode {
        let (sender, decoded) = mpsc::channel();
        let wake: Wake = Arc::default();
        let (thread_folder, thread_wake) = (folder.to_path_buf(), wake.clone());
        let spawned = std::thread::Builder::new()
            .name("cube map decode".into())
            .spawn(move || {
                let woken = |sent| {
                    let wake = thread_wake.lock().map(|w| w.clone()).ok().flatten();
                    if let Some(wake) = wake {
                        wake();
                    }
                    sent
                };
                if background {
                    lab_scene::threads::background_priority();
                }
                let result = read_cube_levels(&thread_folder, true, max_side, |face, levels| {
                    // The receiver gone means the cube map is no longer wanted.
                    woken(sender.send(Decoded::Face(face, levels)))
                        .map_err(|_| anyhow!("the cube map is no longer wanted"))
                });
                let _ = woken(sender.send(Decoded::Done(result)));
            });
        if let Err(e) = spawned {
            let (sender, failed) = mpsc::channel();
            let _ = sender.send(Decoded::Done(Err(anyhow!("cannot start decoding: {e}"))));
            return CubeMapDecode {
                folder: folder.to_path_buf(),
                decoded: failed,
                wake,
            };
        }
        CubeMapDecode {
            folder: folder.to_path_buf(),
            decoded,
            wake,
        }
    }

    /// Starts decoding before there is a GL context, if the faces are of a size every
    /// driver takes; `None` otherwise (load it with [`load_cube_map`] once there is one).
    /// `background`: the decoding threads give way to the process's others (and to the
    /// X server's), for a window whose first frame does not wait for the cube map.
    pub fn start_early(folder: &Path, background: bool) -> Option<CubeMapDecode> {
        let (width, height) = declared_size(&cube_face_path(folder, CUBE_FACES[0]).ok()?)?;
        (width == height && width <= EARLY_DECODE_SIDE)
            .then(|| CubeMapDecode::start_with(folder, EARLY_DECODE_SIDE, background))
    }

    pub fn folder(&self) -> &Path {
        &self.folder
    }

    /// Uploads the faces as they are decoded, in face order, and makes the texture.
    pub fn upload(self, gl: &Arc<glow::Context>) -> Result<GlName<glow::Texture>> {
        self.begin_upload(gl)?.finish(gl)
    }

    /// Makes the texture, to take the faces one by one with [`CubeMapUpload::next_face`].
    pub fn begin_upload(self, gl: &Arc<glow::Context>) -> Result<CubeMapUpload> {
        let max_side = gl_limit(gl, glow::MAX_CUBE_MAP_TEXTURE_SIZE);
        check_cube_map_fits(gl, &self.folder, max_side)?;
        clear_gl_errors(gl);
        let texture = GlName::create(gl)?;
        Ok(CubeMapUpload {
            decode: self,
            texture,
            max_side,
            storage: false,
            faces: 0,
        })
    }
}

type DecodedFace = Result<(PathBuf, Vec<image::RgbaImage>)>;

/// Decodes the six faces (and, with `mips`, makes their mip levels) on one worker
/// thread per core, taking faces in order, and hands each face's levels to `use_face`
/// on this thread in face order, as soon as it and those before it are ready. The checks
/// and errors are those of reading the faces one by one: the first face in order that
/// is missing, undecodable, not square or not the size of the first.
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
