//! The vertices of one frame, assembled on the CPU from a [`SceneView`]:
//! shadow casters first (cloth, bounded colliders), then the ground.

use crate::scene::{Bounds, SceneView, Srgb};
use crate::tessellate::{SurfaceMesh, ground_square, mean_edge_length, shape_surface, smooth_normals, unique_edges};
use bytemuck::{Pod, Zeroable};
use drape::collide::{Pose, Shape};
use glam::Vec3;

#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub struct SurfaceVertex {
    pub position: [f32; 3],
    pub normal: [f32; 3],
    /// Linear RGB of the front and back sides.
    pub front: [f32; 3],
    pub back: [f32; 3],
    /// Ground plane coordinates [m] and position relative to its half size.
    pub ground: [f32; 4],
    /// 0 plain, 1 checkered ground.
    pub material: u32,
}

impl SurfaceVertex {
    pub const ATTRIBUTES: [wgpu::VertexAttribute; 6] =
        wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x3, 3 => Float32x3, 4 => Float32x4, 5 => Uint32];
}

#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub struct LineVertex {
    pub position: [f32; 3],
    pub colour: [f32; 3],
}

impl LineVertex {
    pub const ATTRIBUTES: [wgpu::VertexAttribute; 2] = wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3];
}

/// One sRGB channel (0..255) as linear light (0..1).
pub fn srgb_to_linear(c: u8) -> f32 {
    let c = c as f32 / 255.0;
    if c <= 0.04045 { c / 12.92 } else { ((c + 0.055) / 1.055).powf(2.4) }
}

pub fn linear(c: Srgb) -> [f32; 3] {
    c.map(srgb_to_linear)
}

/// Everything one frame draws.
#[derive(Debug, Default)]
pub struct FrameGeometry {
    pub vertices: Vec<SurfaceVertex>,
    pub indices: Vec<u32>,
    /// The first `caster_indices` indices cast shadows; the rest is ground.
    pub caster_indices: u32,
    pub lines: Vec<LineVertex>,
    /// What the shadow map must cover (cloth and bounded colliders).
    pub stage: Bounds,
    /// Checker cell of the ground [m].
    pub ground_cell: f32,
}

impl FrameGeometry {
    pub fn build(scene: &SceneView) -> FrameGeometry {
        let mut g = FrameGeometry { stage: scene.stage.unwrap_or_else(|| scene.bounds()), ..FrameGeometry::default() };
        g.add_cloth(scene);
        let collider = linear(scene.options.collider);
        let inset = scene.options.collider_inset.unwrap_or_else(|| 0.25 * mean_edge_length(scene.positions, scene.triangles));
        for c in scene.colliders.iter() {
            if let Some(mesh) = shape_surface(c.shape) {
                g.add_mesh(&mesh.inset(inset).posed(&c.pose), collider, collider, None);
            }
        }
        g.caster_indices = g.indices.len() as u32;
        let stage = if g.stage.is_empty() { Bounds { min: Vec3::splat(-0.5), max: Vec3::splat(0.5) } } else { g.stage };
        let reach = stage.radius().max(1e-3);
        g.ground_cell = nice_step(reach / 3.0);
        let half = reach * 4.0;
        let mut grounds: Vec<Pose> = scene.colliders.iter().filter(|c| matches!(c.shape, Shape::Plane)).map(|c| c.pose).collect();
        if grounds.is_empty() && scene.options.floor {
            grounds.push(Pose::at(Vec3::new(0.0, stage.min.y - 0.02 * 2.0 * reach, 0.0)));
        }
        for pose in &grounds {
            let (mesh, rel) = ground_square(pose, stage.centre(), half);
            let mesh = mesh.inset(inset);
            let local: Vec<[f32; 2]> = mesh.positions.iter().map(|p| {
                let q = pose.inverse_transform_point(*p);
                [q.x, q.z]
            }).collect();
            let ground: Vec<[f32; 4]> = (0..4).map(|i| [local[i][0], local[i][1], rel[i][0] / half, rel[i][1] / half]).collect();
            g.add_mesh(&mesh, [1.0; 3], [1.0; 3], Some(&ground));
        }
        g
    }

    fn add_cloth(&mut self, scene: &SceneView) {
        let normals = smooth_normals(scene.positions, scene.triangles);
        let base = self.vertices.len() as u32;
        let default = scene.colours_of_triangle(0);
        let mut colours = vec![default; scene.positions.len()];
        for (t, tri) in scene.triangles.iter().enumerate() {
            let c = scene.colours_of_triangle(t as u32);
            for &v in tri {
                colours[v as usize] = c;
            }
        }
        self.vertices.extend(scene.positions.iter().zip(&normals).zip(&colours).map(|((p, n), c)| SurfaceVertex {
            position: p.to_array(),
            normal: n.to_array(),
            front: linear(c.front),
            back: linear(c.back),
            ground: [0.0; 4],
            material: 0,
        }));
        self.indices.extend(scene.triangles.iter().flatten().map(|&v| base + v));
        if scene.options.wireframe {
            let wire = linear(scene.options.wire);
            for [a, b] in unique_edges(scene.triangles) {
                for v in [a, b] {
                    self.lines.push(LineVertex { position: scene.positions[v as usize].to_array(), colour: wire });
                }
            }
        }
    }

    fn add_mesh(&mut self, m: &SurfaceMesh, front: [f32; 3], back: [f32; 3], ground: Option<&[[f32; 4]]>) {
        let base = self.vertices.len() as u32;
        for (i, (p, n)) in m.positions.iter().zip(&m.normals).enumerate() {
            self.vertices.push(SurfaceVertex {
                position: p.to_array(),
                normal: n.to_array(),
                front,
                back,
                ground: ground.map_or([0.0; 4], |g| g[i]),
                material: ground.is_some() as u32,
            });
        }
        self.indices.extend(m.indices.iter().map(|&i| base + i));
    }
}

/// The nearest of 1, 2, 5 × 10^k at or below `x` (> 0).
pub fn nice_step(x: f32) -> f32 {
    let k = x.log10().floor();
    let unit = 10f32.powf(k);
    let m = x / unit;
    unit * if m >= 5.0 { 5.0 } else if m >= 2.0 { 2.0 } else { 1.0 }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steps_are_round_numbers_below_the_input() {
        assert_eq!(nice_step(0.7), 0.5);
        assert_eq!(nice_step(3.0), 2.0);
        assert!((nice_step(0.013) - 0.01).abs() < 1e-7);
        assert_eq!(nice_step(10.0), 10.0);
    }

    #[test]
    fn srgb_endpoints_and_midpoint() {
        assert_eq!(srgb_to_linear(0), 0.0);
        assert!((srgb_to_linear(255) - 1.0).abs() < 1e-6);
        assert!((srgb_to_linear(188) - 0.5).abs() < 0.005);
    }
}
