//! Exact sums of products of doubles as floating-point expansions
//! (Shewchuk, "Adaptive Precision Floating-Point Arithmetic and Fast Robust
//! Geometric Predicates", 1997): a value is kept as a list of non-overlapping
//! doubles of increasing magnitude whose exact sum it is. Only what the
//! orientation predicates need: exact two-term sums and products, and growing
//! an expansion by one double. No step can overflow or underflow for
//! coordinates that came from f32.

/// a + b = x + y exactly, with x = fl(a + b).
#[inline]
pub fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let x = a + b;
    let bv = x - a;
    let av = x - bv;
    (x, (a - av) + (b - bv))
}

/// Splits a into hi + lo, each with at most 26 significant bits (Dekker).
#[inline]
fn split(a: f64) -> (f64, f64) {
    let c = 134_217_729.0 * a; // 2^27 + 1
    let hi = c - (c - a);
    (hi, a - hi)
}

/// a · b = x + y exactly, with x = fl(a · b) (Dekker's product: no fused
/// multiply-add needed, which without the CPU feature is a slow library call).
#[inline]
pub fn two_product(a: f64, b: f64) -> (f64, f64) {
    let x = a * b;
    let ((ah, al), (bh, bl)) = (split(a), split(b));
    let err = x - ah * bh - al * bh - ah * bl;
    (x, al * bl - err)
}

/// Most terms an [`Expansion`] holds. Growing by one double adds at most one
/// term, and the exact orient3d adds 6 permutations × 8 term products × 8
/// terms = 384 doubles, so 512 is never reached.
const CAPACITY: usize = 512;

/// An exact value as a growing expansion, on the stack (no allocation).
#[derive(Debug, Clone)]
pub struct Expansion {
    terms: [f64; CAPACITY],
    len: usize,
}

impl Default for Expansion {
    fn default() -> Self {
        Expansion { terms: [0.0; CAPACITY], len: 0 }
    }
}

impl Expansion {
    /// Adds `b` exactly (Shewchuk's Grow-Expansion with zero elimination).
    pub fn add(&mut self, b: f64) {
        let mut q = b;
        let mut out = 0;
        for k in 0..self.len {
            let (sum, err) = two_sum(q, self.terms[k]);
            q = sum;
            if err != 0.0 {
                self.terms[out] = err;
                out += 1;
            }
        }
        self.len = out;
        if q != 0.0 {
            // In bounds: see CAPACITY.
            self.terms[self.len] = q;
            self.len += 1;
        }
    }

    /// Adds `sign` × the exact product of up to three factors, each an exact
    /// sum of at most two terms.
    pub fn add_product(&mut self, factors: &[&[f64]], sign: f64) {
        debug_assert!(factors.len() <= 3 && factors.iter().all(|f| f.len() <= 2));
        self.add_product_rec(factors, &[sign]);
    }

    fn add_product_rec(&mut self, rest: &[&[f64]], prod: &[f64]) {
        let Some((first, rest)) = rest.split_first() else {
            for &p in prod {
                self.add(p);
            }
            return;
        };
        for &f in first.iter() {
            // prod · f exactly, as at most 2·|prod| ≤ 8 terms (depth ≤ 3).
            let mut next = [0.0f64; 8];
            let mut len = 0;
            for &p in prod {
                let (x, y) = two_product(p, f);
                for t in [y, x] {
                    if t != 0.0 {
                        next[len] = t;
                        len += 1;
                    }
                }
            }
            self.add_product_rec(rest, &next[..len]);
        }
    }

    /// Sign of the exact value: −1, 0 or 1 (the largest term decides).
    pub fn sign(&self) -> i8 {
        match self.len.checked_sub(1).map(|k| self.terms[k]) {
            Some(t) if t > 0.0 => 1,
            Some(t) if t < 0.0 => -1,
            _ => 0,
        }
    }
}

/// x − y exactly, as one or two terms.
#[inline]
pub fn difference(x: f64, y: f64) -> ([f64; 2], usize) {
    let (s, e) = two_sum(x, -y);
    if e == 0.0 { ([s, 0.0], 1) } else { ([e, s], 2) }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cancellation_that_floats_lose_is_kept() {
        let mut e = Expansion::default();
        e.add(1e30);
        e.add(1.0);
        e.add(-1e30);
        assert_eq!(e.sign(), 1);
        e.add(-1.0);
        assert_eq!(e.sign(), 0);
    }

    #[test]
    fn products_are_exact() {
        // (1 + 2^-40)² − 1 − 2^-39 = 2^-80 > 0, invisible to doubles.
        let a = 1.0 + 2f64.powi(-40);
        let mut e = Expansion::default();
        e.add_product(&[&[a], &[a]], 1.0);
        e.add(-1.0);
        e.add(-(2f64.powi(-39)));
        assert_eq!(e.sign(), 1);
        e.add(-(2f64.powi(-80)));
        assert_eq!(e.sign(), 0);
    }
}
