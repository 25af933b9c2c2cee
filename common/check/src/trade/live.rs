//! The window's Trade section, live: the cost of the frame with the picks (see
//! [`timer`]) and its error against the f64 reference for the view on screen, computed
//! on a thread of its own (see [`worker`]) once the view has stopped moving. A closed
//! section makes no query, draws no extra frame and computes no reference.

use std::path::PathBuf;
use std::sync::Arc;
use std::time::{Duration, Instant};

mod timer;
mod worker;

pub use timer::Medians;
pub use worker::Measured;

use super::measure::{self, with_lab_variants};
use lab_render::lab::Lab;
use lab_scene::obj::ObjData;
use lab_scene::settings::Settings;
use lab_scene::trade::Selection;

/// How long the view must stay still before its error is measured: a drag asks nothing.
const SETTLE: Duration = Duration::from_millis(150);

/// While the section is open, the window draws at least this often, for the live cost.
pub const COST_EVERY: Duration = Duration::from_millis(200);

/// Everything the error depends on; the view's part decides whether the reference kept
/// on the worker still holds.
#[derive(Clone, Debug, PartialEq)]
pub struct Key {
    pub settings: Settings,
    pub step: usize,
    /// The model's file and size: another model (or a reloaded one) is another view.
    model: (PathBuf, usize, usize),
    selection: Selection,
    program: glow::Program,
    fragment: PathBuf,
    /// The cube map's faces are still coming: the frame shows its stand-in.
    loading: bool,
}

impl Key {
    pub fn of(lab: &Lab) -> Key {
        let data = &lab.model.data;
        Key {
            settings: lab.settings.clone(),
            step: lab.step.number() as usize,
            model: (data.path.clone(), data.vertices.len(), data.indices.len()),
            selection: lab.trade.selection.clone(),
            program: *lab.program.program,
            fragment: lab.reloader.fragment.clone(),
            loading: lab.environment.is_loading(),
        }
    }

    pub fn size(&self) -> [u32; 2] {
        self.settings.size
    }

    fn same_view(&self, other: &Key) -> bool {
        (self.settings == other.settings)
            && (self.step == other.step)
            && (self.model == other.model)
    }
}

/// What the section shows of the error.
pub struct ErrorShown<'a> {
    /// The last measurement, or why there is none.
    pub result: Option<&'a Result<Measured, String>>,
    /// The picks it was measured with.
    pub selection: Option<&'a Selection>,
    /// The view (or the picks, or the shader) changed since: it is being measured again.
    pub stale: bool,
}

#[derive(Default)]
pub struct Live {
    /// The section was drawn in the panel's last run; the window's frame asks for its
    /// numbers only then.
    open: bool,
    ctx: Option<egui::Context>,
    timer: timer::Timer,
    /// The picks the timer's times are of.
    timed: Option<Selection>,
    /// The lab's variants' medians, from the last second they were drawn, and its size.
    lab_cost: Option<(Medians, [u32; 2])>,
    worker: Option<worker::Worker>,
    data: Option<((PathBuf, usize, usize), Arc<ObjData>)>,
    /// What was last seen after a frame, and since when: the view has settled when it
    /// stays the same for [`SETTLE`].
    seen: Option<(Key, Instant)>,
    asked: Option<Key>,
    generation: u64,
    answer: Option<(Key, Result<Measured, String>)>,
    /// The generation last printed on stdout.
    printed: u64,
}

impl Live {
    /// The panel shows the section this frame (`ctx` to wake the window with).
    pub fn opened(&mut self, ctx: &egui::Context) {
        self.open = true;
        if self.ctx.is_none() {
            self.ctx = Some(ctx.clone());
        }
        ctx.request_repaint_after(COST_EVERY);
    }

    /// The cost of the picks now, and the lab's variants' last one at the same size.
    pub fn costs(&self, size: [u32; 2]) -> (Medians, Option<Medians>) {
        let lab = (self.lab_cost).and_then(|(m, s)| (s == size).then_some(m));
        (self.timer.medians(), lab)
    }

    pub fn no_timer_queries(&self) -> bool {
        self.timer.no_queries()
    }

    /// The error to show, stale when `now` (the lab's key) is not what it was of.
    pub fn error(&self, now: &Key) -> ErrorShown<'_> {
        ErrorShown {
            result: self.answer.as_ref().map(|(_, r)| r),
            selection: self.answer.as_ref().map(|(k, _)| &k.selection),
            stale: self.answer.as_ref().is_none_or(|(k, _)| k != now),
        }
    }

    /// The section closed: nothing more is timed or computed, and nothing is kept.
    fn release(&mut self) {
        if self.timer.is_idle() && self.worker.is_none() && self.answer.is_none() {
            return;
        }
        self.timer.release();
        self.timed = None;
        self.worker = None;
        self.data = None;
        self.seen = None;
        self.asked = None;
        self.answer = None;
    }

    /// Takes the worker's answer, if one came; prints it when it is of the view shown.
    pub fn poll(&mut self, now: &Key) {
        let Some(answer) = self.worker.as_ref().and_then(worker::Worker::latest) else {
            return;
        };
        if answer.generation < self.generation {
            return; // asked again since
        }
        if let (Ok(measured), true) = (&answer.result, &answer.key == now) {
            if self.printed != answer.generation {
                self.printed = answer.generation;
                let [width, height] = answer.key.size();
                let line = format!(
                    "trade panel: {} at {width}x{height}: error against the f64 reference, \
                     in 8-bit codes: {}\n",
                    answer.key.selection, measured.error
                );
                // A full or closed stdout must not close the window (and lose edits).
                if let Err(error) = lab_scene::files::print(line) {
                    eprintln!("warning: {error:#}");
                }
            }
        }
        if let (Some(took), Ok(_)) = (answer.reference_took, &answer.result) {
            lab_scene::observe::tell_trade_reference_ready(took);
        }
        self.answer = Some((answer.key, answer.result));
        if let Some(ctx) = &self.ctx {
            ctx.request_repaint(); // for the panel to show it
        }
    }
}

impl Live {
    /// Before the window's 3D view is drawn with `picks`: its timing starts, if the
    /// section is open.
    pub fn begin_frame(&mut self, gl: &Arc<glow::Context>, picks: &Selection) {
        if !self.open {
            return;
        }
        if self.timed.as_ref() != Some(picks) {
            self.timer.restart();
            self.timed = Some(picks.clone());
        }
        self.timer.begin(gl);
    }

    /// After the 3D view's draw calls.
    pub fn end_frame(&mut self, gl: &Arc<glow::Context>, size: [u32; 2], picks: &Selection) {
        if !self.open {
            return;
        }
        self.timer.end(gl);
        if picks.is_lab() {
            self.lab_cost = Some((self.timer.medians(), size));
        }
    }
}

/// After the window's frame is shown: with the section open, once the view has settled,
/// the frame is drawn again offscreen with the picks (and with the lab's variants) and
/// sent to the worker; a closed section lets go of everything.
pub fn after_frame(gl: &Arc<glow::Context>, lab: &mut Lab, live: &mut Live) {
    if !std::mem::take(&mut live.open) {
        live.release();
        return;
    }
    let key = Key::of(lab);
    live.poll(&key);
    // While the cube map loads, the frame is not the view's; its last face wakes the
    // window, and the key changes then.
    if live.asked.as_ref() == Some(&key) || key.loading {
        return;
    }
    let now = Instant::now();
    match &live.seen {
        Some((seen, since)) if *seen == key => {
            if let Some(wait) = (*since + SETTLE).checked_duration_since(now) {
                wake_after(live, wait);
                return;
            }
        }
        _ => {
            live.seen = Some((key, now));
            wake_after(live, SETTLE);
            return;
        }
    }
    live.asked = Some(key.clone());
    live.generation += 1;
    let generation = live.generation;
    let size = key.size();
    let frame = measure::render(gl, lab, size);
    let lab_frame = match (&frame, lab.trade.selection.is_lab()) {
        (Ok(_), false) => Some(with_lab_variants(lab, |lab| measure::render(gl, lab, size))),
        _ => None,
    };
    let frames = frame.and_then(|f| Ok((f, lab_frame.transpose()?)));
    let (frame, lab_frame) = match frames {
        Ok(frames) => frames,
        Err(e) => {
            live.answer = Some((key, Err(format!("{e:#}"))));
            return;
        }
    };
    let model = key.model.clone();
    let data = match &live.data {
        Some((m, data)) if *m == model => data.clone(),
        _ => {
            let data = Arc::new(lab.model.data.clone());
            live.data = Some((model, data.clone()));
            data
        }
    };
    let ctx = live.ctx.clone();
    let worker = live.worker.get_or_insert_with(|| {
        worker::Worker::start(move || {
            if let Some(ctx) = &ctx {
                ctx.request_repaint();
            }
        })
    });
    worker.ask(worker::Request {
        generation,
        key,
        data,
        frame: frame.codes,
        lab_frame: lab_frame.map(|f| f.codes),
    });
}

fn wake_after(live: &Live, wait: Duration) {
    if let Some(ctx) = &live.ctx {
        ctx.request_repaint_after(wait);
    }
}
