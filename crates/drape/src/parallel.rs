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
