//! The renderer's integration tests, in one binary: one build and one link of what they
//! share, and one run that spreads the slow tests over the threads.

mod common;

mod bad_input;
mod encode;
mod film;
mod offscreen;
mod reference;
mod viewer_sim;
mod viewer_xvfb;
