//! Runs kernels compiled for the widest vector unit the processor has.
//!
//! The kernels are plain loops over fixed-size lane arrays that the compiler
//! vectorises. [`multiversion!`] makes copies of a kernel compiled with
//! AVX-512F (which implies FMA) and with AVX2 and FMA enabled and picks one
//! at run time, so the kernel uses 16 or 8 lanes per instruction where it
//! can. The kernels use only IEEE add, sub, mul, div, sqrt and fused
//! multiply–add, the last only where written (`f32::mul_add`, never
//! contracted by the compiler), so every copy gives the same bits: in code
//! compiled without FMA (the plain copy, used where the processor lacks
//! AVX2 and FMA, and code outside the kernels) `mul_add` is a call of the
//! runtime's correctly rounded `fmaf`, bit for bit the same but a call per
//! operation, so the plain copy of the spring kernel runs several times
//! slower than the vectorised ones.
//!
//! The few steps the compiler does not vectorise well by itself (the
//! AoS ↔ SoA copies, the lane masks and the gathers) are the methods of an [`Isa`]: each
//! copy of a kernel gets its own as a value, [`Avx512`] in the AVX-512 copy,
//! [`Avx2`] in the AVX2 one and [`Plain`] (lane by lane) in the plain one
//! (the gathers of the mesh cloths' springs are their own instructions in
//! the first two), so the choice is made once
//! per kernel call and the AVX-512 versions inline into the kernel rather
//! than being chosen at every block.

/// `multiversion!(fn name<G: Bound>(args) -> R => body)` defines `name`,
/// which calls the `#[inline(always)]` function `body(isa, args)` through a
/// copy compiled for AVX-512F (with `isa` = [`Avx512`]) or for AVX2 with FMA
/// (with [`Avx2`]) when the processor has it, else plainly (with [`Plain`]).
macro_rules! multiversion {
    ($(#[$m:meta])* $vis:vis fn $name:ident $(<$($g:ident: $b:path),*>)? ($($arg:ident: $ty:ty),* $(,)?) $(-> $ret:ty)? => $body:ident) => {
        $(#[$m])*
        $vis fn $name $(<$($g: $b),*>)? ($($arg: $ty),*) $(-> $ret)? {
            #[cfg(target_arch = "x86_64")]
            {
                #[target_feature(enable = "avx512f")]
                fn wide $(<$($g: $b),*>)? ($($arg: $ty),*) $(-> $ret)? {
                    // SAFETY: `wide` is only called once AVX-512F is detected (below).
                    $body(unsafe { crate::simd::Avx512::new_unchecked() }, $($arg),*)
                }
                #[target_feature(enable = "avx2,fma")]
                fn mid $(<$($g: $b),*>)? ($($arg: $ty),*) $(-> $ret)? {
                    // SAFETY: `mid` is only called once AVX2 and FMA are detected (below).
                    $body(unsafe { crate::simd::Avx2::new_unchecked() }, $($arg),*)
                }
                let narrowest = crate::simd::forced();
                if narrowest == 0 && std::arch::is_x86_feature_detected!("avx512f") {
                    // SAFETY: the processor supports AVX-512F, checked just above.
                    return unsafe { wide($($arg),*) };
                }
                if narrowest <= 1 && std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma") {
                    // SAFETY: the processor supports AVX2 and FMA, checked just above.
                    return unsafe { mid($($arg),*) };
                }
            }
            $body(crate::simd::Plain, $($arg),*)
        }
    };
}

pub(crate) use multiversion;

/// In the library's own tests, the widest copy the kernels may run (0 the
/// widest the processor has, 1 at most the AVX2 one, 2 the plain one), so
/// one test can check that all copies give the same bits; always 0 otherwise.
#[cfg(test)]
pub(crate) static FORCE: std::sync::atomic::AtomicU8 = std::sync::atomic::AtomicU8::new(0);

#[cfg(target_arch = "x86_64")]
#[inline(always)]
pub(crate) fn forced() -> u8 {
    #[cfg(test)]
    {
        FORCE.load(std::sync::atomic::Ordering::Relaxed)
    }
    #[cfg(not(test))]
    {
        0
    }
}

/// The vector steps a kernel copy may use. Every implementation gives the
/// same values; they differ only in the instructions.
pub(crate) trait Isa: Copy {
    /// Splits x0 y0 z0 x1 y1 z1 … into `x`, `y`, `z` (as many as `x` holds;
    /// `src` holds three times that).
    fn deinterleave3(self, src: &[f32], x: &mut [f32], y: &mut [f32], z: &mut [f32]);
    /// The inverse of [`Isa::deinterleave3`] for one block of 16: writes x0 y0 z0 … x15 y15 z15.
    fn interleave3(self, x: &[f32; 16], y: &[f32; 16], z: &[f32; 16], out: &mut [f32; 48]);
    /// Bit l set when `a[l] != 0` (true for NaN).
    fn mask_nonzero(self, a: &[f32; 16]) -> u32;
    /// Bit l set when the point (`x[l]`, `y[l]`, `z[l]`) is within
    /// √`bound2` of `centre`: d² = (dx·dx + dy·dy) + dz·dz ≤ `bound2`, in
    /// that order (false for NaN).
    fn mask_within(self, x: &[f32; 16], y: &[f32; 16], z: &[f32; 16], centre: [f32; 3], bound2: f32) -> u32;
    /// Bit l set when the point (`x[l]`, `y[l]`, `z[l]`) lies on the side of
    /// the plane n·p = `offset` that n points away from, or on it:
    /// (nx·x + ny·y) + nz·z ≤ `offset`, in that order (false for NaN).
    fn mask_below(self, x: &[f32; 16], y: &[f32; 16], z: &[f32; 16], normal: [f32; 3], offset: f32) -> u32;
    /// The points `flat[3·j]`, `flat[3·j + 1]`, `flat[3·j + 2]` for
    /// j = `index[l]`, as x, y, z lanes.
    ///
    /// # Safety
    /// 3·`index[l]` + 2 < `flat.len()` ≤ `i32::MAX` for every lane.
    unsafe fn gather3(self, flat: &[f32], index: &[u32; 16]) -> [[f32; 16]; 3];
}

/// Lane by lane: any processor.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Plain;

/// [`Plain`]'s steps (inlined into the AVX2 copy of each kernel, except the
/// lane masks, which stay out of line), and AVX2's gather instruction for
/// [`Isa::gather3`]. A value exists only where the processor
/// has AVX2 and FMA (the promise of [`Avx2::new_unchecked`]); off x86-64
/// the type has no values at all.
#[derive(Clone, Copy, Debug)]
#[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))] // never made there, by design
pub(crate) struct Avx2(#[cfg(target_arch = "x86_64")] (), #[cfg(not(target_arch = "x86_64"))] std::convert::Infallible);

#[cfg(target_arch = "x86_64")]
impl Avx2 {
    /// # Safety
    /// The processor must support AVX2 and FMA.
    #[inline(always)]
    pub(crate) unsafe fn new_unchecked() -> Avx2 {
        Avx2(())
    }
    /// `Some` where the processor supports AVX2 and FMA.
    #[cfg(test)]
    pub(crate) fn detect() -> Option<Avx2> {
        (std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")).then_some(Avx2(()))
    }
}

/// AVX-512F shuffles and mask comparisons. A value exists only where the
/// processor has AVX-512F (the promise of [`Avx512::new_unchecked`], or in
/// the tests a detection), which is what makes its methods sound. Off
/// x86-64 the type has no values at all.
#[derive(Clone, Copy, Debug)]
#[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))] // never made there, by design
pub(crate) struct Avx512(#[cfg(target_arch = "x86_64")] (), #[cfg(not(target_arch = "x86_64"))] std::convert::Infallible);

#[cfg(target_arch = "x86_64")]
impl Avx512 {
    /// # Safety
    /// The processor must support AVX-512F.
    #[inline(always)]
    pub(crate) unsafe fn new_unchecked() -> Avx512 {
        Avx512(())
    }
    /// `Some` where the processor supports AVX-512F.
    #[cfg(test)]
    pub(crate) fn detect() -> Option<Avx512> {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx512f") {
            return Some(Avx512(()));
        }
        None
    }
}

impl Isa for Plain {
    #[inline(always)]
    fn deinterleave3(self, src: &[f32], x: &mut [f32], y: &mut [f32], z: &mut [f32]) {
        let n = x.len().min(y.len()).min(z.len()).min(src.len() / 3);
        for i in 0..n {
            (x[i], y[i], z[i]) = (src[3 * i], src[3 * i + 1], src[3 * i + 2]);
        }
    }
    #[inline(always)]
    fn interleave3(self, x: &[f32; 16], y: &[f32; 16], z: &[f32; 16], out: &mut [f32; 48]) {
        for l in 0..16 {
            (out[3 * l], out[3 * l + 1], out[3 * l + 2]) = (x[l], y[l], z[l]);
        }
    }
    #[inline(always)]
    fn mask_nonzero(self, a: &[f32; 16]) -> u32 {
        let mut m = 0;
        for (l, x) in a.iter().enumerate() {
            m |= ((*x != 0.0) as u32) << l;
        }
        m
    }
    /// Not inlined: inlined, the compiler hoisted parts of this loop out of
    /// the caller's loop over colliders, and the loads then stalled on the
    /// stores just before them.
    #[inline(never)]
    fn mask_within(self, x: &[f32; 16], y: &[f32; 16], z: &[f32; 16], centre: [f32; 3], bound2: f32) -> u32 {
        let mut m = 0;
        for l in 0..16 {
            let (dx, dy, dz) = (x[l] - centre[0], y[l] - centre[1], z[l] - centre[2]);
            m |= (((dx * dx + dy * dy) + dz * dz <= bound2) as u32) << l;
        }
        m
    }
    #[inline(never)]
    fn mask_below(self, x: &[f32; 16], y: &[f32; 16], z: &[f32; 16], normal: [f32; 3], offset: f32) -> u32 {
        let mut m = 0;
        for l in 0..16 {
            m |= (((normal[0] * x[l] + normal[1] * y[l]) + normal[2] * z[l] <= offset) as u32) << l;
        }
        m
    }
    #[inline(always)]
    unsafe fn gather3(self, flat: &[f32], index: &[u32; 16]) -> [[f32; 16]; 3] {
        let mut out = [[0.0f32; 16]; 3];
        for l in 0..16 {
            let j = 3 * index[l] as usize;
            for (c, o) in out.iter_mut().enumerate() {
                // SAFETY: 3·index[l] + 2 < flat.len() (the caller's promise).
                o[l] = unsafe { *flat.get_unchecked(j + c) };
            }
        }
        out
    }
}

#[cfg(target_arch = "x86_64")]
impl Isa for Avx2 {
    #[inline(always)]
    fn deinterleave3(self, src: &[f32], x: &mut [f32], y: &mut [f32], z: &mut [f32]) {
        Plain.deinterleave3(src, x, y, z)
    }
    #[inline(always)]
    fn interleave3(self, x: &[f32; 16], y: &[f32; 16], z: &[f32; 16], out: &mut [f32; 48]) {
        Plain.interleave3(x, y, z, out)
    }
    #[inline(always)]
    fn mask_nonzero(self, a: &[f32; 16]) -> u32 {
        Plain.mask_nonzero(a)
    }
    #[inline(always)]
    fn mask_within(self, x: &[f32; 16], y: &[f32; 16], z: &[f32; 16], centre: [f32; 3], bound2: f32) -> u32 {
        Plain.mask_within(x, y, z, centre, bound2)
    }
    #[inline(always)]
    fn mask_below(self, x: &[f32; 16], y: &[f32; 16], z: &[f32; 16], normal: [f32; 3], offset: f32) -> u32 {
        Plain.mask_below(x, y, z, normal, offset)
    }
    /// Six gathers of 8 lanes, straight into vector registers (lane-by-lane
    /// loads into an array stall the vector loads that read it back).
    #[inline(always)]
    unsafe fn gather3(self, flat: &[f32], index: &[u32; 16]) -> [[f32; 16]; 3] {
        // SAFETY: an `Avx2` exists only where the processor supports AVX2;
        // the indices are in bounds (the caller's promise).
        unsafe { avx2::gather3(flat, index) }
    }
}

#[cfg(target_arch = "x86_64")]
impl Isa for Avx512 {
    /// Whole blocks of 16 through shuffles, the rest one by one.
    #[inline(always)]
    fn deinterleave3(self, src: &[f32], x: &mut [f32], y: &mut [f32], z: &mut [f32]) {
        let n = x.len().min(y.len()).min(z.len()).min(src.len() / 3);
        // SAFETY: an `Avx512` exists only where the processor supports AVX-512F.
        let done = unsafe { avx512::deinterleave3(&src[..3 * n], &mut x[..n], &mut y[..n], &mut z[..n]) };
        Plain.deinterleave3(&src[3 * done..3 * n], &mut x[done..n], &mut y[done..n], &mut z[done..n]);
    }
    #[inline(always)]
    fn interleave3(self, x: &[f32; 16], y: &[f32; 16], z: &[f32; 16], out: &mut [f32; 48]) {
        // SAFETY: as above.
        unsafe { avx512::interleave3(x, y, z, out) }
    }
    /// One vector comparison (left to the compiler, a mask of 16 lanes comes
    /// out as pieces of 8, 4, 2 and 1 lanes).
    #[inline(always)]
    fn mask_nonzero(self, a: &[f32; 16]) -> u32 {
        // SAFETY: as above.
        unsafe { avx512::mask_nonzero(a) }
    }
    /// One pass of vector operations that stays in registers.
    #[inline(always)]
    fn mask_within(self, x: &[f32; 16], y: &[f32; 16], z: &[f32; 16], centre: [f32; 3], bound2: f32) -> u32 {
        // SAFETY: as above.
        unsafe { avx512::mask_within(x, y, z, centre, bound2) }
    }
    #[inline(always)]
    fn mask_below(self, x: &[f32; 16], y: &[f32; 16], z: &[f32; 16], normal: [f32; 3], offset: f32) -> u32 {
        // SAFETY: as above.
        unsafe { avx512::mask_below(x, y, z, normal, offset) }
    }
    /// Three gathers of 16 lanes.
    #[inline(always)]
    unsafe fn gather3(self, flat: &[f32], index: &[u32; 16]) -> [[f32; 16]; 3] {
        // SAFETY: as above; the indices are in bounds (the caller's promise).
        unsafe { avx512::gather3(flat, index) }
    }
}

/// Off x86-64 an `Avx512` cannot exist: its methods are never called.
#[cfg(not(target_arch = "x86_64"))]
impl Avx512 {
    #[cfg(test)]
    pub(crate) fn detect() -> Option<Avx512> {
        None
    }
}

/// Off x86-64 an `Avx512` or an `Avx2` cannot exist: their methods are never called.
#[cfg(not(target_arch = "x86_64"))]
macro_rules! uninhabited_isa {
    ($t:ty) => {
        impl Isa for $t {
            fn deinterleave3(self, _: &[f32], _: &mut [f32], _: &mut [f32], _: &mut [f32]) {
                match self.0 {}
            }
            fn interleave3(self, _: &[f32; 16], _: &[f32; 16], _: &[f32; 16], _: &mut [f32; 48]) {
                match self.0 {}
            }
            fn mask_nonzero(self, _: &[f32; 16]) -> u32 {
                match self.0 {}
            }
            fn mask_within(self, _: &[f32; 16], _: &[f32; 16], _: &[f32; 16], _: [f32; 3], _: f32) -> u32 {
                match self.0 {}
            }
            fn mask_below(self, _: &[f32; 16], _: &[f32; 16], _: &[f32; 16], _: [f32; 3], _: f32) -> u32 {
                match self.0 {}
            }
            unsafe fn gather3(self, _: &[f32], _: &[u32; 16]) -> [[f32; 16]; 3] {
                match self.0 {}
            }
        }
    };
}
#[cfg(not(target_arch = "x86_64"))]
uninhabited_isa!(Avx512);
#[cfg(not(target_arch = "x86_64"))]
uninhabited_isa!(Avx2);

#[cfg(target_arch = "x86_64")]
mod avx2 {
    use std::arch::x86_64::*;

    /// [`super::Isa::gather3`].
    ///
    /// # Safety
    /// As the trait method's.
    #[inline]
    #[target_feature(enable = "avx2,fma")]
    pub(super) unsafe fn gather3(flat: &[f32], index: &[u32; 16]) -> [[f32; 16]; 3] {
        let mut out = [[0.0f32; 16]; 3];
        for half in 0..2 {
            // SAFETY: an 8-lane load from lanes 8·half.. of a 16-lane array;
            // the gathers read flat[3·index[l] + c], in bounds by the
            // caller's promise, and the offsets fit i32 (flat.len() ≤
            // i32::MAX); 8-float stores into 16-float arrays at 8·half.
            unsafe {
                let i3 = _mm256_mullo_epi32(_mm256_loadu_si256(index.as_ptr().add(8 * half).cast()), _mm256_set1_epi32(3));
                for (c, o) in out.iter_mut().enumerate() {
                    _mm256_storeu_ps(o.as_mut_ptr().add(8 * half), _mm256_i32gather_ps::<4>(flat.as_ptr().add(c), i3));
                }
            }
        }
        out
    }
}

#[cfg(target_arch = "x86_64")]
mod avx512 {
    use std::arch::x86_64::*;

    /// Index vectors for `_mm512_permutex2var_ps`: 0–15 pick from the first
    /// source, 16–31 from the second.
    ///
    /// Deinterleave, component `c`: step 1 (`second` false) takes the
    /// component of vertices 0..=10 from the first 32 floats; step 2 keeps
    /// those lanes and adds the rest from the third 16 floats.
    const fn gather(c: usize, second: bool) -> [i32; 16] {
        let mut idx = [0i32; 16];
        let mut l = 0;
        while l < 16 {
            let e = 3 * l + c;
            idx[l] = match (e < 32, second) {
                (true, false) => e as i32,
                (true, true) => l as i32,
                (false, false) => 0,
                (false, true) => (16 + e - 32) as i32,
            };
            l += 1;
        }
        idx
    }
    /// Interleave, output vector k: step 1 (`z` false) places the x and y
    /// elements, step 2 keeps those and adds the z ones.
    const fn scatter(k: usize, z: bool) -> [i32; 16] {
        let mut idx = [0i32; 16];
        let mut i = 0;
        while i < 16 {
            let e = 16 * k + i;
            let (v, c) = (e / 3, e % 3);
            idx[i] = match (c, z) {
                (0, false) => v as i32,
                (1, false) => (16 + v) as i32,
                (2, true) => (16 + v) as i32,
                (_, true) => i as i32,
                _ => 0,
            };
            i += 1;
        }
        idx
    }
    const AB: [[i32; 16]; 3] = [gather(0, false), gather(1, false), gather(2, false)];
    const C: [[i32; 16]; 3] = [gather(0, true), gather(1, true), gather(2, true)];
    const XY: [[i32; 16]; 3] = [scatter(0, false), scatter(1, false), scatter(2, false)];
    const Z: [[i32; 16]; 3] = [scatter(0, true), scatter(1, true), scatter(2, true)];

    #[inline]
    #[target_feature(enable = "avx512f")]
    fn index(i: &[i32; 16]) -> __m512i {
        // SAFETY: reads 64 bytes from a 64-byte array.
        unsafe { _mm512_loadu_si512(i.as_ptr().cast()) }
    }

    /// Whole blocks of 16 of [`super::Isa::deinterleave3`]; returns how many vertices it did.
    #[inline]
    #[target_feature(enable = "avx512f")]
    pub(super) fn deinterleave3(src: &[f32], x: &mut [f32], y: &mut [f32], z: &mut [f32]) -> usize {
        let blocks = x.len() / 16;
        let (ab, c) = ([index(&AB[0]), index(&AB[1]), index(&AB[2])], [index(&C[0]), index(&C[1]), index(&C[2])]);
        for (k, s) in src.chunks_exact(48).take(blocks).enumerate() {
            // SAFETY: `s` holds 48 floats, each output 16 from 16·k (k < blocks = len / 16).
            unsafe {
                let (a, b, cc) = (_mm512_loadu_ps(s.as_ptr()), _mm512_loadu_ps(s.as_ptr().add(16)), _mm512_loadu_ps(s.as_ptr().add(32)));
                for (q, out) in [&mut *x, &mut *y, &mut *z].into_iter().enumerate() {
                    let t = _mm512_permutex2var_ps(a, ab[q], b);
                    _mm512_storeu_ps(out.as_mut_ptr().add(16 * k), _mm512_permutex2var_ps(t, c[q], cc));
                }
            }
        }
        16 * blocks
    }

    /// [`super::Isa::mask_within`].
    #[inline]
    #[target_feature(enable = "avx512f")]
    pub(super) fn mask_within(x: &[f32; 16], y: &[f32; 16], z: &[f32; 16], centre: [f32; 3], bound2: f32) -> u32 {
        // SAFETY: 16-float loads from 16-float arrays.
        let (xv, yv, zv) = unsafe { (_mm512_loadu_ps(x.as_ptr()), _mm512_loadu_ps(y.as_ptr()), _mm512_loadu_ps(z.as_ptr())) };
        let dx = _mm512_sub_ps(xv, _mm512_set1_ps(centre[0]));
        let dy = _mm512_sub_ps(yv, _mm512_set1_ps(centre[1]));
        let dz = _mm512_sub_ps(zv, _mm512_set1_ps(centre[2]));
        let d2 = _mm512_add_ps(_mm512_add_ps(_mm512_mul_ps(dx, dx), _mm512_mul_ps(dy, dy)), _mm512_mul_ps(dz, dz));
        _mm512_cmp_ps_mask::<_CMP_LE_OQ>(d2, _mm512_set1_ps(bound2)) as u32
    }

    /// [`super::Isa::mask_below`].
    #[inline]
    #[target_feature(enable = "avx512f")]
    pub(super) fn mask_below(x: &[f32; 16], y: &[f32; 16], z: &[f32; 16], normal: [f32; 3], offset: f32) -> u32 {
        // SAFETY: 16-float loads from 16-float arrays.
        let (xv, yv, zv) = unsafe { (_mm512_loadu_ps(x.as_ptr()), _mm512_loadu_ps(y.as_ptr()), _mm512_loadu_ps(z.as_ptr())) };
        let xy = _mm512_add_ps(_mm512_mul_ps(_mm512_set1_ps(normal[0]), xv), _mm512_mul_ps(_mm512_set1_ps(normal[1]), yv));
        let h = _mm512_add_ps(xy, _mm512_mul_ps(_mm512_set1_ps(normal[2]), zv));
        _mm512_cmp_ps_mask::<_CMP_LE_OQ>(h, _mm512_set1_ps(offset)) as u32
    }

    /// [`super::Isa::gather3`].
    ///
    /// # Safety
    /// As the trait method's.
    #[inline]
    #[target_feature(enable = "avx512f")]
    pub(super) unsafe fn gather3(flat: &[f32], index: &[u32; 16]) -> [[f32; 16]; 3] {
        let mut out = [[0.0f32; 16]; 3];
        // SAFETY: a 16-lane load from a 16-lane array; the gathers read
        // flat[3·index[l] + c], in bounds by the caller's promise, and the
        // offsets fit i32 (flat.len() ≤ i32::MAX); 16-float stores into 16-float arrays.
        unsafe {
            let i3 = _mm512_mullo_epi32(_mm512_loadu_si512(index.as_ptr().cast()), _mm512_set1_epi32(3));
            for (c, o) in out.iter_mut().enumerate() {
                _mm512_storeu_ps(o.as_mut_ptr(), _mm512_i32gather_ps::<4>(i3, flat.as_ptr().add(c)));
            }
        }
        out
    }

    /// [`super::Isa::mask_nonzero`].
    #[inline]
    #[target_feature(enable = "avx512f")]
    pub(super) fn mask_nonzero(a: &[f32; 16]) -> u32 {
        // SAFETY: a 16-float load from a 16-float array.
        let v = unsafe { _mm512_loadu_ps(a.as_ptr()) };
        _mm512_cmp_ps_mask::<_CMP_NEQ_UQ>(v, _mm512_setzero_ps()) as u32
    }

    /// [`super::Isa::interleave3`].
    #[inline]
    #[target_feature(enable = "avx512f")]
    pub(super) fn interleave3(x: &[f32; 16], y: &[f32; 16], z: &[f32; 16], out: &mut [f32; 48]) {
        // SAFETY: 16-float loads from 16-float arrays; stores at 0, 16, 32 of 48 floats.
        unsafe {
            let (xv, yv, zv) = (_mm512_loadu_ps(x.as_ptr()), _mm512_loadu_ps(y.as_ptr()), _mm512_loadu_ps(z.as_ptr()));
            for k in 0..3 {
                let t = _mm512_permutex2var_ps(xv, index(&XY[k]), yv);
                _mm512_storeu_ps(out.as_mut_ptr().add(16 * k), _mm512_permutex2var_ps(t, index(&Z[k]), zv));
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{Avx512, Isa, Plain};

    /// Calls the generic function `$f` with every instruction set this processor has.
    macro_rules! on_every_isa {
        ($f:ident) => {
            $f(Plain);
            #[cfg(target_arch = "x86_64")]
            if let Some(w) = super::Avx2::detect() {
                $f(w);
            }
            if let Some(w) = Avx512::detect() {
                $f(w);
            }
        };
    }

    fn masks_agree_with_lane_by_lane_comparisons(isa: impl Isa) {
        let name = std::any::type_name_of_val(&isa);
        let mut a = [0.0f32; 16];
        for (l, x) in a.iter_mut().enumerate() {
            *x = l as f32 - 6.0;
        }
        (a[3], a[9], a[12]) = (f32::NAN, -0.0, f32::INFINITY);
        let want = (0..16).fold(0u32, |m, l| m | (((a[l] != 0.0) as u32) << l));
        assert_eq!(isa.mask_nonzero(&a), want, "{name}");
        // Points around a centre, one on the sphere of radius 2 exactly, and NaN lanes.
        let (mut x, mut y, mut z) = ([0.0f32; 16], [0.0f32; 16], [0.0f32; 16]);
        for l in 0..16 {
            (x[l], y[l], z[l]) = (1.0 + 0.3 * l as f32, -2.0 + 0.1 * l as f32, 0.5 * (l % 3) as f32);
        }
        (x[4], y[4], z[4], x[7], z[11]) = (3.0, 0.0, 0.0, f32::NAN, f32::INFINITY);
        for bound2 in [0.0, 4.0, 5.3, 30.0, f32::NAN] {
            let want = (0..16).fold(0u32, |m, l| {
                let d2 = (x[l] - 1.0).powi(2) + y[l].powi(2) + z[l].powi(2);
                m | (((d2 <= bound2) as u32) << l)
            });
            let got = isa.mask_within(&x, &y, &z, [1.0, 0.0, 0.0], bound2);
            assert_eq!(got, want, "{name}, bound² {bound2}: {got:016b} against {want:016b}");
        }
        assert_ne!(isa.mask_within(&x, &y, &z, [1.0, 0.0, 0.0], 4.0) & (1 << 4), 0, "{name}: a point exactly on the bound is within");
        // The same points against tilted planes; lane 4, (3, 0, 0), lies on n·p = 1.5 for n = (0.5, 0, 0.8).
        for (normal, offset) in [([0.0, 1.0, 0.0], -1.0), ([0.5, 0.0, 0.8], 1.5), ([0.6, -0.8, 0.0], 0.3), ([0.0, 0.0, 1.0], f32::NAN)] {
            let want = (0..16).fold(0u32, |m, l| m | ((((normal[0] * x[l] + normal[1] * y[l]) + normal[2] * z[l] <= offset) as u32) << l));
            let got = isa.mask_below(&x, &y, &z, normal, offset);
            assert_eq!(got, want, "{name}, plane {normal:?} = {offset}: {got:016b} against {want:016b}");
        }
        assert_ne!(isa.mask_below(&x, &y, &z, [0.5, 0.0, 0.8], 1.5) & (1 << 4), 0, "{name}: a point exactly on the plane is below");
        assert_eq!(isa.mask_below(&x, &y, &z, [1.0, 0.0, 0.0], 100.0) & (1 << 7), 0, "{name}: NaN is never below");
    }

    #[test]
    fn masks_agree_with_the_lane_by_lane_comparisons() {
        on_every_isa!(masks_agree_with_lane_by_lane_comparisons);
    }

    fn gathers_read_the_indexed_points(isa: impl Isa) {
        let flat: Vec<f32> = (0..3 * 1000).map(|i| i as f32 * 0.25 - 11.0).collect();
        for seed in [1u32, 7, 999] {
            let index: [u32; 16] = std::array::from_fn(|l| (seed.wrapping_mul(2654435761).wrapping_add(l as u32 * 40503)) % 1000);
            // SAFETY: every index is below 1000, flat holds 1000 points.
            let got = unsafe { isa.gather3(&flat, &index) };
            for l in 0..16 {
                for c in 0..3 {
                    assert_eq!(got[c][l].to_bits(), flat[3 * index[l] as usize + c].to_bits(), "{}: lane {l}, component {c}", std::any::type_name_of_val(&isa));
                }
            }
        }
    }

    #[test]
    fn every_copy_of_the_gather_reads_the_indexed_points() {
        on_every_isa!(gathers_read_the_indexed_points);
    }

    fn interleave_round_trip(isa: impl Isa) {
        for n in [0usize, 5, 16, 37, 64] {
            let src: Vec<f32> = (0..3 * n).map(|i| i as f32 * 1.5 - 7.0).collect();
            let (mut x, mut y, mut z) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
            isa.deinterleave3(&src, &mut x, &mut y, &mut z);
            for i in 0..n {
                assert_eq!((x[i], y[i], z[i]), (src[3 * i], src[3 * i + 1], src[3 * i + 2]), "{}: n {n}, vertex {i}", std::any::type_name_of_val(&isa));
            }
            for b in 0..n / 16 {
                let mut out = [0.0f32; 48];
                let r = 16 * b..16 * b + 16;
                isa.interleave3(x[r.clone()].try_into().unwrap(), y[r.clone()].try_into().unwrap(), z[r].try_into().unwrap(), &mut out);
                assert_eq!(&out[..], &src[48 * b..48 * b + 48], "n {n}, block {b}");
            }
        }
    }

    #[test]
    fn interleave_and_deinterleave_are_inverse_and_exact() {
        on_every_isa!(interleave_round_trip);
    }

    /// The kernels' three copies (AVX-512, AVX2 with FMA, plain with `fmaf`
    /// calls) give the same bits end to end: a grid cloth (the stencil, the
    /// block sphere response, the stretch checks) and the same cloth as a
    /// mesh (the per-vertex gather), draped over a sphere with friction.
    #[test]
    fn every_copy_of_the_kernels_gives_the_same_bits() {
        use crate::collide::{Collider, Pose, Response, Shape};
        use crate::{ClothSpec, GridSpec, ModelBuilder, PinSelector, PinSpec, Solver, SolverSettings, State};
        use glam::Vec3;
        struct Reset;
        impl Drop for Reset {
            fn drop(&mut self) {
                super::FORCE.store(0, std::sync::atomic::Ordering::Relaxed);
            }
        }
        let _reset = Reset;
        let n = 37u32; // 37 columns: two whole blocks and a part-filled one.
        let grid = GridSpec::new(1.0, 1.0, n, n);
        let as_mesh = {
            let m = ModelBuilder::new().cloth(ClothSpec::grid(grid)).build().unwrap();
            ClothSpec::mesh(m.rest_positions.clone(), m.triangles.clone())
        };
        let run = |cloth: ClothSpec| {
            let ball = Collider::fixed("ball", Shape::Sphere { radius: 0.3 }, Pose::at(Vec3::new(0.0, -0.4, 0.2)), Response::Friction(0.3), "c").unwrap();
            let model = ModelBuilder::new().cloth(cloth).collider(ball).build().unwrap();
            let mut state = State::new(&model);
            let mut solver = Solver::new(&model, SolverSettings::default());
            let mut contacts = 0;
            for _ in 0..1200 {
                contacts += solver.step(&model, &mut state, &crate::Control::NONE, 1.0 / 4000.0).unwrap().contacts.contacts;
            }
            assert!(contacts > 0, "the cloth never reached the sphere");
            state.positions.iter().chain(&state.velocities).flat_map(|v| v.to_array().map(f32::to_bits)).collect::<Vec<_>>()
        };
        let grid_pinned = ClothSpec::grid(grid).with_pins(vec![PinSpec::fixed(PinSelector::GridCoords(vec![[0, 0], [n - 1, 0]]))]);
        let mesh_pinned = as_mesh.with_pins(vec![PinSpec::fixed(PinSelector::Vertices(vec![0, n - 1]))]);
        let mut bits = Vec::new();
        for narrowest in [2u8, 1, 0] {
            super::FORCE.store(narrowest, std::sync::atomic::Ordering::Relaxed);
            bits.push((narrowest, run(grid_pinned.clone()), run(mesh_pinned.clone())));
        }
        let (_, grid0, mesh0) = &bits[2];
        for (narrowest, g, m) in &bits[..2] {
            assert!(g == grid0, "grid cloth: copy {narrowest} differs from the widest");
            assert!(m == mesh0, "mesh cloth: copy {narrowest} differs from the widest");
        }
    }
}
