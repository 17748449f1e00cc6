//! Springs as structure of arrays.

use crate::topology::SpringKind;
use glam::Vec3;

/// Every spring once. All arrays have the same length.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Springs {
    pub a: Vec<u32>,
    pub b: Vec<u32>,
    /// Rest length [m].
    pub rest: Vec<f32>,
    /// Stiffness k [N/m].
    pub stiffness: Vec<f32>,
    /// Dashpot coefficient c [N·s/m].
    pub damping: Vec<f32>,
    pub kind: Vec<SpringKind>,
}

impl Springs {
    pub fn len(&self) -> usize {
        self.a.len()
    }
    pub fn is_empty(&self) -> bool {
        self.a.is_empty()
    }
    pub fn count(&self, kind: SpringKind) -> usize {
        self.kind.iter().filter(|&&k| k == kind).count()
    }
    pub fn mean_rest_length(&self, kind: SpringKind) -> f32 {
        let (mut sum, mut n) = (0.0f64, 0usize);
        for (r, k) in self.rest.iter().zip(&self.kind) {
            if *k == kind {
                sum += *r as f64;
                n += 1;
            }
        }
        if n == 0 { 0.0 } else { (sum / n as f64) as f32 }
    }
    pub(crate) fn push(&mut self, a: u32, b: u32, rest: f32, k: f32, c: f32, kind: SpringKind) {
        self.a.push(a);
        self.b.push(b);
        self.rest.push(rest);
        self.stiffness.push(k);
        self.damping.push(c);
        self.kind.push(kind);
    }
    /// Largest ratio current length / rest length, and the spring where it occurs.
    pub fn max_stretch(&self, positions: &[Vec3]) -> (f32, usize) {
        let mut best = (0.0f32, 0usize);
        for s in 0..self.len() {
            let l = (positions[self.a[s] as usize] - positions[self.b[s] as usize]).length();
            let r = l / self.rest[s];
            // `!(r <= best)` also catches NaN.
            if !(r <= best.0) {
                best = (r, s);
                if r.is_nan() {
                    break;
                }
            }
        }
        best
    }
}
