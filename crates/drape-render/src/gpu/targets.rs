//! [`Targets`]: the textures one picture is drawn into — an MSAA colour
//! buffer, the single-sample texture it resolves to, and a depth buffer —
//! and reading that texture back to the CPU.

use super::pipelines::DEPTH_FORMAT;
use crate::error::RenderError;
use image::RgbaImage;

pub struct Targets {
    pub width: u32,
    pub height: u32,
    pub format: wgpu::TextureFormat,
    /// The MSAA colour buffer (None when msaa is 1).
    msaa_view: Option<wgpu::TextureView>,
    /// The finished picture.
    pub resolved: wgpu::Texture,
    resolved_view: wgpu::TextureView,
    depth_view: wgpu::TextureView,
}

impl Targets {
    pub fn new(device: &wgpu::Device, width: u32, height: u32, msaa: u32, format: wgpu::TextureFormat) -> Targets {
        let size = wgpu::Extent3d { width, height, depth_or_array_layers: 1 };
        let texture = |label, samples, format, usage| {
            device.create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size,
                mip_level_count: 1,
                sample_count: samples,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage,
                view_formats: &[],
            })
        };
        let attach = wgpu::TextureUsages::RENDER_ATTACHMENT;
        let resolved = texture("drape picture", 1, format, attach | wgpu::TextureUsages::COPY_SRC);
        let msaa_view = (msaa > 1).then(|| texture("drape msaa colour", msaa, format, attach).create_view(&Default::default()));
        let depth_view = texture("drape depth", msaa, DEPTH_FORMAT, attach).create_view(&Default::default());
        let resolved_view = resolved.create_view(&Default::default());
        Targets { width, height, format, msaa_view, resolved, resolved_view, depth_view }
    }

    /// (colour attachment, resolve target, depth) for [`super::ScenePainter::encode`].
    pub fn attachments(&self) -> (&wgpu::TextureView, Option<&wgpu::TextureView>, &wgpu::TextureView) {
        match &self.msaa_view {
            Some(m) => (m, Some(&self.resolved_view), &self.depth_view),
            None => (&self.resolved_view, None, &self.depth_view),
        }
    }

    pub fn resolved_view(&self) -> &wgpu::TextureView {
        &self.resolved_view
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
