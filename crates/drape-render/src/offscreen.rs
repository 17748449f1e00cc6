//! [`Renderer`]: pictures without a window, read back as [`RgbaImage`]s.

use crate::error::RenderError;
use crate::gpu::{DrawTargets, Gpu, Picture, ScenePainter, read_texture};
use crate::scene::SceneView;
use image::RgbaImage;

/// The texture format of offscreen pictures: 8-bit RGBA, sRGB-encoded (what PNG, GIF and video expect).
pub const OFFSCREEN_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;

/// Renders [`SceneView`]s into images of a fixed size.
pub struct Renderer {
    gpu: Gpu,
    painter: ScenePainter,
    targets: DrawTargets,
    picture: Picture,
    msaa: u32,
}

impl std::fmt::Debug for Renderer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Renderer").field("adapter", &self.gpu.adapter_name()).field("size", &self.size()).field("msaa", &self.msaa).finish()
    }
}

/// Checks an MSAA sample count: 1 (off) or 4, the counts every adapter supports.
pub fn check_msaa(msaa: u32) -> Result<u32, RenderError> {
    if msaa == 1 || msaa == 4 { Ok(msaa) } else { Err(RenderError::Msaa(msaa)) }
}

impl Renderer {
    /// Opens a device (a GPU, or Mesa's software Vulkan) and makes a renderer
    /// for `width`×`height` pictures with `msaa` samples per pixel (1 or 4).
    pub fn new_offscreen(width: u32, height: u32, msaa: u32) -> Result<Renderer, RenderError> {
        let msaa = check_msaa(msaa)?;
        if width == 0 || height == 0 || width > crate::gpu::MAX_SIDE || height > crate::gpu::MAX_SIDE {
            // Refuse before opening a device: the answer does not depend on it.
            return Err(RenderError::Size { width, height, max: crate::gpu::MAX_SIDE });
        }
        let gpu = Gpu::new_offscreen()?;
        gpu.check_size(width, height)?;
        let painter = ScenePainter::new(&gpu.device, OFFSCREEN_FORMAT, msaa);
        let targets = DrawTargets::new(&gpu.device, width, height, msaa, OFFSCREEN_FORMAT);
        let picture = Picture::new(&gpu.device, width, height, OFFSCREEN_FORMAT);
        Ok(Renderer { gpu, painter, targets, picture, msaa })
    }

    /// (width, height) of the pictures [pixels].
    pub fn size(&self) -> (u32, u32) {
        (self.targets.width, self.targets.height)
    }

    pub fn msaa(&self) -> u32 {
        self.msaa
    }

    /// The adapter in use, e.g. "llvmpipe (LLVM 15.0.6, 256 bits) (Vulkan, Cpu)".
    pub fn adapter_name(&self) -> String {
        self.gpu.adapter_name()
    }

    /// Changes the picture size.
    pub fn resize(&mut self, width: u32, height: u32) -> Result<(), RenderError> {
        self.gpu.check_size(width, height)?;
        if (width, height) != self.size() {
            self.targets = DrawTargets::new(&self.gpu.device, width, height, self.msaa, OFFSCREEN_FORMAT);
            self.picture = Picture::new(&self.gpu.device, width, height, OFFSCREEN_FORMAT);
        }
        Ok(())
    }

    /// Draws one frame and reads it back.
    pub fn render(&mut self, scene: &SceneView) -> Result<RgbaImage, RenderError> {
        scene.validate()?;
        let (w, h) = self.size();
        let Gpu { device, queue, .. } = &self.gpu;
        self.painter.prepare(device, queue, scene, w as f32 / h as f32);
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("drape frame") });
        let (colour, resolve, depth) = self.targets.attachments(&self.picture.view);
        self.painter.encode(&mut encoder, colour, resolve, depth);
        queue.submit([encoder.finish()]);
        read_texture(device, queue, &self.picture.texture)
    }
}
