//! How many bytes a run writes, estimated before it starts (for the disk
//! guard of `drape run`): from the mesh sizes and the frame count, with every
//! number taken at its longest text form, so the estimate is an upper bound
//! of the frame files up to their small headers.

use super::Format;

/// The sizes the exporters' output depends on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MeshCounts {
    pub vertices: u64,
    pub triangles: u64,
    pub cloths: u64,
}

/// Longest `f32` in shortest round-trip form, e.g. `-1.2345678e-10`.
const FLOAT_CHARS: u128 = 15;

fn digits(n: u64) -> u128 {
    n.max(1).ilog10() as u128 + 1
}

/// Bytes of one OBJ frame: `v` and `vn` lines per vertex, `f a//a b//b c//c` per triangle.
fn obj_frame(m: MeshCounts) -> u128 {
    let vertex_line = 2 + 3 * FLOAT_CHARS + 3;
    let face_line = 2 + 3 * (2 * digits(m.vertices) + 2) + 3;
    64 + 32 * m.cloths as u128 + 2 * vertex_line * m.vertices as u128 + face_line * m.triangles as u128
}

/// Bytes of one binary PLY frame: header, 6 floats per vertex, a count and 3 indices per triangle.
fn ply_frame(m: MeshCounts) -> u128 {
    400 + 24 * m.vertices as u128 + 13 * m.triangles as u128
}

/// Bytes of the GLB of `frames + 1` frames: base shape, indices, two morph
/// target arrays per frame after the first, the animation's times and its
/// weights (a frame count squared), and about 1 kB of JSON per target.
fn glb(m: MeshCounts, frames: u64) -> u128 {
    let (v, t, f) = (m.vertices as u128, m.triangles as u128, frames as u128);
    let json = 2048 + 1024 * f * m.cloths as u128;
    json + 24 * v + 12 * t + 24 * v * f + 4 * (f + 1) + 4 * (f + 1) * f
}

/// Estimated bytes of the output files of frames 0..=`frames`.
pub fn output_bytes(format: Format, m: MeshCounts, frames: u64) -> u64 {
    let total = match format {
        Format::Obj => obj_frame(m) * (frames as u128 + 1),
        Format::Ply => ply_frame(m) * (frames as u128 + 1),
        Format::Glb => glb(m, frames),
    };
    u64::try_from(total).unwrap_or(u64::MAX)
}

/// Estimated bytes of a checkpoint at frame `frames` of a scene whose text
/// and files take `source_bytes`: the state, and for GLB every kept frame.
pub fn checkpoint_bytes(format: Format, m: MeshCounts, frames: u64, source_bytes: u64) -> u64 {
    let kept = if format == Format::Glb { 12 * m.vertices as u128 * (frames as u128 + 1) } else { 0 };
    u64::try_from(256 + source_bytes as u128 + 24 * m.vertices as u128 + kept).unwrap_or(u64::MAX)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::export::{Layout, OutputDir, exporter};
    use glam::Vec3;

    /// Writes `frames + 1` frames of a wavy 20 × 20 grid (long numbers everywhere).
    fn written_bytes(format: Format, frames: usize) -> u64 {
        let n = 20u32;
        let triangles = drape::model::grid_triangles(n, n);
        let layout = Layout { cloths: vec![super::super::ClothLayout { name: "c".into(), vertices: 0..(n * n) as usize, triangles }] };
        let dir = std::env::temp_dir().join(format!("drape-io-size-{}-{}", std::process::id(), format.name()));
        let mut out = OutputDir::prepare(&dir).unwrap();
        let mut e = exporter(format, layout, 30.0);
        for f in 0..=frames {
            let p: Vec<Vec3> = (0..n * n).map(|k| Vec3::new((k % n) as f32 / 7.0, (k as f32 * 0.37 + f as f32).sin() / 3.0, -((k / n) as f32) / 7.0)).collect();
            e.frame(&mut out, f, f as f64 / 30.0, &p).unwrap();
        }
        e.finish(&mut out).unwrap();
        let total = out.written().iter().map(|p| std::fs::metadata(p).unwrap().len()).sum();
        out.abort();
        total
    }

    #[test]
    fn estimates_bound_what_is_written_within_a_factor_of_two() {
        let m = MeshCounts { vertices: 400, triangles: 2 * 19 * 19, cloths: 1 };
        for format in [Format::Obj, Format::Ply, Format::Glb] {
            let actual = written_bytes(format, 12);
            let estimate = output_bytes(format, m, 12);
            assert!(estimate >= actual && estimate <= 2 * actual, "{format:?}: estimate {estimate}, written {actual}");
        }
    }

    #[test]
    fn huge_runs_saturate_instead_of_overflowing() {
        let m = MeshCounts { vertices: u64::MAX / 2, triangles: u64::MAX / 2, cloths: 1 };
        assert_eq!(output_bytes(Format::Glb, m, u32::MAX as u64), u64::MAX);
        assert_eq!(checkpoint_bytes(Format::Glb, m, u32::MAX as u64, 0), u64::MAX);
        let grid = MeshCounts { vertices: 1024, triangles: 1922, cloths: 1 };
        assert!(output_bytes(Format::Obj, grid, 100_000) > 2 << 30, "100 000 frames of a 32 × 32 grid pass 2 GiB");
    }
}
