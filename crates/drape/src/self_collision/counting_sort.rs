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

/// Sorts the indices 0..n (n = `bucket.len()` = `key.len()`) by
/// (`bucket[i]`, `key[i]`, i) into `entries`, with `starts[b]..starts[b + 1]`
/// the range of bucket b. `buckets` is a power of two above every `bucket[i]`.
pub(crate) fn sort(bucket: &[u32], key: &[u64], buckets: usize, starts: &mut Vec<u32>, entries: &mut Vec<u32>) {
    let n = bucket.len();
    debug_assert!(buckets.is_power_of_two() && key.len() == n);
    let bits = buckets.trailing_zeros();
    let super_bits = SUPER_BITS.min(bits);
    let (supers, shift) = (1usize << super_bits, bits - super_bits);
    let parts = n.div_ceil(PART).max(1);
    let part = |p: usize| p * PART..((p + 1) * PART).min(n);
    // Pass 1: counts per (part, super-bucket)...
    let mut counts = vec![0u32; parts * supers];
    parallel::for_each_chunk(&mut counts, supers, |first, h| {
        for i in part(first / supers) {
            h[(bucket[i] >> shift) as usize] += 1;
        }
    });
    // ...each part's segment of each super-bucket, super-bucket by super-bucket...
    let mut moved = vec![0u32; n];
    let mut segments: Vec<Vec<&mut [u32]>> = (0..parts).map(|_| Vec::with_capacity(supers)).collect();
    let mut super_start = vec![0usize; supers + 1];
    let mut rest = &mut moved[..];
    for s in 0..supers {
        super_start[s] = n - rest.len();
        for (p, segs) in segments.iter_mut().enumerate() {
            let (seg, r) = rest.split_at_mut(counts[p * supers + s] as usize);
            segs.push(seg);
            rest = r;
        }
    }
    super_start[supers] = n;
    // ...filled by the parts in index order.
    parallel::for_each_item(&mut segments, |p, segs| {
        let mut cursor = vec![0usize; supers];
        for i in part(p) {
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
    let (mut src, mut dst, mut st) = (&moved[..], &mut entries[..], &mut starts[..buckets]);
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
        let mut at = *base as u32;
        for c in starts.iter_mut() {
            (*c, at) = (at, at + *c);
        }
        // Cursors: where the next entry of each bucket goes, relative to the run.
        let mut cursor: Vec<usize> = starts.iter().map(|&s| s as usize - *base).collect();
        for &i in src.iter() {
            let b = bucket[i as usize] as usize & low;
            dst[cursor[b]] = i;
            cursor[b] += 1;
        }
        // Entries are ascending within a bucket; a stable sort by key makes
        // each cell one run and keeps indices ascending within it.
        for (b, &end) in cursor.iter().enumerate() {
            let lo = starts[b] as usize - *base;
            if end - lo > 1 {
                dst[lo..end].sort_by_key(|&e| key[e as usize]);
            }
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
            super::sort(&bucket, &key, buckets, &mut starts, &mut entries);
            let (e, s) = reference(&bucket, &key, buckets);
            assert_eq!(entries, e, "n {n}, {buckets} buckets");
            assert_eq!(starts, s, "n {n}, {buckets} buckets");
        }
    }
}
