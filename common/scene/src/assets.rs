//! The bundled models and cube maps (`assets/` beside this crate), and how a cube map's
//! name or folder is found.

use std::path::{Path, PathBuf};

/// The bundled models and cube maps.
pub fn assets_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("assets")
}

pub fn default_model_path() -> PathBuf {
    assets_dir().join("models/shader_ball.obj")
}

/// The names of the bundled cube maps.
pub fn bundled_environments() -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(assets_dir().join("envmaps"))
        .map(|entries| {
            entries
                .filter_map(|e| e.ok())
                .filter(|e| e.path().is_dir())
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .collect()
        })
        .unwrap_or_default();
    names.sort();
    names
}

/// A cube map's folder. A path is a path, from where it was written: the working
/// directory for `--envmap`, the file's folder for a settings file (which
/// `settings_file::read` has joined). Only a bare name (`Sky`, no `/` or `.`) for which
/// no such file or folder exists is a bundled cube map's name.
pub fn environment_folder(name_or_dir: &str) -> PathBuf {
    match names_bundled_environment(name_or_dir, Path::new("")) {
        true => assets_dir().join("envmaps").join(name_or_dir),
        false => PathBuf::from(name_or_dir),
    }
}

/// The one rule for a cube map's value written in `base` (the working directory, or a
/// settings file's folder): it names a bundled cube map when it is a bare name (`Sky`,
/// no `/` or `.`), no such file or folder is in `base`, and a bundled one has that name.
pub fn names_bundled_environment(name_or_dir: &str, base: &Path) -> bool {
    let path = Path::new(name_or_dir);
    let mut parts = path.components();
    let bare = matches!(
        (parts.next(), parts.next()),
        (Some(std::path::Component::Normal(_)), None)
    );
    bare && !base.join(path).exists() && assets_dir().join("envmaps").join(path).is_dir()
}
