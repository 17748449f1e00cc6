//! [`DrawTargets`] and [`Picture`]: the textures one picture is drawn into — an MSAA colour
//! buffer, the single-sample texture it resolves to, and a depth buffer —
//! and reading that texture back to the CPU.

use super::pipelines::DEPTH_FORMAT;
use crate::error::RenderError;
use image::RgbaImage;

/// The MSAA colour buffer (when msaa > 1) and the depth buffer for drawing
/// into a picture of one size.
pub struct DrawTargets {
    pub width: u32,
    pub height: u32,
    msaa_view: Option<wgpu::TextureView>,
    depth_view: wgpu::TextureView,
}

fn texture(device: &wgpu::Device, label: &str, w: u32, h: u32, samples: u32, format: wgpu::TextureFormat, usage: wgpu::TextureUsages) -> wgpu::Texture {
    device.create_texture(&wgpu::TextureDescriptor {
        label: Some(label),
        size: wgpu::Extent3d { width: w, height: h, depth_or_array_layers: 1 },
        mip_level_count: 1,
        sample_count: samples,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage,
        view_formats: &[],
    })
}

impl DrawTargets {
    pub fn new(device: &wgpu::Device, width: u32, height: u32, msaa: u32, format: wgpu::TextureFormat) -> DrawTargets {
        let attach = wgpu::TextureUsages::RENDER_ATTACHMENT;
        let msaa_view = (msaa > 1).then(|| texture(device, "drape msaa colour", width, height, msaa, format, attach).create_view(&Default::default()));
        let depth_view = texture(device, "drape depth", width, height, msaa, DEPTH_FORMAT, attach).create_view(&Default::default());
        DrawTargets { width, height, msaa_view, depth_view }
    }

    /// (colour attachment, resolve target, depth) for drawing into `out`, a
    /// single-sample texture of the same size: with MSAA the samples are
    /// drawn into the MSAA buffer and resolved into `out`.
    pub fn attachments<'a>(&'a self, out: &'a wgpu::TextureView) -> (&'a wgpu::TextureView, Option<&'a wgpu::TextureView>, &'a wgpu::TextureView) {
        match &self.msaa_view {
            Some(m) => (m, Some(out), &self.depth_view),
            None => (out, None, &self.depth_view),
        }
    }
}

/// A finished picture on the GPU, which can be read back.
pub struct Picture {
    pub texture: wgpu::Texture,
    pub view: wgpu::TextureView,
}

impl Picture {
    pub fn new(device: &wgpu::Device, width: u32, height: u32, format: wgpu::TextureFormat) -> Picture {
        let usage = wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC;
        let texture = texture(device, "drape picture", width, height, 1, format, usage);
        let view = texture.create_view(&Default::default());
        Picture { texture, view }
    }
}

/// Copies an 8-bit RGBA or BGRA texture into an [`RgbaImage`] (waits for the GPU).
pub fn read_texture(device: &wgpu::Device, queue: &wgpu::Queue, texture: &wgpu::Texture) -> Result<RgbaImage, RenderError> {
    let (w, h) = (texture.width(), texture.height());
    let bgra = match texture.format() {
        wgpu::TextureFormat::Rgba8Unorm | wgpu::TextureFormat::Rgba8UnormSrgb => false,
        wgpu::TextureFormat::Bgra8Unorm | wgpu::TextureFormat::Bgra8UnormSrgb => true,
        other => return Err(RenderError::Readback(format!("cannot read back a {other:?} texture"))),
    };
    let row = (w * 4).next_multiple_of(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT);
    let buffer = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("drape readback"),
        size: row as u64 * h as u64,
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("drape readback") });
    encoder.copy_texture_to_buffer(
        texture.as_image_copy(),
        wgpu::TexelCopyBufferInfo {
            buffer: &buffer,
            layout: wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(row), rows_per_image: Some(h) },
        },
        wgpu::Extent3d { width: w, height: h, depth_or_array_layers: 1 },
    );
    queue.submit([encoder.finish()]);
    let (tx, rx) = std::sync::mpsc::channel();
    buffer.slice(..).map_async(wgpu::MapMode::Read, move |r| {
        let _ = tx.send(r);
    });
    device.poll(wgpu::PollType::wait_indefinitely()).map_err(|e| RenderError::Readback(e.to_string()))?;
    rx.recv()
        .map_err(|e| RenderError::Readback(e.to_string()))?
        .map_err(|e| RenderError::Readback(e.to_string()))?;
    let mut pixels = Vec::with_capacity((w * h * 4) as usize);
    {
        let data = buffer.slice(..).get_mapped_range().map_err(|e| RenderError::Readback(e.to_string()))?;
        for y in 0..h as usize {
            pixels.extend_from_slice(&data[y * row as usize..y * row as usize + w as usize * 4]);
        }
    }
    buffer.unmap();
    if bgra {
        for p in pixels.chunks_exact_mut(4) {
            p.swap(0, 2);
        }
    }
    RgbaImage::from_raw(w, h, pixels).ok_or_else(|| RenderError::Readback("the pixel buffer has the wrong length".into()))
}
