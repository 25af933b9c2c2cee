//! Frame times. A frame is timed from its first GL call to the return of `glFinish`:
//! llvmpipe renders on its own threads, so only `glFinish` charges a frame its whole
//! cost. The contenders of one comparison are run in turn, frame by frame, so that load
//! from other processes falls on all of them alike, in an order that rotates.

use std::sync::Arc;
use std::time::Instant;

use common::glow::{self, HasContext};

/// Frames drawn before timing starts: shader compilation, texture uploads and caches.
pub const WARM_UP_FRAMES: usize = 5;

#[derive(Clone, Copy, Debug, Default)]
pub struct Timing {
    pub median: f64,
    pub p10: f64,
    pub p90: f64,
    pub min: f64,
    pub max: f64,
    pub frames: usize,
}

impl Timing {
    pub fn of(samples_ms: &[f64]) -> Timing {
        let mut sorted = samples_ms.to_vec();
        sorted.sort_by(f64::total_cmp);
        let n = sorted.len();
        if n == 0 {
            return Timing::default();
        }
        // Nearest rank.
        let rank = |share: f64| sorted[((share * n as f64).ceil() as usize).clamp(1, n) - 1];
        Timing {
            median: rank(0.5),
            p10: rank(0.1),
            p90: rank(0.9),
            min: sorted[0],
            max: sorted[n - 1],
            frames: n,
        }
    }

    /// "12.3 ms (11.9–13.0)": the median and the p10–p90 spread.
    pub fn text(&self) -> String {
        if self.frames == 0 {
            return "–".into();
        }
        format!(
            "{} ({}–{})",
            ms(self.median),
            ms_bare(self.p10),
            ms_bare(self.p90)
        )
    }
}

fn ms_bare(value: f64) -> String {
    if value >= 100.0 {
        format!("{value:.0}")
    } else if value >= 10.0 {
        format!("{value:.1}")
    } else {
        format!("{value:.2}")
    }
}

pub fn ms(value: f64) -> String {
    format!("{} ms", ms_bare(value))
}

/// One way of drawing a frame, as a closure that draws it completely (into its own
/// target, resolving if it must).
pub type Contender<'a> = Box<dyn FnMut(&Arc<glow::Context>) + 'a>;

/// Times `frames` frames of each contender, in turn, after the warm-up.
pub fn time_in_turn(
    gl: &Arc<glow::Context>,
    contenders: &mut [Contender],
    frames: usize,
) -> Vec<Timing> {
    let mut samples = vec![Vec::with_capacity(frames); contenders.len()];
    let n = contenders.len();
    for round in 0..WARM_UP_FRAMES + frames {
        // Each round starts with the next contender, so none always follows the same one.
        for k in 0..n {
            let i = (round + k) % n;
            // SAFETY: glFinish takes no arguments; the context is current on this thread.
            unsafe { gl.finish() };
            let start = Instant::now();
            contenders[i](gl);
            // SAFETY: glFinish takes no arguments; the context is current on this thread.
            unsafe { gl.finish() };
            if round >= WARM_UP_FRAMES {
                samples[i].push(start.elapsed().as_secs_f64() * 1000.0);
            }
        }
    }
    samples.iter().map(|s| Timing::of(s)).collect()
}
