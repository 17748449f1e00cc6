//! The command line's integration tests, in one binary: one build and one link of what they
//! share, and one run that spreads the slow tests over the threads.

mod support;
#[cfg(feature = "render")]
mod render_common;

mod bad_input;
mod bad_inputs_catalogue;
mod checkpoint_resume;
mod collisions_output;
mod glb_validator;
mod guard_rails;
mod init_and_scenes;
mod interruption;
mod render_bad_input;
mod render_pictures;
mod render_view_xvfb;
mod run_outputs;
