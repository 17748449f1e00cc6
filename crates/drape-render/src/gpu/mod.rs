//! Everything that talks to wgpu: the device, the pipelines and shader, the
//! per-frame geometry, the render targets and readback.

mod context;
mod geometry;
mod painter;
mod pipelines;
mod targets;

pub use context::{Gpu, MAX_SIDE, backend_order, instance};
pub use geometry::{FrameGeometry, srgb_to_linear};
pub use painter::{KEY_LIGHT, ScenePainter};
pub use targets::{DrawTargets, Picture, read_texture};
