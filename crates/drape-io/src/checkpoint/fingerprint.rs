//! The model fingerprint: a 64-bit FNV-1a hash of everything a built model,
//! its solver settings and timing consist of. A checkpoint stores it; resume
//! rebuilds the model from the stored scene and refuses to go on if this
//! drape builds anything different (another version, other defaults).

use crate::scene::Scene;
use std::fmt::{self, Write as _};

/// FNV-1a, 64 bits: tiny, stable across platforms and versions (unlike
/// `std`'s hasher, whose algorithm may change between Rust releases).
#[derive(Debug, Clone, Copy)]
pub struct Fnv(u64);

impl Default for Fnv {
    fn default() -> Self {
        Self::new()
    }
}

impl Fnv {
    pub fn new() -> Self {
        Fnv(0xcbf2_9ce4_8422_2325)
    }
    pub fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 = (self.0 ^ b as u64).wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    pub fn finish(&self) -> u64 {
        self.0
    }
    fn f32s(&mut self, v: impl IntoIterator<Item = f32>) {
        for x in v {
            self.write(&x.to_bits().to_le_bytes());
        }
    }
    fn u32s(&mut self, v: impl IntoIterator<Item = u32>) {
        for x in v {
            self.write(&x.to_le_bytes());
        }
    }
}

/// `Debug` output streams into the hash without being collected.
impl fmt::Write for Fnv {
    fn write_str(&mut self, s: &str) -> fmt::Result {
        self.write(s.as_bytes());
        Ok(())
    }
}

/// The fingerprint of a scene's model, solver settings and step (fps and
/// substeps).
pub fn fingerprint(scene: &Scene) -> u64 {
    let m = &scene.model;
    let mut h = Fnv::new();
    h.write(&(m.vertex_count() as u64).to_le_bytes());
    h.f32s(m.rest_positions().iter().chain(m.initial_velocities()).flat_map(|v| v.to_array()));
    h.u32s(m.triangles().iter().flatten().copied());
    h.f32s(m.mass().iter().chain(m.inv_mass()).copied());
    let s = &m.springs();
    h.u32s(s.a.iter().chain(&s.b).copied());
    h.f32s(s.rest.iter().chain(&s.stiffness).chain(&s.damping).copied());
    h.write(&s.kind.iter().map(|k| *k as u8).collect::<Vec<u8>>());
    // Writing into the hash cannot fail.
    let _ = write!(h, "{:?}{:?}{:?}{:?}{:?}", m.pins(), m.forces(), m.cloths(), m.self_collision(), scene.solver);
    // The frame count is not part of it: a resumed run may go further.
    let _ = write!(h, "{}/{}", scene.timing.fps, scene.timing.substeps);
    for c in m.colliders() {
        let _ = write!(h, "{}{:?}{:?}{}", c.name(), c.motion(), c.response(), c.thickness());
        match c.shape() {
            drape::collide::Shape::Mesh(mesh) => {
                h.f32s(mesh.positions().iter().flat_map(|v| v.to_array()));
                h.u32s(mesh.triangles().iter().flatten().copied());
            }
            other => {
                let _ = write!(h, "{other:?}");
            }
        }
    }
    h.finish()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fnv_matches_its_reference_values() {
        // Published FNV-1a 64 test vectors.
        let hash = |s: &str| {
            let mut h = Fnv::new();
            h.write(s.as_bytes());
            h.finish()
        };
        assert_eq!(hash(""), 0xcbf29ce484222325);
        assert_eq!(hash("a"), 0xaf63dc4c8601ec8c);
        assert_eq!(hash("foobar"), 0x85944171f73967e8);
    }
}
