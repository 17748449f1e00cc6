//! [`Gpu`]: the wgpu instance, adapter, device and queue, and how the adapter
//! is chosen (a real GPU if there is one, else Mesa's software Vulkan).

use crate::error::{NO_ADAPTER_HINT, RenderError};

/// The largest picture side the renderer accepts [pixels], whatever the
/// adapter allows: 8192 keeps one RGBA frame with 4× MSAA under 1 GiB.
pub const MAX_SIDE: u32 = 8192;

/// An open graphics device.
pub struct Gpu {
    pub instance: wgpu::Instance,
    pub adapter: wgpu::Adapter,
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
}

impl std::fmt::Debug for Gpu {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Gpu").field("adapter", &self.adapter_name()).finish()
    }
}

/// The backends tried in turn, unless `WGPU_BACKEND` names others: Vulkan
/// (on a machine without a GPU, Mesa's lavapipe), then OpenGL. One at a time,
/// so a machine with Vulkan never probes OpenGL (which prints warnings
/// without a display).
pub fn backend_order() -> Vec<wgpu::Backends> {
    match wgpu::Backends::from_env() {
        Some(b) => vec![b],
        None => vec![wgpu::Backends::VULKAN, wgpu::Backends::GL],
    }
}

/// An instance for `backends`.
pub fn instance(backends: wgpu::Backends) -> wgpu::Instance {
    let mut desc = wgpu::InstanceDescriptor::new_without_display_handle_from_env();
    desc.backends = backends;
    wgpu::Instance::new(desc)
}

impl Gpu {
    /// A device for offscreen rendering: the first backend that has an adapter.
    pub fn new_offscreen() -> Result<Gpu, RenderError> {
        let mut last = None;
        for b in backend_order() {
            match Gpu::open(instance(b), None) {
                Ok(g) => return Ok(g),
                Err(e @ RenderError::NoAdapter { .. }) => last = Some(e),
                Err(e) => return Err(e),
            }
        }
        Err(last.unwrap_or(RenderError::NoAdapter { detail: "no backend to try".into(), hint: NO_ADAPTER_HINT }))
    }

    /// A device that can present to `surface` (made from `instance`).
    pub fn open(instance: wgpu::Instance, surface: Option<&wgpu::Surface<'_>>) -> Result<Gpu, RenderError> {
        let adapter = pollster::block_on(pick_adapter(&instance, surface))?;
        let info = adapter.get_info();
        let name = format!("{} ({:?}, {:?})", info.name, info.backend, info.device_type);
        let limits = adapter.limits();
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("drape-render"),
            required_features: wgpu::Features::empty(),
            required_limits: limits,
            experimental_features: wgpu::ExperimentalFeatures::disabled(),
            memory_hints: wgpu::MemoryHints::Performance,
            trace: wgpu::Trace::Off,
        }))
        .map_err(|e| RenderError::Device { adapter: name, detail: e.to_string() })?;
        Ok(Gpu { instance, adapter, device, queue })
    }

    /// E.g. "llvmpipe (LLVM 15.0.6, 256 bits) (Vulkan, Cpu)".
    pub fn adapter_name(&self) -> String {
        let info = self.adapter.get_info();
        format!("{} ({:?}, {:?})", info.name, info.backend, info.device_type)
    }

    /// The largest picture side this device renders [pixels].
    pub fn max_side(&self) -> u32 {
        self.device.limits().max_texture_dimension_2d.min(MAX_SIDE)
    }

    /// Checks a picture size against this device.
    pub fn check_size(&self, width: u32, height: u32) -> Result<(), RenderError> {
        let max = self.max_side();
        if width == 0 || height == 0 || width > max || height > max {
            return Err(RenderError::Size { width, height, max });
        }
        Ok(())
    }
}

/// Vulkan first, then anything; a software adapter is accepted as a last resort.
async fn pick_adapter(instance: &wgpu::Instance, surface: Option<&wgpu::Surface<'_>>) -> Result<wgpu::Adapter, RenderError> {
    let mut errors = Vec::new();
    for force_fallback_adapter in [false, true] {
        let options = wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::HighPerformance,
            force_fallback_adapter,
            compatible_surface: surface,
            apply_limit_buckets: false,
        };
        match instance.request_adapter(&options).await {
            Ok(a) => return Ok(a),
            Err(e) => errors.push(e.to_string()),
        }
    }
    errors.dedup();
    let found = instance.enumerate_adapters(wgpu::Backends::all()).await;
    let names: Vec<String> = found.iter().map(|a| a.get_info().name).collect();
    let detail = if names.is_empty() {
        format!("none found: {}", errors.join("; "))
    } else {
        format!("adapters {names:?} cannot {}: {}", if surface.is_some() { "present to the window" } else { "be used" }, errors.join("; "))
    };
    Err(RenderError::NoAdapter { detail, hint: NO_ADAPTER_HINT })
}
