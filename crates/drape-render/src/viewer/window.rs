//! [`WindowGpu`]: the window's surface, device, scene painter and egui
//! renderer, and drawing one frame into it (optionally also into a picture
//! that is read back: the screenshot).

use crate::error::RenderError;
use crate::gpu::{DrawTargets, Gpu, Picture, ScenePainter, backend_order, instance, read_texture};
use crate::scene::SceneView;
use image::RgbaImage;
use std::sync::Arc;
use winit::window::Window;

/// What [`WindowGpu::draw`] did.
pub enum Drawn {
    /// No surface texture was available (occluded, outdated): try next frame.
    Skipped,
    /// Presented, with the captured picture when one was asked for.
    Shown(Option<RgbaImage>),
}

pub struct WindowGpu {
    pub window: Arc<Window>,
    surface: wgpu::Surface<'static>,
    pub gpu: Gpu,
    config: wgpu::SurfaceConfiguration,
    painter: ScenePainter,
    targets: DrawTargets,
    msaa: u32,
    egui_renderer: egui_wgpu::Renderer,
}

impl WindowGpu {
    pub fn new(window: Arc<Window>, msaa: u32) -> Result<WindowGpu, RenderError> {
        let mut last = None;
        for b in backend_order() {
            let inst = instance(b);
            let surface = match inst.create_surface(window.clone()) {
                Ok(s) => s,
                Err(e) => {
                    last = Some(RenderError::Window(format!("cannot make a drawing surface for the window: {e}")));
                    continue;
                }
            };
            match Gpu::open(inst, Some(&surface)) {
                Ok(gpu) => return WindowGpu::with(window, surface, gpu, msaa),
                Err(e) => last = Some(e),
            }
        }
        Err(last.unwrap_or_else(|| RenderError::Window("no graphics backend to try".into())))
    }

    fn with(window: Arc<Window>, surface: wgpu::Surface<'static>, gpu: Gpu, msaa: u32) -> Result<WindowGpu, RenderError> {
        let caps = surface.get_capabilities(&gpu.adapter);
        // An sRGB format, so the shader's linear colours are encoded on write.
        let format = caps.formats.iter().copied().find(|f| f.is_srgb()).or(caps.formats.first().copied()).ok_or_else(|| {
            RenderError::Window(format!("the adapter {} cannot draw into this window", gpu.adapter_name()))
        })?;
        let size = window.inner_size();
        let config = wgpu::SurfaceConfiguration {
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
            format,
            width: size.width.max(1),
            height: size.height.max(1),
            present_mode: wgpu::PresentMode::AutoVsync,
            desired_maximum_frame_latency: 2,
            alpha_mode: caps.alpha_modes.first().copied().unwrap_or(wgpu::CompositeAlphaMode::Auto),
            view_formats: vec![],
            color_space: wgpu::SurfaceColorSpace::Auto,
        };
        surface.configure(&gpu.device, &config);
        let painter = ScenePainter::new(&gpu.device, format, msaa);
        let targets = DrawTargets::new(&gpu.device, config.width, config.height, msaa, format);
        let egui_renderer = egui_wgpu::Renderer::new(&gpu.device, format, egui_wgpu::RendererOptions { msaa_samples: 1, ..Default::default() });
        Ok(WindowGpu { window, surface, gpu, config, painter, targets, msaa, egui_renderer })
    }

    pub fn size(&self) -> (u32, u32) {
        (self.config.width, self.config.height)
    }

    pub fn max_texture_side(&self) -> usize {
        self.gpu.device.limits().max_texture_dimension_2d as usize
    }

    pub fn resize(&mut self, width: u32, height: u32) {
        if width == 0 || height == 0 || (width, height) == self.size() {
            return;
        }
        self.config.width = width;
        self.config.height = height;
        self.surface.configure(&self.gpu.device, &self.config);
        self.targets = DrawTargets::new(&self.gpu.device, width, height, self.msaa, self.config.format);
    }

    /// Draws the scene and the panel into the window; with `capture`, also
    /// into a picture that is read back and returned. Applies (and so
    /// consumes) the panel's texture changes even when no frame can be drawn.
    pub fn draw(&mut self, scene: &SceneView, mut ui: egui::FullOutput, egui_ctx: &egui::Context, capture: bool) -> Result<Drawn, RenderError> {
        let mut deltas = std::mem::take(&mut ui.textures_delta);
        let Gpu { device, queue, .. } = &self.gpu;
        for (id, list) in &deltas.set {
            for delta in list {
                self.egui_renderer.update_texture(device, queue, *id, delta);
            }
        }
        let result = self.paint(scene, &ui, egui_ctx, capture);
        for id in &deltas.free {
            self.egui_renderer.free_texture(id);
        }
        deltas.clear();
        result
    }

    fn paint(&mut self, scene: &SceneView, ui: &egui::FullOutput, egui_ctx: &egui::Context, capture: bool) -> Result<Drawn, RenderError> {
        let (w, h) = self.size();
        let frame = match self.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(f) | wgpu::CurrentSurfaceTexture::Suboptimal(f) => f,
            wgpu::CurrentSurfaceTexture::Timeout | wgpu::CurrentSurfaceTexture::Occluded => return Ok(Drawn::Skipped),
            _ => {
                // Outdated or lost: configure again and draw next time.
                self.surface.configure(&self.gpu.device, &self.config);
                return Ok(Drawn::Skipped);
            }
        };
        let view = frame.texture.create_view(&Default::default());
        let Gpu { device, queue, .. } = &self.gpu;
        self.painter.prepare(device, queue, scene, w as f32 / h as f32);
        let jobs = egui_ctx.tessellate(ui.shapes.clone(), ui.pixels_per_point);
        let screen = egui_wgpu::ScreenDescriptor { size_in_pixels: [w, h], pixels_per_point: ui.pixels_per_point };
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("drape viewer frame") });
        let extra = self.egui_renderer.update_buffers(device, queue, &mut encoder, &jobs, &screen);
        let picture = capture.then(|| Picture::new(device, w, h, self.config.format));
        let mut outputs = vec![&view];
        if let Some(p) = &picture {
            outputs.push(&p.view);
        }
        for out in outputs {
            let (colour, resolve, depth) = self.targets.attachments(out);
            self.painter.encode(&mut encoder, colour, resolve, depth);
            let mut pass = encoder
                .begin_render_pass(&wgpu::RenderPassDescriptor {
                    label: Some("drape panel"),
                    color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                        view: out,
                        depth_slice: None,
                        resolve_target: None,
                        ops: wgpu::Operations { load: wgpu::LoadOp::Load, store: wgpu::StoreOp::Store },
                    })],
                    depth_stencil_attachment: None,
                    timestamp_writes: None,
                    occlusion_query_set: None,
                    multiview_mask: None,
                })
                .forget_lifetime();
            self.egui_renderer.render(&mut pass, &jobs, &screen);
        }
        queue.submit(extra.into_iter().chain([encoder.finish()]));
        let shot = match &picture {
            Some(p) => Some(read_texture(device, queue, &p.texture)?),
            None => None,
        };
        self.window.pre_present_notify();
        queue.present(frame);
        Ok(Drawn::Shown(shot))
    }
}
