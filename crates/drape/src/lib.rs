//! # drape — mass–spring cloth simulation
//!
//! The core library: it builds a cloth [`Model`] once (topology, rest lengths,
//! masses, pins, forces, colliders), steps a [`State`] (positions, velocities,
//! time) with a [`Solver`] that holds only scratch buffers, and reports what
//! happened in each step. It does no I/O and knows no file format; scenes,
//! import/export and rendering live in other crates of the workspace.
//!
//! Units are SI throughout: metres, kilograms, seconds, newtons.
//!
//! ```
//! use drape::{ClothSpec, GridSpec, ModelBuilder, Solver, SolverSettings, State};
//! let cloth = ClothSpec::grid(GridSpec::new(1.0, 1.0, 8, 8));
//! let model = ModelBuilder::new().cloth(cloth).build().unwrap();
//! let mut state = State::new(&model);
//! let mut solver = Solver::new(&model, SolverSettings::default());
//! for _ in 0..10 {
//!     solver.step(&model, &mut state, 1.0 / 1000.0).unwrap();
//! }
//! assert!(state.time > 0.0099);
//! ```

mod aligned;
pub mod collide;
pub mod error;
pub mod experiment;
pub mod forces;
pub mod integrate;
pub mod intersect;
pub mod model;
pub mod parallel;
pub mod profile;
mod simd;
pub mod self_collision;
pub mod solver;
pub mod state;
pub mod topology;

pub use error::{ModelError, StepError, ThreadsError};
pub use glam::{Quat, Vec3};
pub use integrate::Integrator;
pub use model::{
    ClothSpec, ClothSource, Corner, Damping, ForceParams, GridSpec, Keyframe, MassSpec, Model,
    ModelBuilder, PinMotion, PinSelector, PinSpec, Stiffness, StiffnessSet,
};
pub use solver::{Solver, SolverSettings, StepReport};
pub use state::State;
