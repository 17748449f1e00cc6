//! # drape — mass–spring cloth simulation
//!
//! The core library: it builds a cloth [`Model`] once (topology, rest lengths,
//! masses, pins, forces, colliders), steps a [`State`] (positions, velocities,
//! time) with a [`Solver`] that holds only its stages' scratch, under a
//! [`Control`] (the run-time inputs: grabbed vertices, colliders moved or
//! switched off), and reports what happened in each step. It does no I/O and
//! knows no file format; scenes, import/export and rendering live in other
//! crates of the workspace.
//!
//! Units are SI throughout: metres, kilograms, seconds, newtons.
//!
//! ```
//! use drape::{ClothSpec, Control, GridSpec, ModelBuilder, Solver, SolverSettings, State};
//! let cloth = ClothSpec::grid(GridSpec::new(1.0, 1.0, 8, 8));
//! let model = ModelBuilder::new().cloth(cloth).build().unwrap();
//! let mut state = State::new(&model);
//! let mut solver = Solver::new(&model, SolverSettings::default());
//! for _ in 0..10 {
//!     solver.step(&model, &mut state, &Control::NONE, 1.0 / 1000.0).unwrap();
//! }
//! assert!(state.time > 0.0099);
//! ```

// The ground floor: vector lanes, the spring law, geometry and parameter types.
mod aligned;
mod simd;
mod spring_law;
mod topology;

// Descriptions, built once, and what changes.
pub mod collide;
pub mod contact;
pub mod control;
pub mod error;
pub mod model;
pub mod self_collision;
pub mod state;
// Triangle–triangle intersection checks, for tests and tools.
pub mod intersect;

// The stages of a step, and the solver that runs them.
mod clock;
mod forces;
mod guard;
mod integrate;
mod parallel;
mod profile;
mod solver;

#[doc(hidden)]
pub mod testing;

pub use clock::Clock;
pub use control::{ColliderControl, Control, MarbleControl};
pub use error::{ModelError, StepError, ThreadsError};
pub use glam::{Quat, Vec3};
pub use integrate::{ImplicitSettings, Integrator, SolveStats};
pub use model::{
    ClothSpec, ClothSource, Corner, Damping, ForceParams, GridSpec, Keyframe, MassSpec, Material, Model,
    ModelBuilder, PinMotion, PinSelector, PinSpec, SpringKind, Stiffness, StiffnessSet,
};
pub use profile::{Parts, Profile};
pub use solver::{Solver, SolverSettings, StepReport};
pub use state::State;
