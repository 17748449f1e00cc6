//! The one place that decides between threads and a plain loop. Work is cut
//! into fixed chunks, and each output element is written by exactly one
//! closure call, so results do not depend on the number of threads.

/// Calls `f(first_index, chunk)` for consecutive chunks of `out`.
pub fn for_each_chunk<T: Send>(out: &mut [T], chunk: usize, f: impl Fn(usize, &mut [T]) + Sync + Send) {
    #[cfg(feature = "parallel")]
    {
        use rayon::prelude::*;
        if out.len() > chunk {
            out.par_chunks_mut(chunk).enumerate().for_each(|(c, s)| f(c * chunk, s));
            return;
        }
    }
    for (c, s) in out.chunks_mut(chunk).enumerate() {
        f(c * chunk, s);
    }
}

/// Calls `f(k, &mut items[k])` for every item (work items of uneven sizes
/// that the caller has cut).
pub fn for_each_item<T: Send>(items: &mut [T], f: impl Fn(usize, &mut T) + Sync + Send) {
    #[cfg(feature = "parallel")]
    {
        use rayon::prelude::*;
        if items.len() > 1 {
            items.par_iter_mut().enumerate().for_each(|(k, t)| f(k, t));
            return;
        }
    }
    for (k, t) in items.iter_mut().enumerate() {
        f(k, t);
    }
}

/// Like [`for_each_chunk`], also handing chunk `k` the scratch item
/// `scratch[k]` (which must have one item per chunk).
pub fn for_each_chunk_with<T: Send, S: Send>(out: &mut [T], chunk: usize, scratch: &mut [S], f: impl Fn(usize, &mut [T], &mut S) + Sync + Send) {
    debug_assert_eq!(scratch.len(), out.len().div_ceil(chunk));
    #[cfg(feature = "parallel")]
    {
        use rayon::prelude::*;
        if scratch.len() > 1 {
            out.par_chunks_mut(chunk).zip(scratch.par_iter_mut()).enumerate().for_each(|(k, (x, s))| f(k, x, s));
            return;
        }
    }
    for (k, (x, s)) in out.chunks_mut(chunk).zip(scratch.iter_mut()).enumerate() {
        f(k, x, s);
    }
}

/// Like [`for_each_chunk`] over two equally long outputs cut at the same
/// places, also handing chunk `k` the scratch item `scratch[k]`
/// (which must have one item per chunk).
pub fn for_each_chunk2_with<A: Send, B: Send, S: Send>(
    a: &mut [A],
    b: &mut [B],
    chunk: usize,
    scratch: &mut [S],
    f: impl Fn(usize, &mut [A], &mut [B], &mut S) + Sync + Send,
) {
    debug_assert_eq!(a.len(), b.len());
    debug_assert_eq!(scratch.len(), a.len().div_ceil(chunk));
    #[cfg(feature = "parallel")]
    {
        use rayon::prelude::*;
        if scratch.len() > 1 {
            a.par_chunks_mut(chunk)
                .zip(b.par_chunks_mut(chunk))
                .zip(scratch.par_iter_mut())
                .enumerate()
                .for_each(|(k, ((x, y), s))| f(k, x, y, s));
            return;
        }
    }
    for (k, ((x, y), s)) in a.chunks_mut(chunk).zip(b.chunks_mut(chunk)).zip(scratch.iter_mut()).enumerate() {
        f(k, x, y, s);
    }
}

/// A pool of worker threads of its own, for a solver that should not use
/// rayon's global pool (see [`crate::Solver::with_threads`]).
#[derive(Debug, Clone, Default)]
pub struct Pool {
    #[cfg(feature = "parallel")]
    pool: Option<std::sync::Arc<rayon::ThreadPool>>,
}

impl Pool {
    /// A pool of `threads` workers (1 runs everything on one worker).
    pub fn with_threads(threads: usize) -> Result<Pool, crate::error::ThreadsError> {
        #[cfg(feature = "parallel")]
        {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads.max(1)).build().map_err(|e| crate::error::ThreadsError(e.to_string()))?;
            Ok(Pool { pool: Some(std::sync::Arc::new(pool)) })
        }
        #[cfg(not(feature = "parallel"))]
        {
            let _ = threads;
            Ok(Pool {})
        }
    }

    /// Runs `f` on a worker thread of this pool (or of the global pool, for
    /// the default), with the other workers spinning meanwhile
    /// ([`with_spinning_helpers`]), so the parallel loops inside `f` split
    /// work among awake workers directly. A caller outside the pool would
    /// hand each loop over and sleep, and a sleeping worker takes tens of
    /// microseconds to wake: as long as a whole step of a small cloth.
    /// Already on a worker, or without the `parallel` feature, `f` simply runs.
    pub fn run<R: Send>(&self, f: impl FnOnce() -> R + Send) -> R {
        #[cfg(feature = "parallel")]
        {
            if let Some(p) = &self.pool {
                return p.install(|| with_spinning_helpers(f));
            }
            if rayon::current_thread_index().is_none() {
                // `scope` runs its body on a worker of the global pool.
                return rayon::scope(|_| with_spinning_helpers(f));
            }
        }
        f()
    }
}

/// Runs `f` on this worker while the pool's other workers spin, executing
/// whatever work `f`'s parallel loops put up for stealing, until `f` is done
/// or a helper has found nothing to do for [`HELPER_PATIENCE`]. The patience
/// also ends the one wait that could last forever: two solvers stepping at
/// once from two threads, each one's helper spinning on the other's worker,
/// above the other's unfinished step.
#[cfg(feature = "parallel")]
fn with_spinning_helpers<R: Send>(f: impl FnOnce() -> R + Send) -> R {
    use std::sync::atomic::{AtomicBool, Ordering};
    let helpers = rayon::current_num_threads().saturating_sub(1);
    if helpers == 0 {
        return f();
    }
    let owner = rayon::current_thread_index();
    let done = AtomicBool::new(false);
    /// Sets `done` however `f` ends, so no helper spins on after a panic.
    struct Done<'a>(&'a AtomicBool);
    impl Drop for Done<'_> {
        fn drop(&mut self) {
            self.0.store(true, Ordering::Release);
        }
    }
    rayon::in_place_scope(|s| {
        for _ in 0..helpers {
            s.spawn(|_| {
                // The owner may pick its own helper up while it waits for
                // stolen work: it must not spin on what only it can end.
                if rayon::current_thread_index() == owner {
                    return;
                }
                let mut idle_since = std::time::Instant::now();
                let mut idle_rounds = 0u32;
                while !done.load(Ordering::Acquire) {
                    if rayon::yield_now() == Some(rayon::Yield::Executed) {
                        idle_rounds = 0;
                        continue;
                    }
                    std::hint::spin_loop();
                    idle_rounds += 1;
                    if idle_rounds == 1 {
                        idle_since = std::time::Instant::now();
                    } else if idle_rounds.is_multiple_of(256) && idle_since.elapsed() > HELPER_PATIENCE {
                        return;
                    }
                }
            });
        }
        let _done = Done(&done);
        f()
    })
}

/// How long a spinning helper waits for work before it leaves the solver to
/// rayon's usual sleeping and waking: longer than the serial part of any
/// step of a mid-sized cloth, short enough not to matter when it does not help.
#[cfg(feature = "parallel")]
const HELPER_PATIENCE: std::time::Duration = std::time::Duration::from_millis(2);

/// Threads the parallel loops use (1 without the `parallel` feature).
pub fn threads() -> usize {
    #[cfg(feature = "parallel")]
    {
        rayon::current_num_threads()
    }
    #[cfg(not(feature = "parallel"))]
    {
        1
    }
}
