//! How a grid cloth's rows are cut into bands, one per thread, and how the
//! cuts move from step to step so that every band takes the same time.
//!
//! Equal bands do not take equal time: the rows where the cloth touches a
//! collider cost more, and on a shared host one core may run slower than the
//! other for a while. With a fixed cut every step waits for the slowest band.
//! So each band's time is measured, turned into a smoothed cost per row, and
//! the cuts are moved (a few rows per step at most) to where the predicted
//! times are equal. The results do not depend on the cut — the stencil gives
//! the gather's bits whatever the banding, which the tests check with random
//! cuts — so following the clock changes only how fast a step is, never its bits.

use std::ops::Range;

/// Weight of the newest step in the smoothed cost of a row: a quarter, so one
/// step disturbed by an interrupt moves little, while a lasting change is
/// followed within a few steps.
const NEWEST: f32 = 0.25;

/// Most rows a cut moves in one step, so that the cuts settle rather than
/// swing (a host's slow spells last thousands of steps).
const MAX_MOVE: usize = 2;

/// Fewest rows of a band.
const MIN_ROWS: usize = 2;

/// The cut of one grid cloth into bands.
#[derive(Debug, Clone, Default)]
pub(crate) struct Banding {
    /// First row of each band, then the row count: band k is `starts[k]..starts[k + 1]`.
    starts: Vec<usize>,
    /// Smoothed cost of each row [ns]; 0 before the first measurement.
    row_cost: Vec<f32>,
}

impl Banding {
    /// Cuts `ny` rows into `bands` bands (fewer when the rows are too few),
    /// evenly when the row or band count differs from the current cut.
    pub fn fit(&mut self, ny: usize, bands: usize) {
        let bands = bands.clamp(1, (ny / MIN_ROWS).max(1));
        if self.starts.len() != bands + 1 || self.starts.last() != Some(&ny) {
            self.starts = (0..=bands).map(|k| k * ny / bands).collect();
            self.row_cost = vec![0.0; ny];
        }
    }

    /// Number of bands.
    pub fn len(&self) -> usize {
        self.starts.len().saturating_sub(1)
    }

    /// The rows of band `k`.
    pub fn band(&self, k: usize) -> Range<usize> {
        self.starts[k]..self.starts[k + 1]
    }

    /// Sets the cut (tests: any cut must give the same bits). `starts` must
    /// rise from 0 to the row count.
    #[cfg(test)]
    pub fn set(&mut self, starts: Vec<usize>) {
        assert!(starts.first() == Some(&0) && starts.last() == self.starts.last() && starts.windows(2).all(|w| w[0] < w[1]));
        self.starts = starts;
    }

    /// Learns from the time each band took in the last step [ns] and moves
    /// the cuts toward equal predicted times. Times that are not positive
    /// and finite (a clock that did not move) teach nothing.
    pub fn learn(&mut self, nanos: &[f32]) {
        if self.len() < 2 || nanos.len() != self.len() || !nanos.iter().all(|t| t.is_finite() && *t > 0.0) {
            return;
        }
        for (k, &t) in nanos.iter().enumerate() {
            let rows = self.band(k);
            let per_row = t / rows.len() as f32;
            for c in &mut self.row_cost[rows] {
                *c = if *c == 0.0 { per_row } else { *c + NEWEST * (per_row - *c) };
            }
        }
        let total: f32 = self.row_cost.iter().sum();
        let bands = self.len();
        let ny = self.row_cost.len();
        let (mut row, mut below) = (0usize, 0.0f32);
        for k in 1..bands {
            // The row where the cost above reaches k/bands of the total.
            let target = total * k as f32 / bands as f32;
            while row < ny && below + self.row_cost[row] * 0.5 < target {
                below += self.row_cost[row];
                row += 1;
            }
            let old = self.starts[k];
            let lo = (self.starts[k - 1] + MIN_ROWS).max(old.saturating_sub(MAX_MOVE));
            let hi = (self.starts[k + 1] - MIN_ROWS).min(old + MAX_MOVE);
            self.starts[k] = row.clamp(lo.min(hi), hi);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cuts_move_toward_equal_times_and_settle() {
        let mut b = Banding::default();
        b.fit(64, 2);
        assert_eq!((b.band(0), b.band(1)), (0..32, 32..64));
        // Rows 0..16 cost three times the others: the balance point has
        // equal cost on both sides, 16·3 + (c − 16) = 64 − c, so c = 16.
        let cost = |r: usize| if r < 16 { 3.0 } else { 1.0 };
        for _ in 0..100 {
            let t: Vec<f32> = (0..2).map(|k| b.band(k).map(cost).sum()).collect();
            b.learn(&t);
        }
        let t: Vec<f32> = (0..2).map(|k| b.band(k).map(cost).sum::<f32>()).collect();
        assert!((b.band(0).end as i32 - 16).abs() <= 1, "cut at {:?}", b.band(0));
        assert!((t[0] - t[1]).abs() <= 4.0, "times {t:?}");
    }

    #[test]
    fn a_cut_moves_at_most_two_rows_a_step_and_bands_keep_two_rows() {
        let mut b = Banding::default();
        b.fit(40, 4);
        let before: Vec<_> = (0..4).map(|k| b.band(k)).collect();
        b.learn(&[1000.0, 1.0, 1.0, 1.0]);
        for (k, was) in before.iter().enumerate() {
            assert!(b.band(k).start.abs_diff(was.start) <= MAX_MOVE, "{was:?} -> {:?}", b.band(k));
        }
        for _ in 0..100 {
            b.learn(&[1e6, 1.0, 1.0, 1.0]);
        }
        assert!((0..4).all(|k| b.band(k).len() >= MIN_ROWS));
        assert_eq!(b.band(3).end, 40);
    }

    #[test]
    fn times_that_are_not_positive_teach_nothing_and_small_grids_get_fewer_bands() {
        let mut b = Banding::default();
        b.fit(10, 2);
        b.learn(&[0.0, 5.0]);
        b.learn(&[f32::NAN, 5.0]);
        assert_eq!(b.band(0), 0..5);
        b.fit(3, 4);
        assert_eq!(b.len(), 1);
        b.fit(5, 4);
        assert_eq!(b.len(), 2);
    }
}
