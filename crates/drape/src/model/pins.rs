//! Pin groups: vertices held fixed or moved along keyframes.

use super::spec::{Keyframe, PinMotion};
use glam::{Quat, Vec3};

/// A validated pin group.
#[derive(Debug, Clone, PartialEq)]
pub struct PinGroup {
    /// Global vertex indices, sorted, without duplicates.
    pub vertices: Vec<u32>,
    /// Centre of rotation at rest [m].
    pub pivot: Vec3,
    pub motion: PinMotion,
}

impl PinGroup {
    /// Translation and rotation of the group at time `t` [s].
    pub fn pose(&self, t: f64) -> (Vec3, Quat) {
        match &self.motion {
            PinMotion::Fixed => (Vec3::ZERO, Quat::IDENTITY),
            PinMotion::Keyframes { keyframes, .. } => interpolate(keyframes, t),
        }
    }

    /// Where a vertex with rest position `rest` is at time `t`.
    #[inline]
    pub fn target(&self, rest: Vec3, pose: (Vec3, Quat)) -> Vec3 {
        self.pivot + pose.0 + pose.1 * (rest - self.pivot)
    }

    pub fn place(&self, rest: &[Vec3], t: f64, positions: &mut [Vec3]) {
        let pose = self.pose(t);
        for &v in &self.vertices {
            positions[v as usize] = self.target(rest[v as usize], pose);
        }
    }
}

/// Linear interpolation of translation, spherical of rotation; constant outside the keyframes.
fn interpolate(keys: &[Keyframe], t: f64) -> (Vec3, Quat) {
    let Some(first) = keys.first() else { return (Vec3::ZERO, Quat::IDENTITY) };
    if t <= first.time as f64 {
        return (first.translation, first.rotation);
    }
    for w in keys.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        if t <= b.time as f64 {
            let s = ((t - a.time as f64) / (b.time as f64 - a.time as f64)) as f32;
            return (a.translation.lerp(b.translation, s), a.rotation.slerp(b.rotation, s));
        }
    }
    let last = keys[keys.len() - 1];
    (last.translation, last.rotation)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn group(keys: Vec<Keyframe>) -> PinGroup {
        PinGroup { vertices: vec![0], pivot: Vec3::ZERO, motion: PinMotion::Keyframes { keyframes: keys, pivot: None } }
    }

    #[test]
    fn keyframes_interpolate_linearly_and_hold_at_ends() {
        let g = group(vec![
            Keyframe { time: 1.0, translation: Vec3::ZERO, rotation: Quat::IDENTITY },
            Keyframe { time: 3.0, translation: Vec3::new(2.0, 0.0, 0.0), rotation: Quat::from_rotation_y(1.0) },
        ]);
        let r = Vec3::new(0.0, 0.0, 1.0);
        assert_eq!(g.target(r, g.pose(0.0)), r);
        let mid = g.target(r, g.pose(2.0));
        let expect = Vec3::new(1.0, 0.0, 0.0) + Quat::from_rotation_y(0.5) * r;
        assert!((mid - expect).length() < 1e-6, "{mid} vs {expect}");
        let end = g.target(r, g.pose(10.0));
        assert!((end - (Vec3::new(2.0, 0.0, 0.0) + Quat::from_rotation_y(1.0) * r)).length() < 1e-6);
    }
}
