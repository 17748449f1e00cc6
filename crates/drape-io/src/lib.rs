//! # drape-io — scenes, meshes and animation files for drape
//!
//! - [`scene`]: the TOML scene format (reference: `scenes/README.md`), loaded
//!   into a validated [`drape::Model`] with solver settings, timing and output
//!   choices; every error names the file, line, column and field.
//! - [`mesh`]: a small OBJ reader (errors with file and line) and writer.
//! - [`export`]: OBJ and binary PLY sequences and a single animated GLB, each
//!   file written atomically, with cleanup of a failed run's files.
//! - [`builtin`]: the scenes of `scenes/`, compiled in.
//! - [`checkpoint`]: the versioned binary file from which a run resumes.

pub mod builtin;
pub mod checkpoint;
pub mod error;
pub mod export;
pub mod mesh;
pub mod scene;
pub mod text;

pub use error::{ExportError, Location, MeshError, SceneError};
pub use export::{Exporter, Format, Layout, OutputDir};
pub use mesh::TriangleMesh;
pub use scene::{Scene, Timing, load_scene_file, parse_scene, scene_description};
