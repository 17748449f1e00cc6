//! A collider's poses at the two ends of one step, and the maps between them.

use super::collider::Collider;
use super::pose::Pose;
use glam::{Quat, Vec3};

/// Precomputed once per collider per step.
#[derive(Debug, Clone, Copy)]
pub(super) struct Frame {
    rot0: Quat,
    inv_rot0: Quat,
    pos0: Vec3,
    rot1: Quat,
    inv_rot1: Quat,
    pos1: Vec3,
    /// The pose differs between the two ends of the step.
    moving: bool,
    /// The end-of-step rotation is the identity (most static colliders), so
    /// the world↔local maps are plain translations.
    unrotated: bool,
    /// 1 / step length [1/s].
    inv_dt: f32,
}

impl Default for Frame {
    fn default() -> Self {
        Frame {
            rot0: Quat::IDENTITY,
            inv_rot0: Quat::IDENTITY,
            pos0: Vec3::ZERO,
            rot1: Quat::IDENTITY,
            inv_rot1: Quat::IDENTITY,
            pos1: Vec3::ZERO,
            moving: false,
            unrotated: true,
            inv_dt: 0.0,
        }
    }
}

impl Frame {
    pub fn new(c: &Collider, t0: f64, t1: f64) -> Frame {
        Frame::from_poses(c.pose_at(t0), c.pose_at(t1), t0, t1)
    }

    /// A collider at pose `a` at time `t0` and `b` at `t1` [s].
    pub fn from_poses(a: Pose, b: Pose, t0: f64, t1: f64) -> Frame {
        Frame {
            rot0: a.rotation,
            inv_rot0: a.rotation.inverse(),
            pos0: a.translation,
            rot1: b.rotation,
            inv_rot1: b.rotation.inverse(),
            pos1: b.translation,
            moving: a != b,
            unrotated: b.rotation == Quat::IDENTITY,
            inv_dt: if t1 > t0 { (1.0 / (t1 - t0)) as f32 } else { 0.0 },
        }
    }

    /// The collider's position when it neither moves over the step nor is
    /// rotated: then `local` and `world` are exactly −/+ this translation.
    pub fn fixed_translation(&self) -> Option<Vec3> {
        (self.unrotated && !self.moving).then_some(self.pos1)
    }

    /// The poses at the start and the end of the step.
    pub fn poses(&self) -> (Pose, Pose) {
        (Pose::new(self.pos0, self.rot0), Pose::new(self.pos1, self.rot1))
    }

    /// World point → collider frame at the end of the step.
    #[inline]
    pub fn local(&self, x: Vec3) -> Vec3 {
        if self.unrotated { x - self.pos1 } else { self.inv_rot1 * (x - self.pos1) }
    }

    /// Collider frame at the end of the step → world.
    #[inline]
    pub fn world(&self, p: Vec3) -> Vec3 {
        if self.unrotated { self.pos1 + p } else { self.pos1 + self.rot1 * p }
    }

    /// A collider-frame direction in the world at the end of the step.
    #[inline]
    pub fn rotate(&self, n: Vec3) -> Vec3 {
        if self.unrotated { n } else { self.rot1 * n }
    }

    /// Where a point at `s` at the start of the step is at its end if it
    /// moves with the collider. Exactly `s` for a collider that did not move.
    #[inline]
    pub fn carry(&self, s: Vec3) -> Vec3 {
        if self.moving { self.pos1 + self.rot1 * (self.inv_rot0 * (s - self.pos0)) } else { s }
    }

    /// Mean velocity over the step of the collider's material point that is at
    /// `x` at the end of the step [m/s]; exactly zero for a collider that did not move.
    #[inline]
    pub fn surface_velocity(&self, x: Vec3) -> Vec3 {
        if self.moving {
            let back = self.pos0 + self.rot0 * (self.inv_rot1 * (x - self.pos1));
            (x - back) * self.inv_dt
        } else {
            Vec3::ZERO
        }
    }
}
