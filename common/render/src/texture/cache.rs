//! Texture files loaded once: a file that many materials name (a texture atlas) is
//! decoded and uploaded once per colour space, and a model loaded after another reuses
//! what they share.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::SystemTime;

use anyhow::{anyhow, Result};

use super::{load_texture_from, ColourSpace};
use crate::gl_name::GlName;

/// A file as it is now: its canonical path and, so that an edited file is read again,
/// its modification time and length.
#[derive(Clone, PartialEq, Eq, Hash)]
struct Key {
    path: PathBuf,
    space: ColourSpace,
    stamp: Option<(SystemTime, u64)>,
}

impl Key {
    fn of(path: &Path, space: ColourSpace) -> Key {
        let path = std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf());
        let stamp = std::fs::metadata(&path)
            .ok()
            .and_then(|m| Some((m.modified().ok()?, m.len())));
        Key { path, space, stamp }
    }
}

struct Entry {
    /// The texture, or why it could not be loaded (kept, so a bad file is read once).
    loaded: Result<GlName<glow::Texture>, String>,
    /// Asked for since the last [`TextureCache::start_use`].
    in_use: bool,
}

/// Its textures are deleted when an entry is dropped, or the cache.
#[derive(Default)]
pub struct TextureCache {
    entries: HashMap<Key, Entry>,
    /// Levels decoded before there was a GL context, for the first loads.
    early: HashMap<Key, Vec<image::RgbaImage>>,
}

impl TextureCache {
    /// The texture of a file, loaded the first time it is asked for.
    pub fn get(
        &mut self,
        gl: &Arc<glow::Context>,
        path: &Path,
        space: ColourSpace,
    ) -> Result<glow::Texture> {
        let key = Key::of(path, space);
        let early = self.early.remove(&key);
        let entry = self.entries.entry(key).or_insert_with(|| Entry {
            loaded: load_texture_from(gl, path, space, early).map_err(|e| format!("{e:#}")),
            in_use: false,
        });
        entry.in_use = true;
        match &entry.loaded {
            Ok(texture) => Ok(**texture),
            Err(e) => Err(anyhow!("{e}")),
        }
    }

    /// A file's levels decoded early ([`super::decode_early`]), for its first load. A
    /// file changed since is read again.
    pub fn add_early(&mut self, path: &Path, space: ColourSpace, levels: Vec<image::RgbaImage>) {
        self.early.insert(Key::of(path, space), levels);
    }

    /// Drops the early levels that no load took.
    pub fn forget_early(&mut self) {
        self.early.clear();
    }

    /// How many files were decoded (failures included).
    pub fn len(&self) -> usize {
        self.entries.len()
    }

    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// Marks every texture unused, before a new model asks for its own.
    pub fn start_use(&mut self) {
        for entry in self.entries.values_mut() {
            entry.in_use = false;
        }
    }

    /// Deletes the textures nobody asked for since [`Self::start_use`].
    pub fn drop_unused(&mut self) {
        self.entries.retain(|_, entry| entry.in_use);
    }
}
