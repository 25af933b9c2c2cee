//! The results as a Markdown table: printed, and written into `docs/performance.md`
//! between two marker lines (the text around them is written by hand).

use std::fmt::Write as _;
use std::path::Path;

use anyhow::{Context, Result};

use super::compile_level::{CompileLevel, SETTINGS};
use super::compile_times::BuildResult;
use super::frame::FrameResult;
use super::loads::{CubeMapResult, ObjResult};
use super::reload::ReloadResult;
use super::startup::StartupResult;
use super::stats::Summary;
use super::window_reload::WindowReload;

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
    pub required: Vec<super::required::Row>,
    /// A change → the pinned pixel's values shown, in the window.
    pub probe: Vec<super::probe::ProbeRow>,
}

fn spread_ms(s: &Summary) -> String {
    format!(
        "{:.0} ms ({:.0}–{:.0}, n={})",
        s.median, s.min, s.max, s.count
    )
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

/// A `required` row: first frame and peak memory, and the earlier build's in turns.
pub fn required_row(row: &super::required::Row) -> String {
    let numbers = |s: &super::required::Sample| {
        format!(
            "{}, peak {:.0} MB ({:.0}–{:.0})",
            spread_ms(&s.first_frame),
            s.peak_mb.median,
            s.peak_mb.min,
            s.peak_mb.max
        )
    };
    let before = row.before.as_ref().map_or(String::new(), |before| {
        format!(
            "; the earlier build in turns: {}, so {:.2}× sooner and {:.2}× the memory",
            numbers(before),
            before.first_frame.median / row.current.first_frame.median,
            row.current.peak_mb.median / before.peak_mb.median
        )
    });
    format!(
        "| first frame: {} | {}{before} | | | |",
        row.label,
        numbers(&row.current)
    )
}

fn verdict(ok: bool) -> &'static str {
    if ok {
        "met"
    } else {
        "**missed**"
    }
}

impl Results {
    pub fn markdown(&self) -> String {
        let mut out = String::new();
        let w = &mut out;
        let _ = writeln!(
            w,
            "Renderer: `{}`; machine: {}.\n",
            self.renderer, self.machine
        );
        let _ = writeln!(w, "| what | this lab | original Python lab | goal | |");
        let _ = writeln!(w, "|---|---|---|---|---|");
        for s in &self.startups {
            // The goal is a quarter of the original's time; with the cache off that is
            // a quarter of its own cache-off time.
            let (original, limit) = match (s.label.contains("2048"), s.label.contains("cache off"))
            {
                (true, false) => ("0.99 s", Some(247.5)),
                (true, true) => ("1.53 s", Some(382.5)),
                _ => ("", None),
            };
            let target = limit.map_or(String::new(), |l| format!("< {l:.0} ms"));
            let mark = limit.map_or("", |l| verdict(s.first_frame.median < l));
            let _ = writeln!(
                w,
                "| first frame: {} | {} (exit {:.0} ms) | {original} | {target} | {mark} |",
                s.label,
                spread_ms(&s.first_frame),
                s.exit.median
            );
        }
        for row in &self.required {
            let _ = writeln!(w, "{}", required_row(row));
        }
        if let Some([debug, release]) = &self.debug_build {
            let ratio = debug.first_frame.median / release.first_frame.median;
            let _ = writeln!(
                w,
                "| first frame: `--screenshot`, 2048² JPEG cube map and 500k-triangle OBJ, {} \
                 against the {}, in turns | {} against {}: {ratio:.2}× | | ≤ 1.5× | {} |",
                debug.label,
                release.label,
                spread_ms(&debug.first_frame),
                spread_ms(&release.first_frame),
                verdict(ratio <= 1.5)
            );
        }
        for scene in &self.scenes {
            let [release, debug] = &scene.headless;
            let what = format!(
                "{} ({} triangles, 6 materials, one transparent, a 2048² texture; 2048² JPEG cube map)",
                scene.name, scene.triangles
            );
            let ratio = debug.first_frame.median / release.first_frame.median;
            let _ = writeln!(
                w,
                "| first frame: headless `--screenshot`, {what}, release against debug in turns | {} against {}: {ratio:.2}× | | ≤ 1.5× | {} |",
                spread_ms(&release.first_frame),
                spread_ms(&debug.first_frame),
                verdict(ratio <= 1.5)
            );
            if let Some([release, debug]) = &scene.window {
                let ratio = debug.first_frame.median / release.first_frame.median;
                let _ = writeln!(
                    w,
                    "| first frame: window `--frames 1`, {what}, release against debug (`cargo run`) in turns | {} against {}: {ratio:.2}× | | ≤ 1.5× | {} |",
                    spread_ms(&release.first_frame),
                    spread_ms(&debug.first_frame),
                    verdict(ratio <= 1.5)
                );
            }
            let _ = writeln!(
                w,
                "| frame at 960×640, step 9, headless, {what} | median {:.2} ms, p95 {:.2} ms | | | |",
                scene.frame.median, scene.frame.p95
            );
        }
        if let Some(c) = &self.cube_map {
            let _ = writeln!(
                w,
                "| cube map, six 2048² JPEGs: decode | {} | | | |",
                spread_ms(&c.decode)
            );
            let _ = writeln!(
                w,
                "| cube map, six 2048² JPEGs: decode + upload + mipmaps | {} (previous loader {}) | 0.41–0.50 s | | |",
                spread_ms(&c.load),
                spread_ms(&c.previous)
            );
        }
        if let Some(worst) = self
            .frames
            .iter()
            .max_by(|a, b| a.app_cpu_us().total_cmp(&b.app_cpu_us()))
        {
            let _ = writeln!(
                w,
                "| app CPU per frame (worst step, {}) | {:.0} µs | ~2.1 ms | < 300 µs | {} |",
                worst.step,
                worst.app_cpu_us(),
                verdict(worst.app_cpu_us() < 300.0)
            );
        }
        if let Some(worst) = self
            .frames
            .iter()
            .max_by(|a, b| a.overhead_percent().total_cmp(&b.overhead_percent()))
        {
            let _ = writeln!(
                w,
                "| frame time over the bare loop (worst step, {}) | {:+.1} % | | within 5 % | {} |",
                worst.step,
                worst.overhead_percent(),
                verdict(worst.overhead_percent() < 5.0)
            );
        }
        if let Some(last) = self.frames.last() {
            let _ = writeln!(
                w,
                "| frame at 960×640, final shader ({}) | median {:.2} ms, p95 {:.2} ms | median 8.85 ms, p95 11.6 ms (house) | | |",
                last.step, last.lab.median, last.lab.p95
            );
        }
        for o in &self.objs {
            let big = o.triangles > 100_000;
            let previous = self.previous_objs.iter().find(|p| p.name == o.name);
            let before = previous.map_or(String::new(), |p| {
                format!("; previous loader: {}", obj_numbers(p))
            });
            let _ = writeln!(
                w,
                "| OBJ {} ({} triangles, {} vertices, {:.1} MB) | {}{before} | {} | > 3 M/s, < 4× | {} |",
                o.name,
                o.triangles,
                o.vertices,
                o.file_bytes as f64 / 1e6,
                obj_numbers(o),
                if big { "6.58 s (76k/s), 1.11 GB" } else { "" },
                verdict(o.triangles_per_second() > 3e6 && o.peak_ratio() < 4.0)
            );
        }
        super::probe::rows(&self.probe, w);
        for r in &self.window_reload {
            let _ = writeln!(
                w,
                "| shader edit → new shader on screen, in the window (step 9, {}, the driver's default compiles) | median {:.0} ms, p95 {:.0} ms (n={}); with the quick compiles, in turns: median {:.0} ms, p95 {:.0} ms | median 0.47 s | < 50 ms | {} |",
                r.label,
                r.default.median,
                r.default.p95,
                r.default.count,
                r.quick.median,
                r.quick.p95,
                verdict(r.default.median < 50.0)
            );
        }
        if let Some(r) = &self.reload {
            let _ = writeln!(
                w,
                "| shader edit → new shader drawn, headless, with the driver's default compile | median {:.0} ms, p95 {:.0} ms (n={}); of it compile + link {:.0} ms, first frame {:.0} ms; old frames meanwhile {:.0} | median 0.47 s | | |",
                r.latency.median,
                r.latency.p95,
                r.latency.count,
                r.build.median,
                r.first_frame.median,
                r.frames_waited.median,
            );
        }
        if let Some(c) = &self.compile_level {
            let default = &c.sides[0];
            for ((label, _), side) in SETTINGS.iter().zip(&c.sides).skip(1) {
                let _ = writeln!(
                    w,
                    "| shader edit → new shader drawn with {label}, in turns with the default | median {:.0} ms against {:.0} ms; step 9 frame {:.2} ms against {:.2} ms ({:+.0} %) (n={} processes each) | | | |",
                    side.reload.median,
                    default.reload.median,
                    side.frame.median,
                    default.frame.median,
                    (side.frame.median / default.frame.median - 1.0) * 100.0,
                    side.reload.count,
                );
            }
        }
        if let Some(b) = &self.build {
            let _ = writeln!(
                w,
                "| cold `cargo build --workspace` (debug) | {:.0} s (CPU {:.0} s) | | < 90 s | {} |",
                b.cold_seconds,
                b.cold_cpu_seconds,
                verdict(b.cold_seconds < 90.0)
            );
            let _ = writeln!(
                w,
                "| touch `step05_specular/src/lib.rs`, `cargo build -p step05_specular` | {:.1} s (`--workspace`: {:.1} s) | | < 3 s | {} |",
                b.step_rebuild_seconds,
                b.workspace_rebuild_seconds,
                verdict(b.step_rebuild_seconds < 3.0)
            );
        }
        if !self.frames.is_empty() {
            let _ = writeln!(w, "\nFrame time per step at 960×640 (wall, `glFinish` each frame), next to the bare loop:\n");
            let _ = writeln!(w, "| step | frame median | p95 | bare median | p95 | over bare | app CPU | same picture |");
            let _ = writeln!(w, "|---|---|---|---|---|---|---|---|");
            for f in &self.frames {
                let _ = writeln!(
                    w,
                    "| {} | {:.2} ms | {:.2} ms | {:.2} ms | {:.2} ms | {:+.1} % | {:.0} µs | {} |",
                    f.step,
                    f.lab.median,
                    f.lab.p95,
                    f.bare.median,
                    f.bare.p95,
                    f.overhead_percent(),
                    f.app_cpu_us(),
                    if f.same_picture { "yes" } else { "**no**" }
                );
            }
        }
        if !self.window_frames.is_empty() {
            let _ = write!(w, "{}", super::window_frame::markdown(&self.window_frames));
        }
        if !self.phases.is_empty() {
            let _ = writeln!(w, "\nWhere start-up goes (step 9, 2048² JPEG cube map), timed piece by piece in one process:\n");
            let _ = writeln!(w, "| piece | ms |");
            let _ = writeln!(w, "|---|---|");
            for (what, ms) in &self.phases {
                let _ = writeln!(w, "| {what} | {ms:.1} |");
            }
        }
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
    std::fs::write(path, new).with_context(|| format!("cannot write {}", path.display()))
}
