//! Progress on stderr: an indicatif bar on a terminal, one plain line per
//! frame otherwise, nothing with `--quiet`.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::time::{Duration, Instant};

pub struct Progress {
    kind: Kind,
    /// The frame the run starts from (0, or a checkpoint's frame).
    first: u64,
    frames: u64,
    start: Instant,
}

enum Kind {
    Bar(ProgressBar),
    Lines,
    Quiet,
}

/// Where the run is after a frame.
pub struct FrameStatus {
    pub frame: u64,
    /// Simulated time [s].
    pub time: f64,
    /// Solver steps taken so far in this session.
    pub steps: u64,
    /// Extra per-frame facts (contacts, marbles), may be empty.
    pub detail: String,
}

impl Progress {
    /// Progress of frames `1..=frames`.
    #[cfg(feature = "render")]
    pub fn new(frames: u64, quiet: bool) -> Progress {
        Self::resumed(0, frames, quiet)
    }

    /// Progress of frames `first + 1..=frames` (a run resumed at `first`).
    pub fn resumed(first: u64, frames: u64, quiet: bool) -> Progress {
        let kind = if quiet {
            Kind::Quiet
        } else if std::io::stderr().is_terminal() {
            let bar = ProgressBar::with_draw_target(Some(frames), ProgressDrawTarget::stderr());
            let style = ProgressStyle::with_template("{bar:32.cyan/blue} frame {pos}/{len}  {msg}  ETA {eta}")
                .unwrap_or_else(|_| ProgressStyle::default_bar())
                .progress_chars("=> ");
            bar.set_style(style);
            bar.set_position(first);
            bar.enable_steady_tick(Duration::from_millis(200));
            Kind::Bar(bar)
        } else {
            Kind::Lines
        };
        Progress { kind, first, frames, start: Instant::now() }
    }

    /// Reports a finished frame.
    pub fn frame(&self, s: &FrameStatus) {
        let elapsed = self.start.elapsed().as_secs_f64();
        let rate = if elapsed > 0.0 { s.steps as f64 / elapsed } else { 0.0 };
        let sep = if s.detail.is_empty() { "" } else { "  " };
        match &self.kind {
            Kind::Quiet => {}
            Kind::Bar(bar) => {
                bar.set_position(s.frame);
                bar.set_message(format!("t = {:.3} s  {:.0} steps/s", s.time, rate));
                if !s.detail.is_empty() {
                    bar.println(format!("frame {:>5}  t = {:.3} s  {}", s.frame, s.time, s.detail));
                }
            }
            Kind::Lines => {
                let done = s.frame.saturating_sub(self.first);
                let eta = if done > 0 { elapsed / done as f64 * self.frames.saturating_sub(s.frame) as f64 } else { 0.0 };
                eprintln!(
                    "frame {}/{}  t = {:.3} s  {:.0} steps/s  ETA {:.1} s{sep}{}",
                    s.frame, self.frames, s.time, rate, eta, s.detail
                );
            }
        }
    }

    pub fn finish(&self) {
        if let Kind::Bar(bar) = &self.kind {
            bar.finish_and_clear();
        }
    }
}
