//! [`Clock`]: how simulated time is cut into frames and steps. The step
//! length is divided out here and time advanced here, for the solver and
//! for anyone who needs the times the solver reaches (a resumed film).

/// Frames of `frame_dt` seconds, each `substeps` equal steps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Clock {
    frame_dt: f32,
    substeps: u32,
}

impl Clock {
    /// `frame_dt` [s] per frame in `substeps` steps (0 counts as 1).
    pub fn new(frame_dt: f32, substeps: u32) -> Clock {
        Clock { frame_dt, substeps: substeps.max(1) }
    }

    /// Frame length [s].
    pub fn frame_dt(&self) -> f32 {
        self.frame_dt
    }

    /// Steps per frame (at least 1).
    pub fn substeps(&self) -> u32 {
        self.substeps
    }

    /// Step length [s]: the one place it is computed.
    pub fn step_dt(&self) -> f32 {
        self.frame_dt / self.substeps as f32
    }

    /// The time after a step of `dt` seconds from `t` [s]. Summed step by
    /// step in f64, so long runs do not lose steps to rounding.
    #[inline]
    pub fn advance(t: f64, dt: f32) -> f64 {
        t + dt as f64
    }

    /// The time [s] at the end of frame 0, 1, 2, … of a run from t = 0: the
    /// same sums the solver makes.
    pub fn frame_times(self) -> impl Iterator<Item = f64> {
        let dt = self.step_dt();
        std::iter::successors(Some(0.0f64), move |&t| Some((0..self.substeps).fold(t, |t, _| Clock::advance(t, dt))))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_times_are_the_step_by_step_sums() {
        let c = Clock::new(1.0 / 30.0, 7);
        let times: Vec<f64> = c.frame_times().take(4).collect();
        let mut t = 0.0f64;
        let mut expect = vec![t];
        for _ in 0..3 {
            for _ in 0..7 {
                t += c.step_dt() as f64;
            }
            expect.push(t);
        }
        assert_eq!(times, expect);
        assert_eq!(Clock::new(0.1, 0).substeps(), 1);
    }
}
