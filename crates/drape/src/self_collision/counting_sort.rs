//! The spatial hash's sort: point indices laid out bucket by bucket, and by
//! cell key then index within a bucket, with a parallel counting sort.
//!
//! Pass 1 splits the points into fixed parts (by index, not by thread
//! count) and moves each into its super-bucket (the top bits of its bucket
//! number): per-part counts, offsets in (super-bucket, part) order, then each
//! part writes into its own contiguous segments. Pass 2 takes each
//! super-bucket's contiguous run on its own: a counting sort by the rest of
//! the bucket number, then each bucket sorted by key. Both passes are stable,
//! so the result is the one serial order — by (bucket, key, index) —
//! whatever the number of threads.

use crate::parallel;

/// One super-bucket's work in pass 2: where its run starts in `entries`, its
/// entries after pass 1, its slice of `entries`, its buckets' starts.
type Run<'a> = (usize, &'a [u32], &'a mut [u32], &'a mut [u32]);

/// Points per part of pass 1.
const PART: usize = 8192;
/// At most 2^SUPER_BITS super-buckets.
const SUPER_BITS: u32 = 8;

/// Buffers [`sort`] reuses between calls.
#[derive(Debug, Clone, Default)]
pub(crate) struct SortScratch {
    /// Pass 1: points per (part, super-bucket).
    counts: Vec<u32>,
    /// The indices after pass 1, super-bucket by super-bucket.
    moved: Vec<u32>,
}

/// Sorts the indices 0..n (n = `bucket.len()` = `key.len()`) by
/// (`bucket[i]`, `key[i]`, i) into `entries`, with `starts[b]..starts[b + 1]`
/// the range of bucket b. `buckets` is a power of two above every `bucket[i]`.
pub(crate) fn sort(bucket: &[u32], key: &[u64], buckets: usize, scratch: &mut SortScratch, starts: &mut Vec<u32>, entries: &mut Vec<u32>) {
    let n = bucket.len();
    debug_assert!(buckets.is_power_of_two() && key.len() == n);
    let bits = buckets.trailing_zeros();
    let super_bits = SUPER_BITS.min(bits);
    let (supers, shift) = (1usize << super_bits, bits - super_bits);
    let parts = n.div_ceil(PART).max(1);
    let part = |p: usize| p * PART..((p + 1) * PART).min(n);
    // Pass 1: counts per (part, super-bucket)...
    let counts = &mut scratch.counts;
    counts.clear();
    counts.resize(parts * supers, 0);
    parallel::for_each_chunk(counts, supers, |first, h| {
        for i in part(first / supers) {
            h[(bucket[i] >> shift) as usize] += 1;
        }
    });
    // ...each part's segment of each super-bucket, carved super-bucket by
    // super-bucket and kept part by part...
    scratch.moved.resize(n, 0);
    let mut segments: Vec<&mut [u32]> = std::iter::repeat_with(Default::default).take(parts * supers).collect();
    let mut super_start = [0usize; (1 << SUPER_BITS) + 1];
    let mut rest = &mut scratch.moved[..];
    for s in 0..supers {
        super_start[s] = n - rest.len();
        for p in 0..parts {
            let (seg, r) = rest.split_at_mut(counts[p * supers + s] as usize);
            segments[p * supers + s] = seg;
            rest = r;
        }
    }
    super_start[supers] = n;
    // ...filled by the parts in index order.
    parallel::for_each_chunk(&mut segments, supers, |first, segs| {
        let mut cursor = [0usize; 1 << SUPER_BITS];
        for i in part(first / supers) {
            let s = (bucket[i] >> shift) as usize;
            segs[s][cursor[s]] = i as u32;
            cursor[s] += 1;
        }
    });
    drop(segments);
    // Pass 2: each super-bucket's run by bucket, then by key.
    entries.clear();
    entries.resize(n, 0);
    starts.clear();
    starts.resize(buckets + 1, 0);
    let per_super = 1usize << shift;
    let mut runs: Vec<Run> = Vec::with_capacity(supers);
    let (mut src, mut dst, mut st) = (&scratch.moved[..], &mut entries[..], &mut starts[..buckets]);
    for s in 0..supers {
        let len = super_start[s + 1] - super_start[s];
        let (a, b) = src.split_at(len);
        let (c, d) = dst.split_at_mut(len);
        let (e, f) = st.split_at_mut(per_super);
        runs.push((super_start[s], a, c, e));
        (src, dst, st) = (b, d, f);
    }
    parallel::for_each_item(&mut runs, |_, (base, src, dst, starts)| {
        let low = per_super - 1;
        for &i in src.iter() {
            starts[bucket[i as usize] as usize & low] += 1;
        }
        // Each bucket's start relative to the run, then advanced as its
        // entries are written: it ends at the bucket's end.
        let mut at = 0;
        for c in starts.iter_mut() {
            (*c, at) = (at, at + *c);
        }
        for &i in src.iter() {
            let b = &mut starts[bucket[i as usize] as usize & low];
            dst[*b as usize] = i;
            *b += 1;
        }
        // Entries are ascending within a bucket; a stable sort by key makes
        // each cell one run and keeps indices ascending within it.
        let mut lo = 0;
        for end in starts.iter_mut() {
            let hi = *end as usize;
            if hi - lo > 1 {
                dst[lo..hi].sort_by_key(|&e| key[e as usize]);
            }
            // Back from the end to the start of the bucket, made absolute.
            *end = (*base + lo) as u32;
            lo = hi;
        }
    });
    starts[buckets] = n as u32;
}

#[cfg(test)]
mod tests {
    /// The serial definition: indices sorted by (bucket, key, index).
    fn reference(bucket: &[u32], key: &[u64], buckets: usize) -> (Vec<u32>, Vec<u32>) {
        let mut entries: Vec<u32> = (0..bucket.len() as u32).collect();
        entries.sort_by_key(|&i| (bucket[i as usize], key[i as usize], i));
        let mut starts = vec![0u32; buckets + 1];
        for &b in bucket {
            starts[b as usize + 1] += 1;
        }
        for b in 0..buckets {
            starts[b + 1] += starts[b];
        }
        (entries, starts)
    }

    #[test]
    fn parallel_counting_sort_gives_the_serial_order_for_one_or_many_parts() {
        let mut seed = 0x9E37_79B9u64;
        let mut next = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            seed
        };
        for (n, buckets) in [(0usize, 16usize), (1, 16), (100, 16), (8192, 16384), (30_000, 65_536), (30_000, 1 << 12), (20_000, 64)] {
            let bucket: Vec<u32> = (0..n).map(|_| (next() % buckets as u64) as u32).collect();
            // Few distinct keys, so buckets hold several cells and equal keys.
            let key: Vec<u64> = (0..n).map(|_| next() % 7).collect();
            let (mut starts, mut entries) = (Vec::new(), Vec::new());
            super::sort(&bucket, &key, buckets, &mut Default::default(), &mut starts, &mut entries);
            let (e, s) = reference(&bucket, &key, buckets);
            assert_eq!(entries, e, "n {n}, {buckets} buckets");
            assert_eq!(starts, s, "n {n}, {buckets} buckets");
        }
    }
}
