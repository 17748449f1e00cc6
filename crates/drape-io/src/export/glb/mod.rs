//! One binary glTF 2.0 file holding the whole animation: per cloth a mesh
//! whose base shape is frame 0 and whose morph target k is frame k (position
//! and normal displacements), and an animation that sets target k's weight to
//! 1 at time k / fps. The weights are interpolated linearly, so players show
//! the straight blend between consecutive frames.

mod builder;
mod container;

pub use container::glb_bytes;

use super::{Exporter, Layout, OutputDir, check_finite};
use crate::error::ExportError;
use crate::mesh::vertex_normals;
use builder::Builder;
use glam::Vec3;
use gltf_json as json;
use json::validation::Checked::Valid;
use json::validation::USize64;
use json::{Index, Value};
use std::collections::BTreeMap;
use std::io::Write;

/// The name of the GLB file in the output folder.
pub const GLB_FILE_NAME: &str = "animation.glb";

/// Collects every frame in memory and writes the GLB at the end.
pub struct GlbExporter {
    layout: Layout,
    fps: f32,
    frames: Vec<Vec<Vec3>>,
}

impl GlbExporter {
    pub fn new(layout: Layout, fps: f32) -> Self {
        Self::resumed(layout, fps, Vec::new())
    }

    /// Goes on from `frames` 0..k, saved by a checkpoint.
    pub fn resumed(layout: Layout, fps: f32, frames: Vec<Vec<Vec3>>) -> Self {
        GlbExporter { layout, fps, frames }
    }

    /// The GLB bytes of the frames collected so far.
    pub fn to_bytes(&self) -> Result<Vec<u8>, ExportError> {
        let mut b = Builder::default();
        let material = b.root.push(json::Material {
            double_sided: true,
            name: Some("cloth".into()),
            pbr_metallic_roughness: json::material::PbrMetallicRoughness {
                base_color_factor: json::material::PbrBaseColorFactor([0.72, 0.25, 0.2, 1.0]),
                metallic_factor: json::material::StrengthFactor(0.0),
                roughness_factor: json::material::StrengthFactor(0.9),
                ..Default::default()
            },
            ..Default::default()
        });
        let targets = self.frames.len().saturating_sub(1);
        let mut nodes = Vec::new();
        for cloth in &self.layout.cloths {
            let mesh = self.cloth_mesh(&mut b, cloth, material)?;
            nodes.push(b.root.push(json::Node { mesh: Some(mesh), name: Some(cloth.name.clone()), ..Default::default() }));
        }
        if targets > 0 {
            self.animation(&mut b, &nodes);
        }
        let scene = b.root.push(json::Scene { extensions: None, extras: Default::default(), name: Some("drape".into()), nodes });
        b.root.scene = Some(scene);
        b.root.asset = json::Asset { generator: Some(format!("drape {}", env!("CARGO_PKG_VERSION"))), ..Default::default() };
        b.root.buffers.push(json::Buffer { byte_length: USize64(b.bin.len() as u64), name: None, uri: None, extensions: None, extras: Default::default() });
        let text = json::serialize::to_vec(&b.root).map_err(|e| ExportError::Format(format!("cannot encode the glTF document: {e}")))?;
        Ok(glb_bytes(&text, &b.bin))
    }

    fn cloth_mesh(&self, b: &mut Builder, cloth: &super::ClothLayout, material: Index<json::Material>) -> Result<Index<json::Mesh>, ExportError> {
        let range = cloth.vertices.clone();
        let mut base_normals = Vec::new();
        let base = &self.frames[0][range.clone()];
        vertex_normals(base, &cloth.triangles, Vec3::Y, &mut base_normals);
        let mut attributes = BTreeMap::new();
        attributes.insert(Valid(json::mesh::Semantic::Positions), b.vec3(base, true));
        attributes.insert(Valid(json::mesh::Semantic::Normals), b.vec3(&base_normals, false));
        let indices = b.indices(&cloth.triangles);
        let mut targets = Vec::new();
        let mut names = Vec::new();
        let mut normals = Vec::new();
        for (k, frame) in self.frames.iter().enumerate().skip(1) {
            let p = &frame[range.clone()];
            vertex_normals(p, &cloth.triangles, Vec3::Y, &mut normals);
            let dp: Vec<Vec3> = p.iter().zip(base).map(|(a, b)| *a - *b).collect();
            let dn: Vec<Vec3> = normals.iter().zip(&base_normals).map(|(a, b)| *a - *b).collect();
            targets.push(json::mesh::MorphTarget { positions: Some(b.vec3(&dp, true)), normals: Some(b.vec3(&dn, false)), tangents: None });
            names.push(format!("frame_{k:04}"));
        }
        let count = targets.len();
        let extras = serde_json::value::to_raw_value(&serde_json::json!({ "targetNames": names }))
            .map_err(|e| ExportError::Format(format!("cannot encode target names: {e}")))?;
        let primitive = json::mesh::Primitive {
            attributes,
            extensions: None,
            extras: Default::default(),
            indices: Some(indices),
            material: Some(material),
            mode: Valid(json::mesh::Mode::Triangles),
            targets: (count > 0).then_some(targets),
        };
        Ok(b.root.push(json::Mesh {
            extensions: None,
            extras: (count > 0).then_some(extras),
            name: Some(cloth.name.clone()),
            primitives: vec![primitive],
            weights: (count > 0).then(|| vec![0.0; count]),
        }))
    }

    /// Time k/fps: weight 1 on target k (frame k), 0 elsewhere; frame 0 is the base shape.
    fn animation(&self, b: &mut Builder, nodes: &[Index<json::Node>]) {
        let n = self.frames.len();
        let times: Vec<f32> = (0..n).map(|k| (k as f64 / self.fps as f64) as f32).collect();
        let mut weights = vec![0.0f32; n * (n - 1)];
        for k in 1..n {
            weights[k * (n - 1) + (k - 1)] = 1.0;
        }
        let input = b.scalars(&times, true);
        let output = b.scalars(&weights, false);
        let mut animation = json::Animation { extensions: None, extras: Default::default(), channels: Vec::new(), name: Some("simulation".into()), samplers: Vec::new() };
        for &node in nodes {
            let sampler = Index::push(
                &mut animation.samplers,
                json::animation::Sampler { extensions: None, extras: Default::default(), input, interpolation: Valid(json::animation::Interpolation::Linear), output },
            );
            animation.channels.push(json::animation::Channel {
                sampler,
                target: json::animation::Target { extensions: None, extras: Default::default(), node, path: Valid(json::animation::Property::MorphTargetWeights) },
                extensions: None,
                extras: Default::default(),
            });
        }
        b.root.push(animation);
    }
}

impl Exporter for GlbExporter {
    fn frame(&mut self, _out: &mut OutputDir, index: usize, _time: f64, positions: &[Vec3]) -> Result<(), ExportError> {
        check_finite(index, positions)?;
        self.frames.push(positions.to_vec());
        Ok(())
    }

    fn finish(&mut self, out: &mut OutputDir) -> Result<(), ExportError> {
        if self.frames.is_empty() {
            return Err(ExportError::Format("no frame to write".into()));
        }
        let bytes = self.to_bytes()?;
        out.write(GLB_FILE_NAME, |w| w.write_all(&bytes))?;
        Ok(())
    }

    fn kept_frames(&self) -> &[Vec<Vec3>] {
        &self.frames
    }
}

/// Reads the JSON chunk of a GLB (for tests and checks).
pub fn glb_json(bytes: &[u8]) -> Option<Value> {
    let len = u32::from_le_bytes(bytes.get(12..16)?.try_into().ok()?) as usize;
    serde_json::from_slice(bytes.get(20..20 + len)?).ok()
}
