//! Comparing two frames, as the exercise check does for every view and known mistake.

/// Over two RGB images of the same size (`a` and `b`, three bytes a pixel): the sum of
/// all channel differences, and how many pixels have each largest channel difference.
pub fn difference_histogram(a: &[u8], b: &[u8]) -> (u64, [usize; 256]) {
    let mut histogram = [0usize; 256];
    let mut sum = 0u64;
    for (p, q) in a.chunks_exact(3).zip(b.chunks_exact(3)) {
        let d = [0, 1, 2].map(|c| p[c].abs_diff(q[c]));
        sum += d.iter().map(|&v| v as u64).sum::<u64>();
        histogram[d[0].max(d[1]).max(d[2]) as usize] += 1;
    }
    (sum, histogram)
}

#[cfg(test)]
mod tests {
    #[test]
    fn sums_and_counts_the_largest_channel_difference() {
        let (sum, histogram) =
            super::difference_histogram(&[0, 0, 0, 9, 9, 9], &[1, 2, 3, 9, 9, 9]);
        assert_eq!(sum, 6);
        assert_eq!((histogram[0], histogram[3]), (1, 1));
    }
}
