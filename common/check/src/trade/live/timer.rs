//! The window's frame cost while the Trade section is open: `GL_TIME_ELAPSED` around the
//! 3D view's draw calls, in two queries used in turn and read only once GL says their
//! result is there (a frame or two later), so the frame never waits for the GPU; and
//! the CPU time of the same calls. Each is a median over the last second of frames.

use std::collections::VecDeque;
use std::sync::Arc;
use std::time::{Duration, Instant};

use glow::HasContext;
use lab_render::gl_name::GlName;

/// How far back the medians look.
const WINDOW: Duration = Duration::from_secs(1);

/// Times of the last second, newest last.
#[derive(Default)]
struct Samples(VecDeque<(Instant, f64)>);

impl Samples {
    fn push(&mut self, at: Instant, ms: f64) {
        self.0.push_back((at, ms));
        // Within a second of the newest: a window that draws seldom keeps its last ones.
        while (self.0.front()).is_some_and(|(t, _)| at.duration_since(*t) > WINDOW) {
            self.0.pop_front();
        }
    }

    fn median(&self) -> Option<(f64, usize)> {
        let mut values: Vec<f64> = self.0.iter().map(|(_, v)| *v).collect();
        (!values.is_empty()).then(|| (super::super::measure::median(&mut values), values.len()))
    }
}

/// The medians of the last second: GPU (where the driver has timer queries) and CPU,
/// milliseconds, and how many frames each is of.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Medians {
    pub gpu: Option<(f64, usize)>,
    pub cpu: Option<(f64, usize)>,
}

#[derive(Default)]
pub(super) struct Timer {
    /// The two queries, made on the first timed frame; `None` inside when GL has none.
    queries: Option<Option<[GlName<glow::Query>; 2]>>,
    /// Per query: the epoch of the frame it is timing, until its result is read.
    pending: [Option<u64>; 2],
    /// The frame being timed: its query, if one was free, and its start.
    running: Option<(Option<usize>, Instant)>,
    /// Counts the changes of what is drawn; a result of an older epoch is dropped.
    epoch: u64,
    gpu: Samples,
    cpu: Samples,
}

impl Timer {
    /// What is drawn changed: the last second's times are another variant's.
    pub(super) fn restart(&mut self) {
        self.epoch += 1;
        self.gpu = Samples::default();
        self.cpu = Samples::default();
    }

    pub(super) fn begin(&mut self, gl: &Arc<glow::Context>) {
        let made =
            self.queries
                .get_or_insert_with(|| match (GlName::create(gl), GlName::create(gl)) {
                    (Ok(a), Ok(b)) => Some([a, b]),
                    _ => None,
                });
        let queries = made.as_ref().map(|[a, b]| [**a, **b]);
        let mut free = None;
        if let Some(queries) = queries {
            self.collect(gl, queries);
            free = (0..2).find(|&i| self.pending[i].is_none());
            if let Some(i) = free {
                // SAFETY: the query is this timer's and not running (its slot is free).
                unsafe { gl.begin_query(glow::TIME_ELAPSED, queries[i]) };
            }
        }
        self.running = Some((free, Instant::now()));
    }

    pub(super) fn end(&mut self, gl: &glow::Context) {
        let Some((slot, start)) = self.running.take() else {
            return;
        };
        if let Some(i) = slot {
            // SAFETY: ends the query `begin` started on this context.
            unsafe { gl.end_query(glow::TIME_ELAPSED) };
            self.pending[i] = Some(self.epoch);
        }
        let now = Instant::now();
        self.cpu.push(now, (now - start).as_secs_f64() * 1000.0);
    }

    /// Reads the results GL has ready, without waiting for any.
    fn collect(&mut self, gl: &glow::Context, queries: [glow::Query; 2]) {
        for (i, query) in queries.into_iter().enumerate() {
            let Some(epoch) = self.pending[i] else {
                continue;
            };
            // SAFETY: the query is this timer's and has ended; asking whether its result
            // is ready does not wait.
            let ready = unsafe { gl.get_query_parameter_u32(query, glow::QUERY_RESULT_AVAILABLE) };
            if ready == 0 {
                continue;
            }
            // SAFETY: the result is ready (just asked), so reading it does not wait.
            let ns = unsafe { gl.get_query_parameter_u64(query, glow::QUERY_RESULT) };
            self.pending[i] = None;
            if epoch == self.epoch {
                self.gpu.push(Instant::now(), ns as f64 / 1e6);
            }
        }
    }

    pub(super) fn medians(&self) -> Medians {
        Medians {
            gpu: self.gpu.median(),
            cpu: self.cpu.median(),
        }
    }

    /// Whether the driver has no timer queries (known after the first timed frame).
    pub(super) fn no_queries(&self) -> bool {
        matches!(self.queries, Some(None))
    }

    /// The queries go; the next open section makes them again.
    pub(super) fn release(&mut self) {
        *self = Timer {
            epoch: self.epoch + 1,
            ..Timer::default()
        };
    }

    /// Whether it holds GL objects or times (a closed section holds none).
    pub(super) fn is_idle(&self) -> bool {
        self.queries.is_none() && self.cpu.0.is_empty()
    }
}
