//! # drape-render — pictures of drape simulations
//!
//! One renderer (wgpu) used offscreen and in a window:
//!
//! - [`Renderer`] draws a [`SceneView`] — cloth positions and triangles,
//!   colliders with their poses, a [`Camera`] — into an [`image::RgbaImage`]:
//!   two-sided cloth with smooth normals (front and back colours), an optional
//!   wireframe, colliders as their shapes, a checkered ground for planes, a
//!   shadow from the key light, 4× MSAA. It works without a display or GPU
//!   through Mesa's software Vulkan driver (Debian `mesa-vulkan-drivers`).
//! - [`encode`] writes PNG, animated GIF and MP4 (through `ffmpeg`).
//! - [`compare`] puts two pictures side by side with labels.
//! - [`film`] renders a whole run into one file by its extension (what the
//!   CLI's `drape render` and `drape run --render` call).
//! - [`viewer`] opens a window on a live [`viewer::Simulation`].
//!
//! ```no_run
//! use drape::{ClothSpec, GridSpec, ModelBuilder, State};
//! use drape_render::{Bounds, Camera, Renderer, SceneView};
//! let model = ModelBuilder::new().cloth(ClothSpec::grid(GridSpec::new(1.0, 1.0, 16, 16))).build().unwrap();
//! let state = State::new(&model);
//! let mut bounds = Bounds::EMPTY;
//! bounds.include_points(&state.positions);
//! let mut renderer = Renderer::new_offscreen(640, 360, 4)?;
//! let camera = Camera::framing(&bounds, 640.0 / 360.0);
//! let picture = renderer.render(&SceneView::of_model(&model, &state.positions, state.time, camera))?;
//! drape_render::encode::save_png(std::path::Path::new("cloth.png"), &picture)?;
//! # Ok::<(), drape_render::RenderError>(())
//! ```

pub mod compare;
pub mod demo;
pub mod encode;
pub mod error;
pub mod film;
pub mod gpu;
mod offscreen;
pub mod scene;
pub mod tessellate;
pub mod viewer;

pub use error::RenderError;
pub use offscreen::{OFFSCREEN_FORMAT, Renderer, check_msaa};
pub use scene::{Bounds, Camera, CameraSpec, ClothColours, ColliderView, RenderOptions, SceneView, Srgb};
