//! The results as a Markdown table: printed, and written into `docs/performance.md`
//! between two marker lines (the text around them is written by hand).

use std::fmt::Write as _;
use std::path::Path;

use anyhow::Result;

use super::compile_level::{CompileLevel, SETTINGS};
use super::compile_times::BuildResult;
use super::frame::FrameResult;
use super::loads::{CubeMapResult, ObjResult};
use super::reload::ReloadResult;
use super::required::Row as RequiredRow;
use super::startup::StartupResult;
use super::stats::spread_ms;
use super::window_reload::WindowReload;

mod rows;

pub const BEGIN: &str = "<!-- bench results: begin (written by `cargo xtask bench`) -->";
pub const END: &str = "<!-- bench results: end -->";

#[derive(Default)]
pub struct Results {
    pub renderer: String,
    pub machine: String,
    pub startups: Vec<StartupResult>,
    /// The debug build's start against the release build's, in turns.
    pub debug_build: Option<[StartupResult; 2]>,
    /// The lab-like houses.
    pub scenes: Vec<super::scene::SceneResult>,
    pub phases: Vec<(String, f64)>,
    pub cube_map: Option<CubeMapResult>,
    pub frames: Vec<FrameResult>,
    pub objs: Vec<ObjResult>,
    /// The same files with the previous loader (tobj alone).
    pub previous_objs: Vec<ObjResult>,
    pub reload: Option<ReloadResult>,
    /// Save → new shader on screen in the real window, ms, on the ball and a scene.
    pub window_reload: Vec<WindowReload>,
    /// The window's frame interval against the bare window loop and headless.
    pub window_frames: Vec<super::window_frame::WindowFrames>,
    pub compile_level: Option<CompileLevel>,
    pub build: Option<BuildResult>,
    /// Only what the scene requires: start-ups with their peak memory.
    pub required: Vec<RequiredRow>,
    /// A change → the pinned pixel's values shown, in the window.
    pub probe: Vec<super::probe::ProbeRow>,
}

fn obj_numbers(o: &ObjResult) -> String {
    format!(
        "{:.0} ms, {:.2} M triangles/s, peak {:.1} MB = {:.1}× the {:.1} MB of vertex data",
        o.seconds.median * 1000.0,
        o.triangles_per_second() / 1e6,
        o.peak_bytes.saturating_sub(o.before_bytes) as f64 / 1e6,
        o.peak_ratio(),
        o.data_bytes as f64 / 1e6
    )
}

fn verdict(ok: bool) -> &'static str {
    if ok {
        "met"
    } else {
        "**missed**"
    }
}

/// The rows that stand beside a figure of the original Python lab.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Figure {
    /// Start-up to the first frame with the 2048² JPEG cube map.
    StartupCubeMap,
    /// The same with its cube-map cache off.
    StartupCubeMapCacheOff,
    CubeMapLoad,
    AppCpuPerFrame,
    /// The final shader's frame at 960×640, in the house scene.
    FinalFrame,
    /// The 500k-triangle OBJ.
    LargeObj,
    ShaderReload,
}

/// The original program's figures, as measured on it: each with its text in the table,
/// and for the start-ups its time in ms, of which the goal is a quarter.
const ORIGINAL: [(Figure, &str, Option<f64>); 7] = [
    (Figure::StartupCubeMap, "0.99 s", Some(990.0)),
    (Figure::StartupCubeMapCacheOff, "1.53 s", Some(1530.0)),
    (Figure::CubeMapLoad, "0.41–0.50 s", None),
    (Figure::AppCpuPerFrame, "~2.1 ms", None),
    (
        Figure::FinalFrame,
        "median 8.85 ms, p95 11.6 ms (house)",
        None,
    ),
    (Figure::LargeObj, "6.58 s (76k/s), 1.11 GB", None),
    (Figure::ShaderReload, "median 0.47 s", None),
];

/// The original program's figure for a row.
fn original(figure: Figure) -> &'static str {
    ORIGINAL
        .iter()
        .find(|(f, ..)| *f == figure)
        .map_or("", |f| f.1)
}

/// The start-up goal, ms: a quarter of the original's time.
fn startup_goal(figure: Figure) -> Option<f64> {
    let ms = ORIGINAL.iter().find(|(f, ..)| *f == figure)?.2?;
    Some(ms / 4.0)
}

impl Results {
    pub fn markdown(&self) -> String {
        let mut out = String::new();
        let _ = writeln!(
            out,
            "Renderer: `{}`; machine: {}.\n",
            self.renderer, self.machine
        );
        let _ = writeln!(out, "| what | this lab | original Python lab | goal | |");
        let _ = writeln!(out, "|---|---|---|---|---|");
        let rows = [
            self.startup_rows(),
            self.required.iter().map(RequiredRow::markdown).collect(),
            self.debug_build_row().into_iter().collect(),
            self.scene_rows(),
            self.cube_map_rows(),
            self.frame_rows(),
            self.obj_rows(),
            self.probe_rows(),
            self.reload_rows(),
            self.compile_level_rows(),
            self.build_rows(),
        ];
        for row in rows.iter().flatten() {
            let _ = writeln!(out, "{row}");
        }
        out += &self.frame_table();
        if !self.window_frames.is_empty() {
            out += &super::window_frame::markdown(&self.window_frames);
        }
        out += &self.phase_table();
        out
    }
}

/// Replaces the text between the markers (or adds them at the end, or starts the file).
pub fn write_into(path: &Path, results: &str) -> Result<()> {
    let old = std::fs::read_to_string(path).unwrap_or_default();
    let block = format!("{BEGIN}\n\n{results}\n{END}");
    let new = match (old.find(BEGIN), old.find(END)) {
        (Some(begin), Some(end)) if begin < end => {
            format!("{}{block}{}", &old[..begin], &old[end + END.len()..])
        }
        _ if old.trim().is_empty() => format!("# Performance\n\n{block}\n"),
        _ => format!("{}\n\n{block}\n", old.trim_end()),
    };
    if let Some(folder) = path.parent() {
        std::fs::create_dir_all(folder)?;
    }
    // Whole or not at all: the file's hand-written text around the markers is kept.
    lab_scene::files::write_atomic(path, new.as_bytes())
}
