//! One binary little-endian PLY file per frame: every cloth's vertices (with
//! normals) and triangles in one mesh.

use super::{Exporter, Layout, OutputDir, check_finite, frame_file_name};
use crate::error::ExportError;
use crate::mesh::vertex_normals;
use glam::Vec3;
use std::io::{self, Write};

pub struct PlyExporter {
    layout: Layout,
    normals: Vec<Vec3>,
    scratch: Vec<Vec3>,
}

impl PlyExporter {
    pub fn new(layout: Layout) -> Self {
        PlyExporter { layout, normals: Vec::new(), scratch: Vec::new() }
    }
}

/// Writes a binary PLY mesh; `triangles` index `positions`.
pub fn write_ply(w: &mut impl Write, comment: &str, positions: &[Vec3], normals: &[Vec3], triangles: &[[u32; 3]]) -> io::Result<()> {
    write!(
        w,
        "ply\nformat binary_little_endian 1.0\ncomment {comment}\nelement vertex {}\n\
         property float x\nproperty float y\nproperty float z\n\
         property float nx\nproperty float ny\nproperty float nz\n\
         element face {}\nproperty list uchar uint vertex_indices\nend_header\n",
        positions.len(),
        triangles.len()
    )?;
    for (p, n) in positions.iter().zip(normals) {
        for x in [p.x, p.y, p.z, n.x, n.y, n.z] {
            w.write_all(&x.to_le_bytes())?;
        }
    }
    for t in triangles {
        w.write_all(&[3u8])?;
        for i in t {
            w.write_all(&i.to_le_bytes())?;
        }
    }
    Ok(())
}

impl Exporter for PlyExporter {
    fn frame(&mut self, out: &mut OutputDir, index: usize, time: f64, positions: &[Vec3]) -> Result<(), ExportError> {
        check_finite(index, positions)?;
        self.normals.clear();
        let mut triangles = Vec::new();
        for c in &self.layout.cloths {
            vertex_normals(&positions[c.vertices.clone()], &c.triangles, Vec3::Y, &mut self.scratch);
            self.normals.extend_from_slice(&self.scratch);
            let base = c.vertices.start as u32;
            triangles.extend(c.triangles.iter().map(|t| t.map(|v| v + base)));
        }
        let comment = format!("drape frame {index}, t = {time:.6} s");
        let normals = &self.normals;
        out.write(&frame_file_name(index, "ply"), |w| write_ply(w, &comment, positions, normals, &triangles))?;
        Ok(())
    }

    fn finish(&mut self, _out: &mut OutputDir) -> Result<(), ExportError> {
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn binary_layout_matches_the_header() {
        let p = [Vec3::ZERO, Vec3::X, Vec3::Y];
        let n = [Vec3::Z; 3];
        let mut bytes = Vec::new();
        write_ply(&mut bytes, "t", &p, &n, &[[0, 1, 2]]).unwrap();
        let end = b"end_header\n";
        let at = bytes.windows(end.len()).position(|w| w == end).unwrap() + end.len();
        let header = std::str::from_utf8(&bytes[..at]).unwrap();
        assert!(header.contains("element vertex 3\n") && header.contains("element face 1\n"));
        let body = &bytes[at..];
        assert_eq!(body.len(), 3 * 6 * 4 + 1 + 3 * 4);
        let f = |k: usize| f32::from_le_bytes(body[4 * k..4 * k + 4].try_into().unwrap());
        // Second vertex: x = 1, normal z = 1.
        assert_eq!((f(6), f(11)), (1.0, 1.0));
        assert_eq!(body[72], 3);
        assert_eq!(u32::from_le_bytes(body[81..85].try_into().unwrap()), 2);
    }
}
