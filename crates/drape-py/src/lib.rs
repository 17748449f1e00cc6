//! The native module of the `drape` Python package (`drape._drape`):
//! scenes loaded from TOML or built from Python, simulations stepped with
//! the GIL released, zero-copy numpy views of the state, run folders with
//! exported frames and checkpoints. The package's Python half
//! (`python/drape`) adds the scene builder, `run` and batches.

mod arrays;
mod control;
mod errors;
mod recording;
mod scene_input;
mod simulation;

use pyo3::prelude::*;

#[pymodule]
fn _drape(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<simulation::Simulation>()?;
    m.add_class::<control::Control>()?;
    m.add("SimulationError", m.py().get_type::<errors::SimulationError>())?;
    m.add_function(wrap_pyfunction!(scene_input::load_scene, m)?)?;
    m.add_function(wrap_pyfunction!(scene_input::build_scene, m)?)?;
    m.add_function(wrap_pyfunction!(scene_input::builtin_scenes, m)?)?;
    m.add_function(wrap_pyfunction!(recording::resume, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("CHECKPOINT_FILE_NAME", drape_io::checkpoint::CHECKPOINT_FILE_NAME)?;
    Ok(())
}
