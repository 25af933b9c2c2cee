//! The one write path: every file the program writes (screenshots, window captures,
//! settings, `--check`'s report and heat maps, the handout, exercise files) is written
//! into a temporary file in its folder, flushed to the disk and renamed over the
//! target, so that a full disk, a quota or a killed process leaves the old file (or
//! none) and never a cut one. A symbolic link at the target's name is replaced, not
//! followed: a link someone else put in the output folder cannot make the program
//! write outside it.

use std::fs::OpenOptions;
use std::io::{ErrorKind, Write};
use std::path::{Path, PathBuf};

use anyhow::{anyhow, bail, Context as _, Result};

/// A file that could not be written, and why in words; the old file, if any, is kept.
/// It stays the error's root under any context added, so that a caller can tell "the
/// program could not write" from its other failures (the check's child does).
#[derive(Debug)]
pub struct WriteError {
    pub path: PathBuf,
    pub why: String,
}

impl std::fmt::Display for WriteError {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        write!(f, "cannot write {}: {}", self.path.display(), self.why)
    }
}

impl std::error::Error for WriteError {}

/// Ignores `SIGXFSZ`, the signal a write past the file-size limit (`ulimit -f`, some
/// quotas) sends, whose default kills the process with no message and half a file.
/// Ignored, the write fails with `EFBIG` instead and becomes a [`WriteError`] naming the
/// file. Every `main` calls it first; the check's render children inherit it.
pub fn ignore_file_size_signal() {
    // SAFETY: setting a signal's disposition to SIG_IGN installs no handler, and runs
    // before any thread that could write is started.
    #[cfg(unix)]
    unsafe {
        libc::signal(libc::SIGXFSZ, libc::SIG_IGN);
    }
}

/// The image formats the program can write, by extension; anything else is refused
/// before a file is made.
pub fn image_format(path: &Path) -> Result<image::ImageFormat> {
    let extension = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase());
    match extension.as_deref() {
        Some("png") => Ok(image::ImageFormat::Png),
        Some("jpg" | "jpeg") => Ok(image::ImageFormat::Jpeg),
        _ => bail!(
            "cannot write {}: give a .png (or .jpg) name; other image formats are not supported",
            path.display()
        ),
    }
}

/// Encodes an image in the format its name asks for, in memory.
pub fn encode_image(image: &image::RgbImage, path: &Path) -> Result<Vec<u8>> {
    let format = image_format(path)?;
    let mut bytes = std::io::Cursor::new(Vec::new());
    image
        .write_to(&mut bytes, format)
        .with_context(|| format!("cannot encode {}", path.display()))?;
    Ok(bytes.into_inner())
}

/// Writes an image (PNG or JPEG, by its name) whole or not at all, as [`write_atomic`].
pub fn save_image(image: &image::RgbImage, path: &Path) -> Result<()> {
    write_atomic(path, &encode_image(image, path)?)
}

/// Writes `bytes` to `path` whole or not at all, replacing what is there: a regular
/// file (whose permissions the new one keeps) or a symbolic link (replaced itself; what
/// it pointed to is left untouched). A folder, device or pipe there is an error. On any
/// error the temporary file is removed and the error is a [`WriteError`].
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    write_via_temporary(path, bytes, Place::Replace)
}

/// Writes `bytes` to `path` whole or not at all, only if nothing is there: a file (or a
/// link) made meanwhile is never replaced, and is an error. For files that are the
/// user's once made (an exercise file).
pub fn write_new(path: &Path, bytes: &[u8]) -> Result<()> {
    write_via_temporary(path, bytes, Place::New)
}

#[derive(Clone, Copy, PartialEq)]
enum Place {
    Replace,
    New,
}

fn write_via_temporary(path: &Path, bytes: &[u8], place: Place) -> Result<()> {
    let fail = |why: String| {
        anyhow!(WriteError {
            path: path.to_path_buf(),
            why,
        })
    };
    // Not followed: a link is replaced, so what it names is never the one written.
    let existing = std::fs::symlink_metadata(path).ok();
    let mut permissions = None;
    if let Some(metadata) = &existing {
        let kind = metadata.file_type();
        if kind.is_dir() {
            return Err(fail("it is a folder, not a file; give a file name".into()));
        }
        if !kind.is_file() && !kind.is_symlink() {
            return Err(fail(
                "it is not a regular file (a device, pipe or socket); give a file name".into(),
            ));
        }
        if place == Place::New {
            return Err(fail("a file is already there; it is left as it is".into()));
        }
        // The old file's permissions, so that a file kept private (0600) stays so.
        permissions = kind.is_file().then(|| metadata.permissions());
    }
    let folder = match path.parent() {
        Some(folder) if !folder.as_os_str().is_empty() => folder.to_path_buf(),
        _ => PathBuf::from("."),
    };
    if !folder.is_dir() {
        let why = if folder.exists() {
            format!("{} is not a folder", folder.display())
        } else {
            format!("the folder {} does not exist", folder.display())
        };
        return Err(fail(why));
    }
    let name = path
        .file_name()
        .ok_or_else(|| fail("it names no file".into()))?;
    let temporary = folder.join(temporary_name(&name.to_string_lossy()));
    let written = (|| -> std::io::Result<()> {
        let mut file = OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&temporary)?;
        if let Some(permissions) = permissions {
            file.set_permissions(permissions)?;
        }
        file.write_all(bytes)?;
        file.sync_all()?;
        drop(file);
        match place {
            Place::Replace => std::fs::rename(&temporary, path),
            // A hard link fails where a name exists, which a rename would replace.
            Place::New => std::fs::hard_link(&temporary, path),
        }
    })();
    // After a rename there is nothing left to remove; after a link, the second name.
    let _ = std::fs::remove_file(&temporary);
    if let Err(e) = written {
        let kept = match (&existing, place) {
            (Some(_), Place::Replace) => "the old file is kept",
            (Some(_), Place::New) | (None, _) => "no file was made",
        };
        return Err(fail(format!("{}; {kept}", io_why(&e))));
    }
    // The rename is on the disk once the folder is: best effort, as not every file
    // system lets a folder be synced.
    if let Ok(folder) = std::fs::File::open(&folder) {
        let _ = folder.sync_all();
    }
    Ok(())
}

/// An I/O error in words a student can act on, with the system's own words after.
pub fn io_why(error: &std::io::Error) -> String {
    let hint = match error.kind() {
        ErrorKind::FileTooLarge => {
            "the file is larger than this program may write (a file-size limit, as \
             `ulimit -f` sets, or a full quota): free some space or raise the limit"
        }
        ErrorKind::StorageFull => "the disk is full: free some space and try again",
        ErrorKind::QuotaExceeded => "your disk quota is full: free some space and try again",
        ErrorKind::ReadOnlyFilesystem => {
            "the folder is on a read-only file system: choose another folder"
        }
        ErrorKind::PermissionDenied => {
            "permission denied: choose a folder you may write to, or change its permissions"
        }
        ErrorKind::AlreadyExists => "a file is already there; it is left as it is",
        _ => return error.to_string(),
    };
    format!("{hint} ({error})")
}

/// The longest file name most file systems take, in bytes.
const NAME_MAX: usize = 255;

/// `.NAME.PID-NANOS.partial`, unique to this process and moment (so a stale one from a
/// crash is never in the way), with NAME cut short enough (at a character boundary)
/// that the whole is a name the file system takes even when NAME alone is near the
/// limit.
fn temporary_name(name: &str) -> String {
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.subsec_nanos());
    let suffix = format!(".{}-{nanos}.partial", std::process::id());
    let room = NAME_MAX - 1 - suffix.len();
    let mut end = name.len().min(room);
    while !name.is_char_boundary(end) {
        end -= 1;
    }
    format!(".{}{suffix}", &name[..end])
}

/// Makes the folder `dir` (and those above it) for `what` (`--report`, say) to write
/// into. A file in its place is an error that says so, rather than "File exists".
pub fn make_folder(dir: &Path, what: &str) -> Result<()> {
    if let Ok(metadata) = std::fs::metadata(dir) {
        if !metadata.is_dir() {
            bail!(
                "cannot write {what} into {}: it is a file, not a folder; give a folder \
                 name, or move the file away",
                dir.display()
            );
        }
        return Ok(());
    }
    std::fs::create_dir_all(dir).map_err(|e| {
        let blocked = dir
            .ancestors()
            .skip(1)
            .find(|a| a.is_file())
            .map_or(String::new(), |a| {
                format!(": {} is a file, not a folder", a.display())
            });
        anyhow!(
            "cannot make the folder {} for {what}{blocked}: {}",
            dir.display(),
            io_why(&e)
        )
    })
}

/// Removes from `dir` the files whose names `ours` accepts, when `dir` is one this
/// program wrote (it holds `marker`, a file it writes last): a folder used again then
/// holds only the new run's files, and a folder of the user's is left alone. Returns
/// whether it was ours.
pub fn clear_own_files(dir: &Path, marker: &str, ours: impl Fn(&str) -> bool) -> Result<bool> {
    if !dir.join(marker).is_file() {
        return Ok(false);
    }
    let entries =
        std::fs::read_dir(dir).with_context(|| format!("cannot read {}", dir.display()))?;
    for entry in entries.filter_map(|e| e.ok()) {
        let name = entry.file_name().to_string_lossy().into_owned();
        if ours(&name) && entry.file_type().is_ok_and(|t| t.is_file()) {
            std::fs::remove_file(entry.path())
                .with_context(|| format!("cannot remove the old {}", entry.path().display()))?;
        }
    }
    Ok(true)
}
