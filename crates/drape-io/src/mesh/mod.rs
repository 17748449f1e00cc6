//! Triangle meshes read from and written to OBJ files, and vertex normals.

mod normals;
mod obj_read;
mod obj_write;

pub use normals::vertex_normals;
pub use obj_read::{ObjFindings, parse_obj, parse_obj_for_check, read_obj};
pub use obj_write::{ObjGroup, write_obj};

use glam::Vec3;

/// A triangle mesh: positions [m] and counter-clockwise triangles (0-based indices).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TriangleMesh {
    pub positions: Vec<Vec3>,
    pub triangles: Vec<[u32; 3]>,
}
