//! The rows of the results table, one function per kind of row, and the tables that
//! follow it.

use std::fmt::Write as _;

use super::super::window_reload::PHASES;
use super::*;

impl Results {
    pub(super) fn startup_rows(&self) -> Vec<String> {
        let row = |s: &StartupResult| {
            // With the cache off, the goal is a quarter of the original's cache-off time.
            let figure = match (s.label.contains("2048"), s.label.contains("cache off")) {
                (true, false) => Some(Figure::StartupCubeMap),
                (true, true) => Some(Figure::StartupCubeMapCacheOff),
                _ => None,
            };
            let original = figure.map_or("", original);
            let limit = figure.and_then(startup_goal);
            let target = limit.map_or(String::new(), |l| format!("< {l:.0} ms"));
            let mark = limit.map_or("", |l| verdict(s.first_frame.median < l));
            format!(
                "| first frame: {} | {} (exit {:.0} ms) | {original} | {target} | {mark} |",
                s.label,
                spread_ms(&s.first_frame),
                s.exit.median
            )
        };
        self.startups.iter().map(row).collect()
    }

    pub(super) fn debug_build_row(&self) -> Option<String> {
        let [debug, release] = self.debug_build.as_ref()?;
        let ratio = debug.first_frame.median / release.first_frame.median;
        Some(format!(
            "| first frame: `--screenshot`, 2048² JPEG cube map and 500k-triangle OBJ, {} \
             against the {}, in turns | {} against {}: {ratio:.2}× | | ≤ 1.5× | {} |",
            debug.label,
            release.label,
            spread_ms(&debug.first_frame),
            spread_ms(&release.first_frame),
            verdict(ratio <= 1.5)
        ))
    }

    pub(super) fn scene_rows(&self) -> Vec<String> {
        let mut rows = Vec::new();
        for scene in &self.scenes {
            let what = format!(
                "{} ({} triangles, 6 materials, one transparent, a 2048² texture; 2048² JPEG cube map)",
                scene.name, scene.triangles
            );
            let in_turns = |[release, debug]: &[StartupResult; 2], how: &str| {
                let ratio = debug.first_frame.median / release.first_frame.median;
                format!(
                    "| first frame: {how}, {what}, release against debug{} in turns | {} against {}: {ratio:.2}× | | ≤ 1.5× | {} |",
                    if how.starts_with("window") { " (`cargo run`)" } else { "" },
                    spread_ms(&release.first_frame),
                    spread_ms(&debug.first_frame),
                    verdict(ratio <= 1.5)
                )
            };
            rows.push(in_turns(&scene.headless, "headless `--screenshot`"));
            if let Some(window) = &scene.window {
                rows.push(in_turns(window, "window `--frames 1`"));
            }
            rows.push(format!(
                "| frame at 960×640, step 9, headless, {what} | median {:.2} ms, p95 {:.2} ms | | | |",
                scene.frame.median, scene.frame.p95
            ));
        }
        rows
    }

    pub(super) fn cube_map_rows(&self) -> Vec<String> {
        let Some(c) = &self.cube_map else {
            return Vec::new();
        };
        vec![
            format!(
                "| cube map, six 2048² JPEGs: decode | {} | | | |",
                spread_ms(&c.decode)
            ),
            format!(
                "| cube map, six 2048² JPEGs: decode + upload + mipmaps | {} (previous loader {}) | {} | | |",
                spread_ms(&c.load),
                spread_ms(&c.previous),
                original(Figure::CubeMapLoad)
            ),
        ]
    }

    /// The frame rows of the main table: the worst steps, and the final shader.
    pub(super) fn frame_rows(&self) -> Vec<String> {
        let mut rows = Vec::new();
        let worst_by = |key: fn(&FrameResult) -> f64| {
            self.frames.iter().max_by(|a, b| key(a).total_cmp(&key(b)))
        };
        if let Some(worst) = worst_by(FrameResult::app_cpu_us) {
            rows.push(format!(
                "| app CPU per frame (worst step, {}) | {:.0} µs | {} | < 300 µs | {} |",
                worst.step,
                worst.app_cpu_us(),
                original(Figure::AppCpuPerFrame),
                verdict(worst.app_cpu_us() < 300.0)
            ));
        }
        if let Some(worst) = worst_by(FrameResult::overhead_percent) {
            rows.push(format!(
                "| frame time over the bare loop (worst step, {}) | {:+.1} % | | within 5 % | {} |",
                worst.step,
                worst.overhead_percent(),
                verdict(worst.overhead_percent() < 5.0)
            ));
        }
        if let Some(last) = self.frames.last() {
            rows.push(format!(
                "| frame at 960×640, final shader ({}) | median {:.2} ms, p95 {:.2} ms | {} | | |",
                last.step,
                last.lab.median,
                last.lab.p95,
                original(Figure::FinalFrame)
            ));
        }
        rows
    }

    pub(super) fn probe_rows(&self) -> Vec<String> {
        let mut rows = String::new();
        super::super::probe::rows(&self.probe, &mut rows);
        rows.lines().map(String::from).collect()
    }

    pub(super) fn obj_rows(&self) -> Vec<String> {
        let row = |o: &ObjResult| {
            let big = o.triangles > 100_000;
            let previous = self.previous_objs.iter().find(|p| p.name == o.name);
            let before = previous.map_or(String::new(), |p| {
                format!("; previous loader: {}", obj_numbers(p))
            });
            format!(
                "| OBJ {} ({} triangles, {} vertices, {:.1} MB) | {}{before} | {} | > 3 M/s, < 4× | {} |",
                o.name,
                o.triangles,
                o.vertices,
                o.file_bytes as f64 / 1e6,
                obj_numbers(o),
                if big { original(Figure::LargeObj) } else { "" },
                verdict(o.triangles_per_second() > 3e6 && o.peak_ratio() < 4.0)
            )
        };
        self.objs.iter().map(row).collect()
    }

    /// The shader edit's rows: in the window, then headless.
    pub(super) fn reload_rows(&self) -> Vec<String> {
        let mut rows = Vec::new();
        for r in &self.window_reload {
            let phases: Vec<String> = (PHASES.iter().zip(&r.phases))
                .map(|((_, name), ms)| format!("{name} {ms:.0}"))
                .collect();
            rows.push(format!(
                "| shader edit → new shader on screen, in the window (step 9, {}, {}, the driver's default compiles; a save in place outside the workspace) | median {:.0} ms, p95 {:.0} ms (n={}); ends of its phases, ms after the write: {}, first frame with it swapped {:.0}; with the quick compiles, in turns: median {:.0} ms, p95 {:.0} ms | {} | < 50 ms | {} |",
                r.label,
                r.build,
                r.default.median,
                r.default.p95,
                r.default.count,
                phases.join(", "),
                r.default.median,
                r.quick.median,
                r.quick.p95,
                original(Figure::ShaderReload),
                verdict(r.default.median < 50.0)
            ));
        }
        if let Some(r) = &self.reload {
            rows.push(format!(
                "| shader edit → new shader drawn, headless, with the driver's default compile | median {:.0} ms, p95 {:.0} ms (n={}); of it compile + link {:.0} ms, first frame {:.0} ms; old frames meanwhile {:.0} | {} | | |",
                r.latency.median,
                r.latency.p95,
                r.latency.count,
                r.build.median,
                r.first_frame.median,
                r.frames_waited.median,
                original(Figure::ShaderReload),
            ));
        }
        rows
    }

    pub(super) fn compile_level_rows(&self) -> Vec<String> {
        let Some(c) = &self.compile_level else {
            return Vec::new();
        };
        let default = &c.sides[0];
        let row = |((label, _), side): (&(&str, _), &crate::bench::compile_level::Side)| {
            format!(
                "| shader edit → new shader drawn with {label}, in turns with the default | median {:.0} ms against {:.0} ms; step 9 frame {:.2} ms against {:.2} ms ({:+.0} %) (n={} processes each) | | | |",
                side.reload.median,
                default.reload.median,
                side.frame.median,
                default.frame.median,
                (side.frame.median / default.frame.median - 1.0) * 100.0,
                side.reload.count,
            )
        };
        SETTINGS.iter().zip(&c.sides).skip(1).map(row).collect()
    }

    pub(super) fn build_rows(&self) -> Vec<String> {
        let Some(b) = &self.build else {
            return Vec::new();
        };
        vec![
            format!(
                "| cold `cargo build --workspace` (debug) | {:.0} s (CPU {:.0} s) | | < 90 s | {} |",
                b.cold_seconds,
                b.cold_cpu_seconds,
                verdict(b.cold_seconds < 90.0)
            ),
            format!(
                "| touch `step05_specular/src/lib.rs`, `cargo build -p step05_specular` | {:.1} s (`--workspace`: {:.1} s) | | < 3 s | {} |",
                b.step_rebuild_seconds,
                b.workspace_rebuild_seconds,
                verdict(b.step_rebuild_seconds < 3.0)
            ),
        ]
    }

    /// Each step's frame time next to the bare loop's, a table of its own.
    pub(super) fn frame_table(&self) -> String {
        let mut w = String::new();
        if self.frames.is_empty() {
            return w;
        }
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
        w
    }

    pub(super) fn phase_table(&self) -> String {
        let mut w = String::new();
        if self.phases.is_empty() {
            return w;
        }
        let _ = writeln!(w, "\nWhere start-up goes (step 9, 2048² JPEG cube map), timed piece by piece in one process:\n");
        let _ = writeln!(w, "| piece | ms |");
        let _ = writeln!(w, "|---|---|");
        for (what, ms) in &self.phases {
            let _ = writeln!(w, "| {what} | {ms:.1} |");
        }
        w
    }
}
