//! Pushes typed arrays into one binary buffer with a view and an accessor each.

use glam::Vec3;
use gltf_json as json;
use json::validation::{Checked::Valid, USize64};
use json::{Index, Root, Value};

/// A glTF document under construction and its binary buffer.
#[derive(Default)]
pub struct Builder {
    pub root: Root,
    pub bin: Vec<u8>,
}

/// What kind of data a buffer view holds (the `target` hint of glTF).
#[derive(Clone, Copy, PartialEq)]
pub enum Usage {
    Vertex,
    Index,
    Animation,
}

impl Builder {
    fn view(&mut self, bytes: &[u8], usage: Usage) -> Index<json::buffer::View> {
        while !self.bin.len().is_multiple_of(4) {
            self.bin.push(0);
        }
        let offset = self.bin.len();
        self.bin.extend_from_slice(bytes);
        let target = match usage {
            Usage::Vertex => Some(Valid(json::buffer::Target::ArrayBuffer)),
            Usage::Index => Some(Valid(json::buffer::Target::ElementArrayBuffer)),
            Usage::Animation => None,
        };
        self.root.push(json::buffer::View {
            buffer: Index::new(0),
            byte_length: USize64(bytes.len() as u64),
            byte_offset: Some(USize64(offset as u64)),
            byte_stride: None,
            name: None,
            target,
            extensions: None,
            extras: Default::default(),
        })
    }

    fn accessor(
        &mut self,
        bytes: &[u8],
        count: usize,
        usage: Usage,
        component: json::accessor::ComponentType,
        type_: json::accessor::Type,
        bounds: Option<(Value, Value)>,
    ) -> Index<json::Accessor> {
        let view = self.view(bytes, usage);
        let (min, max) = match bounds {
            Some((a, b)) => (Some(a), Some(b)),
            None => (None, None),
        };
        self.root.push(json::Accessor {
            buffer_view: Some(view),
            byte_offset: None,
            count: USize64(count as u64),
            component_type: Valid(json::accessor::GenericComponentType(component)),
            extensions: None,
            extras: Default::default(),
            type_: Valid(type_),
            min,
            max,
            name: None,
            normalized: false,
            sparse: None,
        })
    }

    /// A VEC3 float accessor; with `bounds`, its per-component min and max.
    pub fn vec3(&mut self, data: &[Vec3], bounds: bool) -> Index<json::Accessor> {
        let bytes: Vec<u8> = data.iter().flat_map(|v| v.to_array()).flat_map(f32::to_le_bytes).collect();
        let b = bounds.then(|| {
            let lo = data.iter().fold(Vec3::splat(f32::INFINITY), |a, &b| a.min(b));
            let hi = data.iter().fold(Vec3::splat(f32::NEG_INFINITY), |a, &b| a.max(b));
            (Value::from(lo.to_array().to_vec()), Value::from(hi.to_array().to_vec()))
        });
        use json::accessor::{ComponentType, Type};
        self.accessor(&bytes, data.len(), Usage::Vertex, ComponentType::F32, Type::Vec3, b)
    }

    /// A SCALAR float accessor for animation data; with `bounds`, its min and max.
    pub fn scalars(&mut self, data: &[f32], bounds: bool) -> Index<json::Accessor> {
        let bytes: Vec<u8> = data.iter().flat_map(|x| x.to_le_bytes()).collect();
        let b = bounds.then(|| {
            let lo = data.iter().copied().fold(f32::INFINITY, f32::min);
            let hi = data.iter().copied().fold(f32::NEG_INFINITY, f32::max);
            (Value::from(vec![lo]), Value::from(vec![hi]))
        });
        use json::accessor::{ComponentType, Type};
        self.accessor(&bytes, data.len(), Usage::Animation, ComponentType::F32, Type::Scalar, b)
    }

    /// Triangle indices as a SCALAR u32 accessor.
    pub fn indices(&mut self, triangles: &[[u32; 3]]) -> Index<json::Accessor> {
        let bytes: Vec<u8> = triangles.iter().flatten().flat_map(|i| i.to_le_bytes()).collect();
        use json::accessor::{ComponentType, Type};
        self.accessor(&bytes, triangles.len() * 3, Usage::Index, ComponentType::U32, Type::Scalar, None)
    }
}
