//! Small statistics over repeated measurements.

/// Median and 95th percentile of a set of samples, in the samples' unit.
#[derive(Clone, Copy, Debug, Default)]
pub struct Summary {
    pub median: f64,
    pub p95: f64,
    pub min: f64,
    pub max: f64,
    pub count: usize,
}

impl Summary {
    pub fn of(samples: &[f64]) -> Summary {
        if samples.is_empty() {
            return Summary::default();
        }
        let mut sorted = samples.to_vec();
        sorted.sort_by(f64::total_cmp);
        // Nearest-rank percentiles: the value below which the share of samples lies.
        let rank = |share: f64| {
            let index = (share * sorted.len() as f64).ceil() as usize;
            sorted[index.clamp(1, sorted.len()) - 1]
        };
        Summary {
            median: rank(0.5),
            p95: rank(0.95),
            min: sorted[0],
            max: sorted[sorted.len() - 1],
            count: sorted.len(),
        }
    }
}

/// `412 ms (398–431, n=5)`: the median, the range and the count, of milliseconds.
pub fn spread_ms(s: &Summary) -> String {
    format!(
        "{:.0} ms ({:.0}–{:.0}, n={})",
        s.median, s.min, s.max, s.count
    )
}

/// CPU time this thread has run, from the scheduler's own account (nanoseconds, exact;
/// `/proc/thread-self/stat` only counts in 10 ms ticks). Needs no extra crate.
pub fn thread_cpu_ns() -> u64 {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|text| text.split_whitespace().next()?.parse().ok())
        .unwrap_or(0)
}

/// A field of `/proc/self/status` in kB, e.g. `VmHWM` (peak resident memory).
pub fn status_kb(field: &str) -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with(field))?;
    line.split_whitespace().nth(1)?.parse().ok()
}
