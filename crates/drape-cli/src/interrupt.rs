//! Ctrl-C and SIGTERM: the first one sets a flag that the frame loop reads
//! after every frame (it then writes a checkpoint and exits with
//! [`EXIT_INTERRUPTED`]); a second one while that is under way exits at once
//! with the same code. Either way every file on disk is complete, since each
//! is written under a temporary name and renamed.

use signal_hook::consts::{SIGINT, SIGTERM};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

/// The exit code of an interrupted run (128 + SIGINT, as shells report Ctrl-C).
pub const EXIT_INTERRUPTED: u8 = 130;

/// Whether SIGINT or SIGTERM has arrived.
#[derive(Clone)]
pub struct Interrupt(Arc<AtomicBool>);

impl Interrupt {
    /// Installs the handlers for SIGINT and SIGTERM.
    pub fn install() -> std::io::Result<Interrupt> {
        let flag = Arc::new(AtomicBool::new(false));
        for signal in [SIGINT, SIGTERM] {
            // Registered first, so it sees the flag before this signal sets it:
            // only a second signal ends the process.
            signal_hook::flag::register_conditional_shutdown(signal, EXIT_INTERRUPTED as i32, Arc::clone(&flag))?;
            signal_hook::flag::register(signal, Arc::clone(&flag))?;
        }
        Ok(Interrupt(flag))
    }

    pub fn requested(&self) -> bool {
        self.0.load(Ordering::Relaxed)
    }
}
