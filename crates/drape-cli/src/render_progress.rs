//! Progress of rendering frames on stderr, as `drape run` shows simulation
//! progress: a bar on a terminal, one line per frame otherwise, nothing
//! with `--quiet`.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::time::Duration;

pub enum RenderProgress {
    Bar(ProgressBar),
    Lines,
    Quiet,
}

impl RenderProgress {
    pub fn new(quiet: bool) -> RenderProgress {
        if quiet {
            RenderProgress::Quiet
        } else if std::io::stderr().is_terminal() {
            let bar = ProgressBar::with_draw_target(None, ProgressDrawTarget::stderr());
            let style = ProgressStyle::with_template("{bar:32.green/blue} rendered {pos}/{len}  ETA {eta}")
                .unwrap_or_else(|_| ProgressStyle::default_bar())
                .progress_chars("=> ");
            bar.set_style(style);
            bar.enable_steady_tick(Duration::from_millis(200));
            RenderProgress::Bar(bar)
        } else {
            RenderProgress::Lines
        }
    }

    /// `done` of `total` pictures rendered.
    pub fn update(&self, done: usize, total: usize) {
        match self {
            RenderProgress::Quiet => {}
            RenderProgress::Bar(bar) => {
                bar.set_length(total as u64);
                bar.set_position(done as u64);
            }
            RenderProgress::Lines => eprintln!("rendered {done}/{total}"),
        }
    }

    pub fn finish(&self) {
        if let RenderProgress::Bar(bar) = self {
            bar.finish_and_clear();
        }
    }
}
