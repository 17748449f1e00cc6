//! One OBJ file per frame, with per-vertex normals and one object per cloth.

use super::{Exporter, Layout, OutputDir, check_finite, frame_file_name};
use crate::error::ExportError;
use crate::mesh::{ObjGroup, vertex_normals, write_obj};
use glam::Vec3;

pub struct ObjExporter {
    layout: Layout,
    normals: Vec<Vec<Vec3>>,
}

impl ObjExporter {
    pub fn new(layout: Layout) -> Self {
        let normals = vec![Vec::new(); layout.cloths.len()];
        ObjExporter { layout, normals }
    }
}

impl Exporter for ObjExporter {
    fn frame(&mut self, out: &mut OutputDir, index: usize, time: f64, positions: &[Vec3]) -> Result<(), ExportError> {
        check_finite(index, positions)?;
        for (c, n) in self.layout.cloths.iter().zip(&mut self.normals) {
            vertex_normals(&positions[c.vertices.clone()], &c.triangles, Vec3::Y, n);
        }
        let groups: Vec<ObjGroup<'_>> = self
            .layout
            .cloths
            .iter()
            .zip(&self.normals)
            .map(|(c, n)| ObjGroup { name: &c.name, positions: &positions[c.vertices.clone()], normals: n, triangles: &c.triangles })
            .collect();
        let header = format!("drape frame {index}, t = {time:.6} s");
        out.write(&frame_file_name(index, "obj"), |w| write_obj(w, &header, &groups))?;
        Ok(())
    }

    fn finish(&mut self, _out: &mut OutputDir) -> Result<(), ExportError> {
        Ok(())
    }
}
