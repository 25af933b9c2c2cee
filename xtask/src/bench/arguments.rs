//! The bench's command line: its flags, and the modes its child processes run in.

use std::path::PathBuf;

use super::window_frame_child;

/// The sections `--only` picks from, in the order they run.
const SECTIONS: [&str; 12] = [
    "phases",
    "startup",
    "debug",
    "scene",
    "window-frame",
    "required",
    "cubemap",
    "frame",
    "obj",
    "reload",
    "probe",
    "compile-level",
];

#[derive(clap::Args)]
#[command(args_conflicts_with_subcommands = true, disable_help_subcommand = true)]
pub struct Arguments {
    #[command(subcommand)]
    pub(super) mode: Option<Mode>,
    #[command(flatten)]
    pub(super) flags: Flags,
}

#[derive(clap::Args)]
pub(super) struct Flags {
    /// Also time a cold build (minutes)
    #[arg(long)]
    pub(super) build: bool,
    /// Timed frames per step
    #[arg(long, value_name = "N", default_value_t = 300)]
    pub(super) frames: usize,
    /// Start-ups and loads per row
    #[arg(long, value_name = "N", default_value_t = 5)]
    pub(super) runs: usize,
    /// Only these sections, e.g. frame,reload
    #[arg(long, value_name = "SECTIONS", value_delimiter = ',', value_parser = SECTIONS)]
    pub(super) only: Option<Vec<String>>,
    /// Print only; leave docs/performance.md as it is
    #[arg(long = "no-write", action = clap::ArgAction::SetFalse)]
    pub(super) write: bool,
    /// Release step binaries of an earlier build, run in turns with the current ones in
    /// the `required` rows
    #[arg(long, value_name = "DIR")]
    pub(super) before: Option<PathBuf>,
}

/// The modes of this program that the bench runs as its child processes, and the
/// instruction count of a shader edit.
#[derive(clap::Subcommand)]
pub(super) enum Mode {
    /// One step 9 shader edit and its frames, for callgrind (see edit_count.rs)
    #[command(long_flag = "edit-count")]
    EditCount {
        /// A piece taken out of the shader: no-cube-map, no-2d-maps, no-maps, no-pow or
        /// texcoord
        piece: Option<String>,
    },
    #[command(long_flag = "load-obj", hide = true)]
    LoadObj { path: PathBuf },
    #[command(long_flag = "load-obj-tobj", hide = true)]
    LoadObjTobj { path: PathBuf },
    #[command(long_flag = "compile-level-child", hide = true)]
    CompileLevelChild { folder: PathBuf },
    #[command(long_flag = "window-frame-child", hide = true)]
    WindowFrameChild(window_frame_child::Arguments),
}

impl Flags {
    pub(super) fn wants(&self, section: &str) -> bool {
        self.only
            .as_ref()
            .is_none_or(|only| only.iter().any(|s| s == section))
    }
}
