//! Where a collider is: a rigid [`Pose`], and how it changes with time ([`ColliderMotion`]).

use super::invalid;
use crate::error::ModelError;
use glam::{DVec3, Quat, Vec3};

/// A rigid placement: a point `p` of the collider's own frame is at
/// `translation + rotation * p` in the world.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    /// Position of the collider's origin (its centre) in the world [m]. Default zero.
    pub translation: Vec3,
    /// Orientation (unit quaternion; the constructor of [`super::Collider`]
    /// normalises it). Default identity.
    pub rotation: Quat,
}

impl Default for Pose {
    fn default() -> Self {
        Pose::IDENTITY
    }
}

impl Pose {
    pub const IDENTITY: Pose = Pose { translation: Vec3::ZERO, rotation: Quat::IDENTITY };

    pub fn new(translation: Vec3, rotation: Quat) -> Pose {
        Pose { translation, rotation }
    }
    /// A pose with no rotation.
    pub fn at(translation: Vec3) -> Pose {
        Pose { translation, rotation: Quat::IDENTITY }
    }
    /// World position of a point given in the collider's frame.
    #[inline]
    pub fn transform_point(&self, local: Vec3) -> Vec3 {
        self.translation + self.rotation * local
    }
    /// The collider-frame coordinates of a world point.
    #[inline]
    pub fn inverse_transform_point(&self, world: Vec3) -> Vec3 {
        self.rotation.inverse() * (world - self.translation)
    }

    fn validated(self, field: &str) -> Result<Pose, ModelError> {
        if !self.translation.is_finite() {
            return Err(invalid(format!("{field}.translation"), format!("expected a finite position in metres, got {}", self.translation)));
        }
        let q = self.rotation;
        if !q.is_finite() || q.length() < 1e-6 {
            return Err(invalid(format!("{field}.rotation"), format!("expected a finite non-zero rotation quaternion, got {q}")));
        }
        Ok(Pose { rotation: q.normalize(), ..self })
    }
}

/// One keyframe of a [`ColliderMotion::Keyframes`] motion.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoseKeyframe {
    /// Simulated time [s] (finite, non-negative; keyframes strictly increasing).
    pub time: f32,
    /// Where the collider is at that time.
    pub pose: Pose,
}

/// How a collider moves. Times are simulated time [s] (the [`crate::State`]'s `time`).
#[derive(Debug, Clone, PartialEq)]
pub enum ColliderMotion {
    /// It stays where it is. The default (at the identity pose).
    Static(Pose),
    /// Constant velocity from `start` at t = 0: the origin moves at `linear`
    /// and the body turns at `angular` about its origin.
    Velocity {
        /// Pose at t = 0.
        start: Pose,
        /// Velocity of the collider's origin [m/s].
        linear: Vec3,
        /// Angular velocity [rad/s], a world-frame axis times the rate, about
        /// the collider's origin (its `translation`).
        angular: Vec3,
    },
    /// Piecewise-linear translation and slerped rotation between keyframes,
    /// held at the first before it and at the last after it.
    Keyframes(Vec<PoseKeyframe>),
}

impl Default for ColliderMotion {
    fn default() -> Self {
        ColliderMotion::Static(Pose::IDENTITY)
    }
}

impl ColliderMotion {
    /// The pose at simulated time `t` [s].
    pub fn pose_at(&self, t: f64) -> Pose {
        match self {
            ColliderMotion::Static(p) => *p,
            ColliderMotion::Velocity { start, linear, angular } => {
                // In f64, so that a long run does not drift.
                let translation = (start.translation.as_dvec3() + linear.as_dvec3() * t).as_vec3();
                let w = angular.as_dvec3();
                let rate = w.length();
                let rotation = if rate > 0.0 {
                    let angle = (rate * t).rem_euclid(std::f64::consts::TAU);
                    let axis: DVec3 = w / rate;
                    (Quat::from_axis_angle(axis.as_vec3(), angle as f32) * start.rotation).normalize()
                } else {
                    start.rotation
                };
                Pose { translation, rotation }
            }
            ColliderMotion::Keyframes(keys) => interpolate(keys, t),
        }
    }

    /// True when the pose never changes.
    pub fn is_static(&self) -> bool {
        match self {
            ColliderMotion::Static(_) => true,
            ColliderMotion::Velocity { linear, angular, .. } => *linear == Vec3::ZERO && *angular == Vec3::ZERO,
            ColliderMotion::Keyframes(keys) => keys.windows(2).all(|w| w[0].pose == w[1].pose),
        }
    }

    pub(crate) fn validated(self, field: &str) -> Result<ColliderMotion, ModelError> {
        Ok(match self {
            ColliderMotion::Static(p) => ColliderMotion::Static(p.validated(&format!("{field}.pose"))?),
            ColliderMotion::Velocity { start, linear, angular } => {
                let start = start.validated(&format!("{field}.pose"))?;
                if !linear.is_finite() {
                    return Err(invalid(format!("{field}.velocity"), format!("expected a finite velocity in m/s, got {linear}")));
                }
                if !angular.is_finite() {
                    return Err(invalid(format!("{field}.angular_velocity"), format!("expected a finite angular velocity in rad/s, got {angular}")));
                }
                ColliderMotion::Velocity { start, linear, angular }
            }
            ColliderMotion::Keyframes(keys) => {
                if keys.is_empty() {
                    return Err(invalid(format!("{field}.keyframes"), "a keyframed collider needs at least one keyframe"));
                }
                let mut out: Vec<PoseKeyframe> = Vec::with_capacity(keys.len());
                for (k, key) in keys.into_iter().enumerate() {
                    let fk = format!("{field}.keyframes[{k}]");
                    if !(key.time.is_finite() && key.time >= 0.0) {
                        return Err(invalid(format!("{fk}.time"), format!("expected a non-negative time in seconds, got {}", key.time)));
                    }
                    if let Some(prev) = out.last().filter(|p| key.time <= p.time) {
                        return Err(invalid(format!("{fk}.time"), format!("expected a time later than the previous keyframe's {} s, got {}", prev.time, key.time)));
                    }
                    out.push(PoseKeyframe { time: key.time, pose: key.pose.validated(&fk)? });
                }
                ColliderMotion::Keyframes(out)
            }
        })
    }
}

fn interpolate(keys: &[PoseKeyframe], t: f64) -> Pose {
    let Some(first) = keys.first() else { return Pose::IDENTITY };
    if t <= first.time as f64 {
        return first.pose;
    }
    // Keyframes are few; a binary search keeps long lists cheap anyway.
    let i = keys.partition_point(|k| (k.time as f64) < t);
    if i >= keys.len() {
        return keys[keys.len() - 1].pose;
    }
    let (a, b) = (&keys[i - 1], &keys[i]);
    let s = ((t - a.time as f64) / (b.time as f64 - a.time as f64)) as f32;
    Pose {
        translation: a.pose.translation.lerp(b.pose.translation, s),
        rotation: a.pose.rotation.slerp(b.pose.rotation, s),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn velocity_motion_turns_about_the_origin_and_translates() {
        let m = ColliderMotion::Velocity {
            start: Pose::at(Vec3::new(1.0, 0.0, 0.0)),
            linear: Vec3::new(0.0, 2.0, 0.0),
            angular: Vec3::new(0.0, 0.5, 0.0),
        };
        let p = m.pose_at(2.0);
        assert!((p.translation - Vec3::new(1.0, 4.0, 0.0)).length() < 1e-6);
        let turned = p.rotation * Vec3::X;
        let expect = Quat::from_rotation_y(1.0) * Vec3::X;
        assert!((turned - expect).length() < 1e-6, "{turned} vs {expect}");
    }

    #[test]
    fn keyframes_interpolate_and_hold() {
        let k = |time, x: f32, a: f32| PoseKeyframe { time, pose: Pose::new(Vec3::new(x, 0.0, 0.0), Quat::from_rotation_z(a)) };
        let m = ColliderMotion::Keyframes(vec![k(1.0, 0.0, 0.0), k(2.0, 2.0, 1.0), k(4.0, 0.0, 1.0)]);
        assert_eq!(m.pose_at(0.0), m.pose_at(1.0));
        let mid = m.pose_at(1.5);
        assert!((mid.translation.x - 1.0).abs() < 1e-6);
        assert!(mid.rotation.angle_between(Quat::from_rotation_z(0.5)) < 1e-5);
        assert!((m.pose_at(3.0).translation.x - 1.0).abs() < 1e-6);
        assert_eq!(m.pose_at(9.0).translation, Vec3::ZERO);
    }

    #[test]
    fn keyframes_must_increase() {
        let k = |time| PoseKeyframe { time, pose: Pose::IDENTITY };
        let e = ColliderMotion::Keyframes(vec![k(1.0), k(1.0)]).validated("collider[0]").unwrap_err();
        assert_eq!(e.field(), "collider[0].keyframes[1].time");
        assert!(ColliderMotion::Keyframes(vec![]).validated("c").is_err());
    }
}
