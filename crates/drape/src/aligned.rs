//! [`Aligned`]: a buffer of `f32` whose first element starts a 64-byte cache
//! line, for the stencil's rows.
//!
//! The stencil writes whole vector blocks of 16 floats at a time. In an
//! ordinary `Vec<f32>` (16-byte aligned by the allocator) every such block
//! straddles two cache lines, and a store that straddles two lines costs
//! about two. Rows that start at a multiple of 16 floats in an aligned
//! buffer keep every block on one line.
//!
//! The grid stencil's spring parameters live in one such buffer too, packed
//! row by row: as separate aligned arrays of one size, the same row of each
//! would fall into the same level-1 cache sets.

use std::ops::{Deref, DerefMut};

/// One cache line of floats.
#[repr(C, align(64))]
#[derive(Clone, Copy, PartialEq)]
struct Line([f32; 16]);

/// `len` floats, the first on a 64-byte boundary. Derefs to `[f32]`.
#[derive(Clone, Default, PartialEq)]
pub struct Aligned {
    lines: Vec<Line>,
    len: usize,
}

impl Aligned {
    /// `len` zeros.
    pub fn zeroed(len: usize) -> Aligned {
        Aligned { lines: vec![Line([0.0; 16]); len.div_ceil(16)], len }
    }
}

impl Deref for Aligned {
    type Target = [f32];
    #[inline(always)]
    fn deref(&self) -> &[f32] {
        // SAFETY: `lines` holds 16 · lines.len() ≥ `len` initialised floats
        // (`zeroed` makes it so and nothing changes either), laid out one
        // after another (`Line` is `repr(C)` around `[f32; 16]`, no padding).
        // A plain pointer cast, not `bytemuck::cast_slice`: the compiler
        // sees through it, so the stencil's loops keep their bounds checks
        // hoisted.
        unsafe { std::slice::from_raw_parts(self.lines.as_ptr().cast::<f32>(), self.len) }
    }
}

impl DerefMut for Aligned {
    #[inline(always)]
    fn deref_mut(&mut self) -> &mut [f32] {
        // SAFETY: as in `deref`, and `&mut self` makes the borrow unique.
        unsafe { std::slice::from_raw_parts_mut(self.lines.as_mut_ptr().cast::<f32>(), self.len) }
    }
}

impl std::fmt::Debug for Aligned {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        (**self).fmt(f)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn starts_on_a_cache_line_and_holds_exactly_len_floats() {
        for len in [0, 1, 15, 16, 17, 1000] {
            let mut a = Aligned::zeroed(len);
            assert_eq!(a.len(), len);
            assert!(a.iter().all(|&x| x == 0.0));
            if len > 0 {
                assert_eq!(a.as_ptr() as usize % 64, 0, "len {len}");
                a[len - 1] = 2.0;
                assert_eq!(a[len - 1], 2.0);
            }
        }
        assert_eq!(Aligned::zeroed(3), Aligned::zeroed(3));
        assert_ne!(Aligned::zeroed(3), Aligned::zeroed(4));
    }
}
