//! Triangle meshes read from and written to OBJ files, the repair of cloth
//! meshes, and vertex normals.

mod normals;
mod number_text;
mod obj_read;
mod obj_write;
mod repair;

pub use normals::vertex_normals;
pub use obj_read::{MAX_COORDINATE, Mode, ObjFindings, ObjLines, parse_lines, parse_obj, parse_obj_for_check, read_obj};
pub use obj_write::{ObjGroup, write_obj};
pub use repair::{ClothMesh, MIN_EDGE_LENGTH, Repairs, cloth_mesh, repair};

use glam::Vec3;

/// A triangle mesh: positions [m] and counter-clockwise triangles (0-based indices).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TriangleMesh {
    pub positions: Vec<Vec3>,
    pub triangles: Vec<[u32; 3]>,
}
