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

/// a · b = x + y exactly, with x = fl(a · b) (the fused multiply-add is exact).
#[inline]
pub fn two_product(a: f64, b: f64) -> (f64, f64) {
    let x = a * b;
    (x, a.mul_add(b, -x))
}

/// An exact value as a growing expansion.
#[derive(Debug, Clone, Default)]
pub struct Expansion {
    terms: Vec<f64>,
}

impl Expansion {
    /// Adds `b` exactly (Shewchuk's Grow-Expansion with zero elimination).
    pub fn add(&mut self, b: f64) {
        let mut q = b;
        let mut out = 0;
        for k in 0..self.terms.len() {
            let (sum, err) = two_sum(q, self.terms[k]);
            q = sum;
            if err != 0.0 {
                self.terms[out] = err;
                out += 1;
            }
        }
        self.terms.truncate(out);
        if q != 0.0 {
            self.terms.push(q);
        }
    }

    /// Adds the exact product of the factors (each an exact sum of its terms).
    pub fn add_product(&mut self, factors: &[&[f64]], sign: f64) {
        fn rec(acc: &mut Expansion, rest: &[&[f64]], prod: &[f64]) {
            let Some((first, rest)) = rest.split_first() else {
                for &p in prod {
                    acc.add(p);
                }
                return;
            };
            for &f in first.iter() {
                // Each partial product is kept exact as a short expansion.
                let mut next = Expansion::default();
                for &p in prod {
                    let (x, y) = two_product(p, f);
                    next.add(y);
                    next.add(x);
                }
                rec(acc, rest, &next.terms);
            }
        }
        rec(self, factors, &[sign]);
    }

    /// Sign of the exact value: −1, 0 or 1 (the largest term decides).
    pub fn sign(&self) -> i8 {
        match self.terms.last() {
            Some(&t) if t > 0.0 => 1,
            Some(&t) if t < 0.0 => -1,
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
