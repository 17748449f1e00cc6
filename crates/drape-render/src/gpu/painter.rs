//! [`ScenePainter`]: turns a [`SceneView`] into GPU commands — a shadow pass
//! from the key light, then the lit surfaces and the wireframe — into any
//! colour target of the format it was made for.

use super::geometry::{FrameGeometry, linear};
use super::pipelines::{DEPTH_FORMAT, Pipelines};
use crate::scene::{Bounds, SceneView};
use bytemuck::{Pod, Zeroable};
use glam::{Mat4, Vec3};

/// Side of the square shadow map [texels].
const SHADOW_SIZE: u32 = 2048;

/// Direction towards the key light: above, a little left of and in front of
/// the default camera, so shadows fall behind and to the right where they show.
pub const KEY_LIGHT: Vec3 = Vec3::new(-0.35, 1.0, 0.45);

/// Lines are pulled this fraction towards the eye (in reversed depth), enough
/// to win over the surface they lie on and too little to show through folds.
const LINE_DEPTH_SCALE: f32 = 1.002;

#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
struct Globals {
    view_proj: [[f32; 4]; 4],
    light_view_proj: [[f32; 4]; 4],
    light: [f32; 4],
    background: [f32; 4],
    ground_a: [f32; 4],
    ground_b: [f32; 4],
    params: [f32; 4],
}

/// A vertex or index buffer that grows when a frame needs more.
struct GrowingBuffer {
    buffer: wgpu::Buffer,
    usage: wgpu::BufferUsages,
}

impl GrowingBuffer {
    fn new(device: &wgpu::Device, usage: wgpu::BufferUsages) -> GrowingBuffer {
        let usage = usage | wgpu::BufferUsages::COPY_DST;
        GrowingBuffer { buffer: device.create_buffer(&wgpu::BufferDescriptor { label: None, size: 4096, usage, mapped_at_creation: false }), usage }
    }

    fn upload(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, bytes: &[u8]) {
        if bytes.is_empty() {
            return;
        }
        let needed = (bytes.len() as u64).next_multiple_of(wgpu::COPY_BUFFER_ALIGNMENT);
        if needed > self.buffer.size() {
            let size = needed.next_power_of_two();
            self.buffer = device.create_buffer(&wgpu::BufferDescriptor { label: None, size, usage: self.usage, mapped_at_creation: false });
        }
        let mut padded = bytes.to_vec();
        padded.resize(needed as usize, 0);
        queue.write_buffer(&self.buffer, 0, &padded);
    }
}

pub struct ScenePainter {
    pipelines: Pipelines,
    globals: wgpu::Buffer,
    globals_group: wgpu::BindGroup,
    shadow_group: wgpu::BindGroup,
    shadow_view: wgpu::TextureView,
    vertices: GrowingBuffer,
    indices: GrowingBuffer,
    lines: GrowingBuffer,
    /// What the last `prepare` uploaded.
    counts: Counts,
    clear: wgpu::Color,
    shadows: bool,
}

#[derive(Default, Clone, Copy)]
struct Counts {
    indices: u32,
    casters: u32,
    lines: u32,
}

impl ScenePainter {
    pub fn new(device: &wgpu::Device, colour_format: wgpu::TextureFormat, msaa: u32) -> ScenePainter {
        let pipelines = Pipelines::new(device, colour_format, msaa);
        let globals = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("drape globals"),
            size: std::mem::size_of::<Globals>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let globals_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("drape globals"),
            layout: &pipelines.globals_layout,
            entries: &[wgpu::BindGroupEntry { binding: 0, resource: globals.as_entire_binding() }],
        });
        let shadow_texture = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("drape shadow map"),
            size: wgpu::Extent3d { width: SHADOW_SIZE, height: SHADOW_SIZE, depth_or_array_layers: 1 },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: DEPTH_FORMAT,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
            view_formats: &[],
        });
        let shadow_view = shadow_texture.create_view(&wgpu::TextureViewDescriptor::default());
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("drape shadow sampler"),
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            compare: Some(wgpu::CompareFunction::LessEqual),
            ..Default::default()
        });
        let shadow_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("drape shadow map"),
            layout: &pipelines.shadow_layout,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: wgpu::BindingResource::TextureView(&shadow_view) },
                wgpu::BindGroupEntry { binding: 1, resource: wgpu::BindingResource::Sampler(&sampler) },
            ],
        });
        ScenePainter {
            pipelines,
            globals,
            globals_group,
            shadow_group,
            shadow_view,
            vertices: GrowingBuffer::new(device, wgpu::BufferUsages::VERTEX),
            indices: GrowingBuffer::new(device, wgpu::BufferUsages::INDEX),
            lines: GrowingBuffer::new(device, wgpu::BufferUsages::VERTEX),
            counts: Counts::default(),
            clear: wgpu::Color::BLACK,
            shadows: false,
        }
    }

    /// Builds and uploads the frame's geometry and uniforms for a picture of
    /// aspect ratio `aspect`. The scene must have been validated.
    pub fn prepare(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, scene: &SceneView, aspect: f32) {
        let geo = FrameGeometry::build(scene);
        self.vertices.upload(device, queue, bytemuck::cast_slice(&geo.vertices));
        self.indices.upload(device, queue, bytemuck::cast_slice(&geo.indices));
        self.lines.upload(device, queue, bytemuck::cast_slice(&geo.lines));
        self.counts = Counts { indices: geo.indices.len() as u32, casters: geo.caster_indices, lines: geo.lines.len() as u32 };
        let o = &scene.options;
        let bg = linear(o.background);
        self.clear = wgpu::Color { r: bg[0] as f64, g: bg[1] as f64, b: bg[2] as f64, a: 1.0 };
        self.shadows = o.shadows && geo.caster_indices > 0;
        let (light_view_proj, texel_world) = light_matrix(&geo.stage);
        let [a, b] = o.ground.map(linear);
        let globals = Globals {
            view_proj: scene.camera.view_projection(aspect).to_cols_array_2d(),
            light_view_proj: light_view_proj.to_cols_array_2d(),
            light: KEY_LIGHT.normalize().extend(if self.shadows { 1.0 } else { 0.0 }).to_array(),
            background: [bg[0], bg[1], bg[2], 1.0],
            ground_a: [a[0], a[1], a[2], 1.0],
            ground_b: [b[0], b[1], b[2], 1.0],
            params: [1.0 / SHADOW_SIZE as f32, geo.ground_cell, texel_world * 1.5, LINE_DEPTH_SCALE],
        };
        queue.write_buffer(&self.globals, 0, bytemuck::bytes_of(&globals));
    }

    /// Records the shadow pass and the main pass. `colour` is the (MSAA)
    /// target, `resolve` the single-sample texture it resolves into (None
    /// without MSAA), `depth` a depth texture with the same sample count.
    pub fn encode(&self, encoder: &mut wgpu::CommandEncoder, colour: &wgpu::TextureView, resolve: Option<&wgpu::TextureView>, depth: &wgpu::TextureView) {
        if self.shadows {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("drape shadow pass"),
                color_attachments: &[],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &self.shadow_view,
                    depth_ops: Some(wgpu::Operations { load: wgpu::LoadOp::Clear(1.0), store: wgpu::StoreOp::Store }),
                    stencil_ops: None,
                }),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_pipeline(&self.pipelines.shadow);
            pass.set_bind_group(0, &self.globals_group, &[]);
            pass.set_vertex_buffer(0, self.vertices.buffer.slice(..));
            pass.set_index_buffer(self.indices.buffer.slice(..), wgpu::IndexFormat::Uint32);
            pass.draw_indexed(0..self.counts.casters, 0, 0..1);
        }
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("drape main pass"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: colour,
                depth_slice: None,
                resolve_target: resolve,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(self.clear),
                    // With MSAA only the resolved picture is needed.
                    store: if resolve.is_some() { wgpu::StoreOp::Discard } else { wgpu::StoreOp::Store },
                },
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: depth,
                depth_ops: Some(wgpu::Operations { load: wgpu::LoadOp::Clear(0.0), store: wgpu::StoreOp::Discard }),
                stencil_ops: None,
            }),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_bind_group(0, &self.globals_group, &[]);
        pass.set_bind_group(1, &self.shadow_group, &[]);
        if self.counts.indices > 0 {
            pass.set_pipeline(&self.pipelines.surface);
            pass.set_vertex_buffer(0, self.vertices.buffer.slice(..));
            pass.set_index_buffer(self.indices.buffer.slice(..), wgpu::IndexFormat::Uint32);
            pass.draw_indexed(0..self.counts.indices, 0, 0..1);
        }
        if self.counts.lines > 0 {
            pass.set_pipeline(&self.pipelines.lines);
            pass.set_vertex_buffer(0, self.lines.buffer.slice(..));
            pass.draw(0..self.counts.lines, 0..1);
        }
    }
}

/// The key light's orthographic view of the stage, and the size of one
/// shadow-map texel in the world [m].
fn light_matrix(stage: &Bounds) -> (Mat4, f32) {
    let r = if stage.is_empty() { 1.0 } else { stage.radius().max(1e-3) * 1.05 };
    let c = stage.centre();
    let l = KEY_LIGHT.normalize();
    let view = glam::camera::rh::view::look_at_mat4(c + l * (3.0 * r), c, Vec3::Y);
    let proj = glam::camera::rh::proj::directx::orthographic(-r, r, -r, r, r, 5.0 * r);
    (proj * view, 2.0 * r / SHADOW_SIZE as f32)
}
