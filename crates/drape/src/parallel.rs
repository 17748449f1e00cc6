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
