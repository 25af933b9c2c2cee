//! Which file is a cube map's face: the one rule that the lab's renderer and the
//! reference both follow, so that they show the same sky. A face is `posx.png`,
//! `posx.jpg` or `posx.jpeg` in any case (`POSX.PNG`, as some tools write). Where a
//! folder has more than one of them, `.png` comes before `.jpg` before `.jpeg`, then
//! the lower-case name, then the name's order; the others are named, for the lab to
//! warn about.

use std::fmt;
use std::path::{Path, PathBuf};

/// The six faces in GL's order (`TEXTURE_CUBE_MAP_POSITIVE_X + i`).
pub const CUBE_FACES: [&str; 6] = ["posx", "negx", "posy", "negy", "posz", "negz"];

/// The extensions a face may have, in the order they are preferred.
const EXTENSIONS: [&str; 3] = ["png", "jpg", "jpeg"];

/// A face's file, and the other files that could have been it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FaceFile {
    pub path: PathBuf,
    /// Other image files of the same face in the folder, not used.
    pub ignored: Vec<PathBuf>,
}

/// Why a folder has no usable file for a face.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum FaceProblem {
    /// The folder cannot be read (missing, or not a folder).
    NoFolder,
    /// No file of that face at all; the path is the one expected.
    Missing(PathBuf),
    /// A folder where the face should be.
    Folder(PathBuf),
    /// A link that loops or whose target is missing.
    BrokenLink(PathBuf),
    /// A file of that face in a format that is not read.
    Format(PathBuf),
}

impl fmt::Display for FaceProblem {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        let expected = format!("a cube map folder needs all of {}", CUBE_FACES.join(" "));
        match self {
            FaceProblem::NoFolder => write!(f, "the cube map folder cannot be read"),
            FaceProblem::Missing(path) => {
                let face = path.file_stem().unwrap_or_default().to_string_lossy();
                write!(
                    f,
                    "cube map face missing: {} (expected {face}.png or {face}.jpg; {expected})",
                    path.display()
                )
            }
            FaceProblem::Folder(path) => write!(
                f,
                "cube map face {} is a folder, not an image ({expected})",
                path.display()
            ),
            FaceProblem::BrokenLink(path) => write!(
                f,
                "cube map face {} is a link that loops or whose target is missing ({expected})",
                path.display()
            ),
            FaceProblem::Format(path) => write!(
                f,
                "cube map face {}: this format is not read; convert it to .png or .jpg \
                 ({expected})",
                path.display()
            ),
        }
    }
}

/// Where the file's extension comes in [`EXTENSIONS`], if it is one of them.
fn extension_rank(path: &Path) -> Option<usize> {
    let extension = path.extension()?.to_string_lossy().to_ascii_lowercase();
    EXTENSIONS.iter().position(|e| *e == extension)
}

/// The file of face `face` (one of [`CUBE_FACES`]) in `folder`.
pub fn face_file(folder: &Path, face: &str) -> Result<FaceFile, FaceProblem> {
    let entries = std::fs::read_dir(folder).map_err(|_| FaceProblem::NoFolder)?;
    let mut candidates: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.file_stem().is_some_and(|s| s.eq_ignore_ascii_case(face)))
        .collect();
    // The preferred first: by extension, then the lower-case name, then by name.
    candidates.sort_by_key(|p| {
        let lower = p.file_name().is_some_and(|n| {
            let n = n.to_string_lossy();
            n == n.to_ascii_lowercase()
        });
        (
            extension_rank(p).unwrap_or(EXTENSIONS.len()),
            !lower,
            p.clone(),
        )
    });
    let readable = |p: &&PathBuf| extension_rank(p).is_some() && p.is_file();
    let mut images = candidates.iter().filter(readable);
    if let Some(path) = images.next() {
        return Ok(FaceFile {
            path: path.clone(),
            ignored: images.cloned().collect(),
        });
    }
    Err(match candidates.first() {
        Some(path) if extension_rank(path).is_some() && path.is_dir() => {
            FaceProblem::Folder(path.clone())
        }
        Some(path) if extension_rank(path).is_some() => FaceProblem::BrokenLink(path.clone()),
        Some(path) => FaceProblem::Format(path.clone()),
        None => FaceProblem::Missing(folder.join(format!("{face}.png"))),
    })
}

/// The six faces' files of a folder, in [`CUBE_FACES`] order; the first problem found.
pub fn face_files(folder: &Path) -> Result<Vec<FaceFile>, FaceProblem> {
    CUBE_FACES
        .iter()
        .map(|face| face_file(folder, face))
        .collect()
}
