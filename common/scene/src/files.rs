//! Reading and writing the user's files safely: every file the program reads is a
//! regular file under a size cap (so `/dev/zero` or a FIFO is an error, not a hang or
//! unbounded memory), and every file it writes appears whole or not at all, through
//! one write path ([`write_atomic`]); what it prints goes through [`print`].

use std::fs::{File, OpenOptions};
use std::io::Read;
use std::path::{Path, PathBuf};

use anyhow::{anyhow, bail, Context as _, Result};

mod stdout;
mod write;
pub use stdout::{print, stdout_error};
pub use write::{
    clear_own_files, encode_image, ignore_file_size_signal, image_format, make_folder, save_image,
    write_atomic, write_new, WriteError,
};

/// `error` about a path that came from the environment variable `variable` (naming
/// `what`), with the variable named and what to do, when it is set.
pub fn from_variable(error: anyhow::Error, variable: &str, what: &str) -> anyhow::Error {
    match std::env::var_os(variable).filter(|v| !v.is_empty()) {
        Some(value) => error.context(format!(
            "{variable}={} names {what}: make it name a folder you may write to, or unset \
             it to use the default",
            value.to_string_lossy()
        )),
        None => error,
    }
}

/// What kind of file is read, with its size cap.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// A GLSL shader: 1 MiB, far more than any lab shader.
    Shader,
    /// A settings TOML file: 1 MiB.
    Settings,
    /// An OBJ model: 1 GiB, room for models many times the 500k-triangle benchmark one.
    Model,
    /// An MTL material library: 16 MiB.
    Materials,
    /// A PNG or JPEG file: 256 MiB (what is decoded is capped separately, by its size).
    Image,
}

impl Kind {
    /// The largest file of this kind that is read, in bytes.
    pub const fn cap(self) -> u64 {
        const MIB: u64 = 1 << 20;
        match self {
            Kind::Shader | Kind::Settings => MIB,
            Kind::Model => 1024 * MIB,
            Kind::Materials => 16 * MIB,
            Kind::Image => 256 * MIB,
        }
    }

    fn noun(self) -> &'static str {
        match self {
            Kind::Shader => "shader",
            Kind::Settings => "settings file",
            Kind::Model => "model",
            Kind::Materials => "material library",
            Kind::Image => "image",
        }
    }
}

/// The files in `folder` whose extension is `extension`, sorted by name (the lab names
/// its figures and mistakes `NN-…` so that this is their order).
pub fn with_extension(folder: &Path, extension: &str) -> std::io::Result<Vec<PathBuf>> {
    let mut paths: Vec<PathBuf> = std::fs::read_dir(folder)?
        .filter_map(|entry| entry.ok().map(|e| e.path()))
        .filter(|path| path.extension().is_some_and(|e| e == extension))
        .collect();
    paths.sort();
    Ok(paths)
}

/// Opens a file to read, checking that it is a regular file within the cap. The file is
/// opened without waiting for a writer, so a FIFO is refused rather than blocking.
pub fn open(path: &Path, kind: Kind) -> Result<(File, u64)> {
    let noun = kind.noun();
    let metadata = std::fs::metadata(path)
        .with_context(|| format!("cannot read {noun} {}: check the path", path.display()))?;
    check_regular(path, kind, &metadata)?;
    let mut options = OpenOptions::new();
    options.read(true);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        options.custom_flags(libc::O_NONBLOCK);
    }
    let file = options
        .open(path)
        .with_context(|| format!("cannot read {noun} {}", path.display()))?;
    // Checked again on the file opened, in case the path changed in between.
    let metadata = file
        .metadata()
        .with_context(|| format!("cannot read {noun} {}", path.display()))?;
    check_regular(path, kind, &metadata)?;
    Ok((file, metadata.len()))
}

fn check_regular(path: &Path, kind: Kind, metadata: &std::fs::Metadata) -> Result<()> {
    let noun = kind.noun();
    if metadata.is_dir() {
        bail!(
            "cannot read {noun} {}: it is a folder, not a file",
            path.display()
        );
    }
    if !metadata.is_file() {
        bail!(
            "cannot read {noun} {}: it is not a regular file (a device, pipe or socket)",
            path.display()
        );
    }
    if metadata.len() > kind.cap() {
        bail!(
            "cannot read {noun} {}: it is {} MiB, more than the {} MiB a {noun} may be",
            path.display(),
            metadata.len().div_ceil(1 << 20),
            kind.cap() >> 20
        );
    }
    Ok(())
}

/// The whole file as bytes: a regular file within the cap, or an error naming it.
pub fn read(path: &Path, kind: Kind) -> Result<Vec<u8>> {
    let (file, length) = open(path, kind)?;
    let mut bytes = Vec::with_capacity(length as usize);
    // One byte more than the cap is how a file that grew since the check is noticed.
    file.take(kind.cap() + 1)
        .read_to_end(&mut bytes)
        .with_context(|| format!("cannot read {} {}", kind.noun(), path.display()))?;
    if bytes.len() as u64 > kind.cap() {
        bail!(
            "cannot read {} {}: it grew past the {} MiB cap while being read",
            kind.noun(),
            path.display(),
            kind.cap() >> 20
        );
    }
    Ok(bytes)
}

/// The whole file as UTF-8 text, without a byte-order mark. Text that is not UTF-8 is
/// an error naming the line, for the binary file given by mistake.
pub fn read_text(path: &Path, kind: Kind) -> Result<String> {
    let bytes = read(path, kind)?;
    text_of(path, kind, bytes)
}

/// `bytes` as UTF-8 text without a byte-order mark; the error names the file and line.
pub fn text_of(path: &Path, kind: Kind, bytes: Vec<u8>) -> Result<String> {
    let mut text = String::from_utf8(bytes).map_err(|e| {
        let good = e.utf8_error().valid_up_to();
        let line = line_of(e.as_bytes(), good);
        anyhow!(
            "{}:{line}: not UTF-8 text (byte {good}): is it really a {}?",
            path.display(),
            kind.noun()
        )
    })?;
    if text.starts_with('\u{feff}') {
        text.drain(..'\u{feff}'.len_utf8());
    }
    Ok(text)
}

/// The whole file as text, as [`text_lossy`] reads it.
pub fn read_text_lossy(path: &Path, kind: Kind) -> Result<(String, Option<String>)> {
    let bytes = read(path, kind)?;
    text_lossy(path, kind, bytes)
}

/// `bytes` as text without a byte-order mark, for files whose comments and names an
/// old editor or exporter may have written in Latin-1 (`caf\xe9`): UTF-8 where it is,
/// each other byte read as the Latin-1 character it is, with a warning naming the first
/// line with one. Only what cannot be text is refused, naming the file and line: a NUL
/// byte (a binary file) or a UTF-16 byte-order mark.
pub fn text_lossy(path: &Path, kind: Kind, bytes: Vec<u8>) -> Result<(String, Option<String>)> {
    let noun = kind.noun();
    if bytes.starts_with(&[0xff, 0xfe]) || bytes.starts_with(&[0xfe, 0xff]) {
        bail!(
            "{}:1: UTF-16 text, not UTF-8: save the {noun} as UTF-8",
            path.display()
        );
    }
    if let Some(nul) = bytes.iter().position(|&b| b == 0) {
        bail!(
            "{}:{}: a NUL byte (byte {nul}): not UTF-8 text; is it really a {noun}?",
            path.display(),
            line_of(&bytes, nul)
        );
    }
    let bytes = match String::from_utf8(bytes) {
        Ok(text) => return text_of(path, kind, text.into_bytes()).map(|t| (t, None)),
        Err(e) => e.into_bytes(),
    };
    let mut text = String::with_capacity(bytes.len() + bytes.len() / 8);
    let mut first = None;
    for chunk in bytes.utf8_chunks() {
        text.push_str(chunk.valid());
        if !chunk.invalid().is_empty() {
            first.get_or_insert(text.len());
            text.extend(chunk.invalid().iter().map(|&b| b as char));
        }
    }
    let line = first.map_or(1, |at| line_of(text.as_bytes(), at));
    let warning = format!(
        "warning: {}:{line}: this {noun} is not all UTF-8; its other bytes are read as Latin-1 \
         (save it as UTF-8 to be sure of its names)",
        path.display()
    );
    Ok((text_of(path, kind, text.into_bytes())?, Some(warning)))
}

/// The line (from 1) that byte `at` is on.
fn line_of(bytes: &[u8], at: usize) -> usize {
    1 + bytes[..at].iter().filter(|&&b| b == b'\n').count()
}
