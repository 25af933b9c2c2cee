//! The pinned pixel: a click on the 3D view without a drag pins it, and the panel's
//! Pixel section shows the step's terms there from the reference next to what the GPU
//! drew. The reference runs on a thread of its own, so the frame does not wait for it;
//! the GPU's value is that one pixel shaded into a float target after the frame, and
//! both are computed again only when something they depend on changed (while it keeps
//! changing, four times a second). Beside them, the GPU's value of each local variable
//! of the running shader's `main` there, from copies of the shader built once per text
//! ([`lab_check::probe::yours`]).

use std::sync::Arc;
use std::time::{Duration, Instant};

use reference::pixel::Seen;

use crate::ui::pixel_section::Shown;
use lab_check::probe::yours::{self, Copies, Yours};
use lab_check::probe::{PixelProbe, Probe};
use lab_render::headless::read_rgb8;
use lab_render::lab::Lab;
use lab_scene::obj::ObjData;
use lab_scene::settings::Settings;

mod worker;
pub use worker::Answer;
pub use worker::{GpuPixel, ReferenceWorker, Request};

use super::redraw::Redraw;

/// Everything the values depend on: when it differs from the last, they are computed
/// again.
#[derive(Clone, PartialEq)]
struct Key {
    settings: Settings,
    pixel: [u32; 2],
    model: u64,
    program: u64,
}

/// The window's pinned pixel, its values, and what computes them.
#[derive(Default)]
pub(super) struct Pixel {
    pinned: Option<[u32; 2]>,
    worker: Option<ReferenceWorker>,
    gpu_pixel: GpuPixel,
    /// The current model's data as the worker shares it; `None` after a model change.
    data: Option<Arc<ObjData>>,
    /// Counts of model and program changes, for [`Key`].
    models: u64,
    programs: u64,
    key: Option<Key>,
    generation: u64,
    reference: Option<(u64, Result<PixelProbe, String>)>,
    /// How long the last answer took on the reference's thread, and the last GPU read.
    reference_took: Duration,
    gpu_took: Duration,
    screen: Option<(u64, [u8; 3])>,
    gpu: Option<(u64, [f32; 4])>,
    /// The running shader's variables at the pixel, and the copies that read them with
    /// the file and text they were made from.
    yours: Option<(u64, Result<Yours, String>)>,
    copies: Option<(std::path::PathBuf, String, Copies)>,
    /// The GPU's float value is still to be read for the current generation.
    gpu_due: bool,
    /// The generation when the pixel was pinned: older answers are another pixel's.
    since: u64,
    /// The generation whose values were last shown complete (printed, marked).
    told: u64,
    /// A new pin's values are printed once, when they are first complete.
    print: bool,
    /// When values were last asked for: while the scene changes frame after frame (a
    /// drag, the light turning) they are asked at most every [`EVERY`].
    asked: Option<Instant>,
}

/// The shortest time between two computations of the values while the scene keeps
/// changing: often enough to read, seldom enough not to take a core from the frame.
const EVERY: Duration = Duration::from_millis(250);

/// Pixels the pointer may move between press and release for a click, not a drag.
pub(super) const CLICK_SLOP: f64 = 4.0;

impl Pixel {
    pub(super) fn pinned(&self) -> Option<[u32; 2]> {
        self.pinned
    }

    /// Pins `pixel` of the 3D view (physical pixels, origin top-left).
    pub(super) fn pin(&mut self, pixel: [u32; 2]) {
        self.pinned = Some(pixel);
        self.key = None;
        self.since = self.generation;
        self.print = true;
        self.asked = None; // a new pin is computed at once
        self.reference = None;
        self.screen = None;
        self.gpu = None;
        self.yours = None;
    }

    pub(super) fn unpin(&mut self) {
        self.pinned = None;
        self.key = None;
    }

    /// Another model is loaded: its data goes to the worker anew.
    pub(super) fn model_changed(&mut self) {
        self.data = None;
        self.models += 1;
    }

    /// The program, or anything else the GPU's value depends on, may have changed.
    pub(super) fn program_changed(&mut self) {
        self.programs += 1;
    }

    /// Takes the worker's answers; what the panel shows now.
    pub(super) fn shown(&mut self, size: [u32; 2]) -> Option<Shown> {
        let answer = self.worker.as_ref().and_then(ReferenceWorker::latest);
        if let Some(answer) = answer.filter(|a| a.generation > self.since) {
            self.reference = Some((answer.generation, answer.probe));
            self.reference_took = answer.took;
        }
        let pixel = self.pinned?;
        let current = |g: &u64| *g == self.generation;
        Some(Shown {
            pixel,
            size,
            reference: self.reference.as_ref().map(|(_, r)| r.clone()),
            gpu: self.gpu.map(|(_, v)| v),
            screen: self.screen.map(|(_, v)| v),
            yours: self.yours.as_ref().map(|(_, y)| y.clone()),
            updating: !(self.reference.as_ref().is_some_and(|(g, _)| current(g))
                && self.gpu.is_some_and(|(g, _)| current(&g))),
        })
    }

    /// Before the frame is drawn: asks for new values if what they depend on changed,
    /// or if that was asked too recently, for a frame when it is time to.
    pub(super) fn before_frame(&mut self, lab: &Lab, redraw: &Redraw) {
        let Some(pixel) = self.pinned else { return };
        let [width, height] = lab.settings.size;
        if pixel[0] >= width || pixel[1] >= height {
            self.unpin(); // the view shrank past it
            return;
        }
        let key = Key {
            settings: lab.settings.clone(),
            pixel,
            model: self.models,
            program: self.programs,
        };
        if self.key.as_ref() == Some(&key) {
            return;
        }
        let now = Instant::now();
        if let Some(wait) = (self.asked).and_then(|at| (at + EVERY).checked_duration_since(now)) {
            redraw.request(wait);
            return;
        }
        self.asked = Some(now);
        self.key = Some(key);
        self.generation += 1;
        self.gpu_due = true;
        let data = (self.data)
            .get_or_insert_with(|| Arc::new(lab.model.data.clone()))
            .clone();
        let wake = redraw.clone();
        let worker = (self.worker)
            .get_or_insert_with(|| ReferenceWorker::start(move || wake.request(Duration::ZERO)));
        worker.ask(Request {
            generation: self.generation,
            data,
            settings: lab.settings.clone(),
            step: lab.step.number() as usize,
            pixel,
        });
    }

    /// Right after the 3D view is drawn into the default framebuffer, at `view` (x, y,
    /// width, height), before anything is drawn over it: the 8-bit code on screen.
    pub(super) fn after_view(&mut self, gl: &Arc<glow::Context>, view: [u32; 4]) {
        let (Some([x, y]), true) = (self.pinned, self.gpu_due) else {
            return;
        };
        let [left, _, _, height] = view;
        let code = read_rgb8(gl, [left + x, height - 1 - y, 1, 1]);
        let p = code.get_pixel(0, 0);
        self.screen = Some((self.generation, [p[0], p[1], p[2]]));
    }

    /// After the swap: the GPU's float value, if due. True when the panel needs another
    /// frame to show what changed.
    pub(super) fn after_swap(&mut self, gl: &Arc<glow::Context>, lab: &mut Lab) -> bool {
        let Some(pixel) = self.pinned else {
            return false;
        };
        if std::mem::take(&mut self.gpu_due) {
            let (size, start) = (lab.settings.size, Instant::now());
            let value = self.gpu_pixel.read(gl, lab, size, pixel);
            self.gpu_took = start.elapsed();
            match value {
                Ok(value) => self.gpu = Some((self.generation, value)),
                Err(e) => eprintln!("warning: cannot read the pinned pixel's value: {e:#}"),
            }
            let yours = self.read_yours(gl, lab, size, pixel);
            self.yours = Some((self.generation, yours));
            return true;
        }
        self.tell_complete();
        false
    }

    /// The running shader's variables at `pixel`, from its copies, made again when its
    /// file or text changed. While the file's last save does not build, the copies of
    /// the last good text (the one running) are kept.
    fn read_yours(
        &mut self,
        gl: &Arc<glow::Context>,
        lab: &mut Lab,
        size: [u32; 2],
        pixel: [u32; 2],
    ) -> Result<Yours, String> {
        let path = lab.fragment_shader().to_path_buf();
        let same_file = self.copies.as_ref().is_some_and(|(p, ..)| *p == path);
        if !(same_file && lab.reloader.error.is_some()) {
            let source = lab_render::shader::read_source(&path).map_err(|e| format!("{e:#}"))?;
            let current =
                (self.copies.as_ref()).is_some_and(|(p, s, _)| *p == path && *s == source);
            if !current {
                self.copies = None; // the old copies' programs are deleted as they drop
                if lab.reloader.error.is_some() {
                    return Err("the file's last save does not build: its variables show \
                                after a save that builds"
                        .into());
                }
                let copies = Copies::build(gl, &path, &source);
                self.copies = Some((path, source, copies));
            }
        }
        let (.., copies) = self.copies.as_mut().ok_or("no copies")?;
        copies.read(gl, lab, size, pixel)
    }

    /// Once the panel has shown a generation's values complete: prints the pixel's text
    /// for a new pin, and tells the lab's watcher, if any (the bench times a change to
    /// it: [`lab_scene::observe::Observer::pixel_shown`]).
    fn tell_complete(&mut self) {
        let (Some((rg, Ok(reference))), Some((gg, gpu)), Some((sg, screen))) =
            (&self.reference, self.gpu, self.screen)
        else {
            return;
        };
        let g = self.generation;
        if *rg != g || gg != g || sg != g || self.told == g {
            return;
        }
        self.told = g;
        if std::mem::take(&mut self.print) {
            let probe = Probe {
                reference: reference.clone(),
                gpu,
                screen,
            };
            let mut text = format!("pinned pixel:\n{probe}");
            if let (Some((_, Ok(y))), Seen::Surface(s)) = (&self.yours, &reference.seen) {
                let lines = yours::lines(&yours::compare(y, &s.terms), y);
                text += &format!("your shader's variables:\n{}\n", lines.join("\n"));
            }
            // A full or closed stdout must not close the window (and lose edits).
            if let Err(error) = lab_scene::files::print(text) {
                eprintln!("warning: {error:#}");
            }
        }
        lab_scene::observe::tell_pixel_shown(self.reference_took, self.gpu_took);
    }
}

/// A crosshair around the pinned pixel, `at` in the window's physical pixels, drawn by
/// egui over the 3D view: it is in no screenshot, and it leaves the pixel itself (and
/// its neighbours) as the frame drew them.
pub(super) fn draw_marker(ctx: &egui::Context, [x, y]: [u32; 2]) {
    use egui::{pos2, vec2, Color32, Stroke};
    let points = ctx.pixels_per_point();
    let centre = pos2((x as f32 + 0.5) / points, (y as f32 + 0.5) / points);
    let layer = egui::LayerId::new(egui::Order::Foreground, egui::Id::unique("pinned pixel"));
    let painter = ctx.layer_painter(layer);
    let (gap, arm) = (4.0, 12.0);
    for direction in [
        vec2(1.0, 0.0),
        vec2(-1.0, 0.0),
        vec2(0.0, 1.0),
        vec2(0.0, -1.0),
    ] {
        let line = [centre + direction * gap, centre + direction * arm];
        painter.line_segment(line, Stroke::new(3.0, Color32::BLACK));
        painter.line_segment(line, Stroke::new(1.0, Color32::WHITE));
    }
}
