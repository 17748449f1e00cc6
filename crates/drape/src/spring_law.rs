//! The force of one spring with its dashpot, shared by the per-vertex gather
//! and the vectorised stencil so both give the same bits.
//!
//! F = (k·(l − l₀) + c·(v_j − v_i)·n)·n with n = d/l, d = x_j − x_i. The
//! reciprocal length comes from [`inv_sqrt`], which uses only IEEE
//! multiplications, subtractions and integer bit operations: no square root
//! and no division, the two slowest vector instructions (on AVX-512 they
//! cost more than the rest of the spring together). Its sums of products are
//! fused multiply–adds (`f32::mul_add`: one rounding, the IEEE operation),
//! fewer vector operations in the spring loops. Being one IEEE operation, `mul_add` gives
//! the same bits at every vector width and on every processor: one
//! instruction in the kernels' AVX-512 and AVX2 copies (`crate::simd`), a
//! call of the runtime's correctly rounded `fmaf` in code compiled without
//! FMA (the kernels' plain copy, for processors without AVX2 and FMA, where
//! the spring loop is then several times slower; and one-off code such as
//! the rest lengths at build time).

/// 1/√x for x > 0, and 0 for x ≤ 0 (a spring of zero length has no direction).
/// A guess from the exponent bits, then two Newton-like steps
/// y ← y·(a − b·x·y²), the bracket one fused multiply–add, whose constants
/// (and the guess's) minimise the largest relative error, found by
/// `bench/inv_sqrt_constants.py` over every float in [1, 4): 4.57e-7
/// over the whole normal range (four units in the
/// last place; f32's own 1/√x rounds to 9e-8), checked in the tests; two
/// operations per spring fewer than three plain Newton steps. Rest
/// lengths are measured with the same function, so this error never shows
/// as a force at the rest shape; elsewhere it is far below what f32
/// positions resolve.
#[inline(always)]
pub fn inv_sqrt(x: f32) -> f32 {
    let y = f32::from_bits(0x5f1f_fff0u32.wrapping_sub(x.to_bits() >> 1));
    let y = y * (-(0.70395285 * x) * y).mul_add(y, 1.6819146);
    let y = y * (-(0.50000936 * x) * y).mul_add(y, 1.5000097);
    if x > 0.0 { y } else { 0.0 }
}

/// |d|², as [`force`] computes it.
#[inline(always)]
pub fn length_squared(d: [f32; 3]) -> f32 {
    d[2].mul_add(d[2], d[1].mul_add(d[1], d[0] * d[0]))
}

/// A spring of squared length `l2` [m²] and rest length `rest` [m] is longer
/// than √`limit2` times its rest length, or its length is not finite (NaN
/// compares false, so `!(a <= b)`): the blow-up guard's stretch test, the
/// same wherever it is made. A rest length of 0 is no spring (a missing one
/// in the stencil's layouts; the builder rejects real ones under 1e-9 m),
/// never too long.
#[inline(always)]
#[allow(clippy::neg_cmp_op_on_partial_ord)] // `!(a <= b)` is also true for NaN, on purpose
pub fn too_long(l2: f32, rest: f32, limit2: f32) -> bool {
    !(l2 <= limit2 * rest * rest) & (rest != 0.0)
}

/// |d| as [`force`] computes it, bit for bit. Rest lengths are measured
/// with it too, so a spring at its rest shape pulls with exactly zero force.
#[inline(always)]
pub fn length(d: [f32; 3]) -> f32 {
    let l2 = length_squared(d);
    l2 * inv_sqrt(l2)
}

/// The force on end i of a spring [N] from the end-to-end vector `d` [m], the
/// velocity difference `dv` = v_j − v_i [m/s], rest length [m], stiffness
/// [N/m] and damping [N·s/m]. Also returns the squared length [m²].
#[inline(always)]
pub fn force(d: [f32; 3], dv: [f32; 3], rest: f32, k: f32, c: f32) -> ([f32; 3], f32) {
    let l2 = length_squared(d);
    let inv = inv_sqrt(l2);
    let len = l2 * inv;
    let n = [d[0] * inv, d[1] * inv, d[2] * inv];
    let rel = dv[2].mul_add(n[2], dv[1].mul_add(n[1], dv[0] * n[0]));
    let mag = k.mul_add(len - rest, c * rel);
    ([mag * n[0], mag * n[1], mag * n[2]], l2)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inv_sqrt_is_accurate_to_half_a_millionth_over_the_normal_range() {
        let mut x = f32::MIN_POSITIVE;
        let mut worst = 0.0f64;
        while x < 1e30 {
            let exact = 1.0 / (x as f64).sqrt();
            worst = worst.max((inv_sqrt(x) as f64 - exact).abs() / exact);
            x = f32::from_bits(x.to_bits() + 4099);
        }
        assert!(worst < 4.6e-7, "worst relative error {worst:e}");
        assert_eq!(inv_sqrt(0.0), 0.0);
        assert_eq!(inv_sqrt(-1.0), 0.0);
    }

    #[test]
    fn inv_sqrt_largest_error_over_every_float_of_two_octaves_is_as_documented() {
        // The guess and the steps scale exactly by powers of 4, so [1, 4) holds every case of the normal range.
        let (mut worst, mut at) = (0.0f64, 0.0f32);
        for bits in 1.0f32.to_bits()..4.0f32.to_bits() {
            let x = f32::from_bits(bits);
            let e = (inv_sqrt(x) as f64 * (x as f64).sqrt() - 1.0).abs();
            if e > worst {
                (worst, at) = (e, x);
            }
        }
        assert!(worst < 4.6e-7 && worst > 4.5e-7, "worst relative error {worst:e} at {at}: not what the constants were chosen for");
    }

    /// The claim that lets the law use `mul_add`: the FMA instruction (the
    /// kernels' AVX-512 and AVX2 copies) and the library `fmaf` a plain build
    /// calls give the same bits.
    #[test]
    #[cfg(target_arch = "x86_64")]
    fn force_has_the_same_bits_with_and_without_fma_instructions() {
        #[target_feature(enable = "fma")]
        fn fused(d: [f32; 3], dv: [f32; 3], p: [f32; 3]) -> ([f32; 3], f32) {
            force(d, dv, p[0], p[1], p[2])
        }
        if !std::arch::is_x86_feature_detected!("fma") {
            return;
        }
        // Built for a processor with FMA (`-C target-cpu=native`), `force`
        // is the instruction in both calls and the comparison proves nothing.
        if cfg!(target_feature = "fma") {
            eprintln!("built with target-feature fma: nothing to compare fma with");
            return;
        }
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut next = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 40) as f32 / (1u64 << 24) as f32 * 2.0 - 1.0
        };
        let mut fused_count = 0;
        for _ in 0..100_000 {
            let d = [next() * 0.05, next() * 0.05, next() * 0.05];
            let dv = [next(), next(), next()];
            let p = [0.04 * (1.0 + 0.1 * next()), 500.0, 0.02];
            let plain = force(d, dv, p[0], p[1], p[2]);
            // SAFETY: the processor has FMA, checked above.
            let with = unsafe { fused(d, dv, p) };
            assert_eq!(plain.0.map(f32::to_bits), with.0.map(f32::to_bits), "{d:?} {dv:?}");
            assert_eq!(plain.1.to_bits(), with.1.to_bits());
            // Not a tautology: a separate multiply and add would differ.
            fused_count += (d[2].mul_add(d[2], d[1] * d[1]) != d[2] * d[2] + d[1] * d[1]) as u32;
        }
        assert!(fused_count > 1000, "inputs where fusing changes the result: {fused_count}");
    }

    #[test]
    fn force_of_a_stretched_spring_pulls_its_ends_together() {
        let (f, l2) = force([0.0, 2.0, 0.0], [0.0; 3], 1.0, 10.0, 0.0);
        assert!((l2 - 4.0).abs() < 1e-6);
        assert!((f[1] - 10.0).abs() < 1e-5 && f[0] == 0.0 && f[2] == 0.0, "{f:?}");
        let (f, _) = force([0.0; 3], [1.0; 3], 1.0, 10.0, 1.0);
        assert_eq!(f, [0.0; 3], "a zero-length spring has no direction");
    }
}
