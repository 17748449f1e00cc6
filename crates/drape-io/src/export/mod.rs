//! Writing the animation: an OBJ or binary PLY file per frame, or one GLB
//! with every frame as a morph target. Every file goes through
//! [`OutputDir`], which writes it under a temporary name and renames it, and
//! can remove everything a failed run wrote.

mod glb;
mod obj_frames;
mod output_dir;
mod ply;
mod read_back;
mod size;

pub use glb::{GLB_FILE_NAME, GlbExporter, glb_json};
pub use obj_frames::ObjExporter;
pub use output_dir::OutputDir;
pub use ply::PlyExporter;
pub use read_back::read_frame_positions;
pub use size::{MeshCounts, checkpoint_bytes, output_bytes};

use crate::error::ExportError;
use drape::Model;
use glam::Vec3;
use serde::Deserialize;
use std::ops::Range;

/// The file format of the output.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Format {
    /// `frame_0000.obj`, … : one Wavefront OBJ per frame, with vertex normals,
    /// one object per cloth.
    #[default]
    Obj,
    /// `frame_0000.ply`, … : one binary little-endian PLY per frame, with normals.
    Ply,
    /// `animation.glb`: one binary glTF 2.0 file; each frame after the first
    /// is a morph target, and an animation drives the weights.
    Glb,
}

impl Format {
    pub const NAMES: &'static str = "obj, ply, glb";
    pub fn name(self) -> &'static str {
        match self {
            Format::Obj => "obj",
            Format::Ply => "ply",
            Format::Glb => "glb",
        }
    }
}

impl std::str::FromStr for Format {
    type Err = String;
    fn from_str(s: &str) -> Result<Format, String> {
        match s {
            "obj" => Ok(Format::Obj),
            "ply" => Ok(Format::Ply),
            "glb" => Ok(Format::Glb),
            _ => Err(format!("expected one of {}, got `{s}`", Format::NAMES)),
        }
    }
}

/// One cloth of the model as the exporters see it.
#[derive(Debug, Clone)]
pub struct ClothLayout {
    pub name: String,
    /// Its vertices in the model's arrays.
    pub vertices: Range<usize>,
    /// Its triangles with indices local to the cloth.
    pub triangles: Vec<[u32; 3]>,
}

/// The cloths of a model: what stays the same from frame to frame.
#[derive(Debug, Clone)]
pub struct Layout {
    pub cloths: Vec<ClothLayout>,
}

impl Layout {
    pub fn of(model: &Model) -> Layout {
        let cloths = model
            .cloths()
            .iter()
            .map(|c| {
                let base = c.vertices.start;
                let tris = &model.triangles()[c.triangles.start as usize..c.triangles.end as usize];
                ClothLayout {
                    name: c.name.clone(),
                    vertices: c.vertices.start as usize..c.vertices.end as usize,
                    triangles: tris.iter().map(|t| t.map(|v| v - base)).collect(),
                }
            })
            .collect();
        Layout { cloths }
    }
}

/// Receives the frames of a run and writes them.
pub trait Exporter: Send + Sync {
    /// Called for every frame in order, the first one (index 0) being the
    /// initial state at time 0 [s].
    fn frame(&mut self, out: &mut OutputDir, index: usize, time: f64, positions: &[Vec3]) -> Result<(), ExportError>;
    /// Called once after the last frame.
    fn finish(&mut self, out: &mut OutputDir) -> Result<(), ExportError>;
    /// The frames kept in memory until [`Exporter::finish`] (the GLB's), for
    /// checkpoints; empty for formats that write each frame at once.
    fn kept_frames(&self) -> &[Vec<Vec3>] {
        &[]
    }
}

/// The exporter of a format; `fps` [1/s] sets the GLB animation's timing.
pub fn exporter(format: Format, layout: Layout, fps: f32) -> Box<dyn Exporter> {
    resumed_exporter(format, layout, fps, Vec::new())
}

/// The exporter of a resumed run: `kept_frames` are the frames a
/// checkpoint saved from [`Exporter::kept_frames`] (empty for OBJ and PLY,
/// whose earlier frames are already on disk).
pub fn resumed_exporter(format: Format, layout: Layout, fps: f32, kept_frames: Vec<Vec<Vec3>>) -> Box<dyn Exporter> {
    match format {
        Format::Obj => Box::new(ObjExporter::new(layout)),
        Format::Ply => Box::new(PlyExporter::new(layout)),
        Format::Glb => Box::new(GlbExporter::resumed(layout, fps, kept_frames)),
    }
}

/// Refuses a frame with a non-finite position (nothing non-finite is ever written).
pub(crate) fn check_finite(frame: usize, positions: &[Vec3]) -> Result<(), ExportError> {
    match positions.iter().position(|p| !p.is_finite()) {
        Some(vertex) => Err(ExportError::NonFinite { frame, vertex }),
        None => Ok(()),
    }
}

/// The file name of a frame of a per-frame format.
pub fn frame_file_name(index: usize, extension: &str) -> String {
    format!("frame_{index:04}.{extension}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn no_exporter_writes_a_non_finite_frame() {
        let layout = Layout { cloths: vec![ClothLayout { name: "c".into(), vertices: 0..3, triangles: vec![[0, 1, 2]] }] };
        let dir = std::env::temp_dir().join(format!("drape-io-nonfinite-{}", std::process::id()));
        let mut out = OutputDir::prepare(&dir).unwrap();
        let good = [Vec3::ZERO, Vec3::X, Vec3::Y];
        let bad = [Vec3::ZERO, Vec3::new(f32::NAN, 0.0, 0.0), Vec3::Y];
        for format in [Format::Obj, Format::Ply, Format::Glb] {
            let mut e = exporter(format, layout.clone(), 30.0);
            e.frame(&mut out, 0, 0.0, &good).unwrap();
            let err = e.frame(&mut out, 1, 0.1, &bad).unwrap_err();
            assert!(matches!(err, ExportError::NonFinite { frame: 1, vertex: 1 }), "{format:?}: {err}");
        }
        let names: Vec<String> = std::fs::read_dir(&dir).unwrap().flatten().map(|e| e.file_name().to_string_lossy().into_owned()).collect();
        assert!(names.iter().all(|n| n.starts_with("frame_0000.")), "only frame 0 was written: {names:?}");
        out.abort();
        let _ = std::fs::remove_dir(&dir);
    }
}
