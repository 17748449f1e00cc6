//! The library's integration tests, in one binary: one build and one link of what they
//! share, and one run that spreads the slow tests over the threads.

mod common;
mod collide_support;
mod prop_support;

mod backward_euler;
mod collide_errors;
mod collide_mesh;
mod collide_primitives;
mod collide_response;
mod collide_scenes;
mod contact_guaranteed;
mod control;
mod determinism;
mod friction_law;
mod integrators;
mod intersect_triangles;
mod model_build;
mod pins_and_guard;
mod prop_colliders;
mod prop_guard;
mod prop_marbles;
mod prop_pins;
mod self_collision_frame;
mod self_collision_hash;
mod self_collision_pinned_middle;
mod self_collision_response;
mod self_collision_settings;
mod stencil_oracle;
mod stretch_check;
