//! A switch for timing two variants of a kernel against each other in one
//! process (feature `experiment`, off by default).
//!
//! This host's slow phases come and go within seconds, so separate runs of
//! two builds cannot tell a few per cent apart, but neighbouring batches of
//! steps in one process can. A variant under test is written as
//! `if crate::experiment::on() { B } else { A }`; the `peer_scene` example,
//! built with `--features drape/experiment` and run with `AB=1`, flips the
//! switch between batches of 100 steps (A B B A A B …) and prints the median
//! ratio B/A of neighbouring batches with its quartiles (BENCHMARKS.md, "What
//! changed in the late session"). Read the switch outside the hot loops and
//! pass it in as a const generic parameter: read inside a vectorised lane
//! loop, its atomic load keeps the compiler from vectorising, and A and B
//! both run 8× slower. Without the feature [`on`] is the constant `false`,
//! so code under it compiles away; the library wires nothing to it between
//! experiments.

#[cfg(feature = "experiment")]
static ON: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// Whether variant B is selected (always false without the feature).
#[inline(always)]
pub fn on() -> bool {
    #[cfg(feature = "experiment")]
    {
        ON.load(std::sync::atomic::Ordering::Relaxed)
    }
    #[cfg(not(feature = "experiment"))]
    {
        false
    }
}

/// Selects variant B (`true`) or A. Returns false, and selects nothing,
/// when the library was built without the feature.
pub fn set(b: bool) -> bool {
    #[cfg(feature = "experiment")]
    {
        ON.store(b, std::sync::atomic::Ordering::Relaxed);
        true
    }
    #[cfg(not(feature = "experiment"))]
    {
        let _ = b;
        false
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_switch_turns_only_with_the_feature() {
        if cfg!(feature = "experiment") {
            assert!(set(true) && on());
            assert!(set(false) && !on());
        } else {
            assert!(!set(true) && !on(), "without the feature the switch stays off");
        }
    }
}
