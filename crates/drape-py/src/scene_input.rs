//! Scenes into simulations: a scene file or built-in name, optionally with
//! fields overridden; or a scene described in Python (a dict with the scene
//! file's structure, and numpy meshes). Both go through the scene file's own
//! loader, so every check and every message is the CLI's.

use crate::arrays;
use crate::errors::{scene_error, value_error};
use crate::simulation::Simulation;
use drape_io::builtin::{self, plan_scene_arg, read_scene_arg};
use drape_io::mesh::{ObjGroup, write_obj};
use drape_io::scene::{SceneText, StoredFiles, plan_scene};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use std::path::PathBuf;

/// load_scene(scene, overrides=None, threads=None)
/// --
///
/// Loads a scene file (TOML, see scenes/README.md) or a built-in scene by
/// name, and returns a Simulation at time 0. What loading repaired is
/// reported as a UserWarning.
///
/// overrides: {"field.path": value} replacing fields of the file before it
/// is checked, with the paths of the messages: "cloth[0].mass",
/// "simulation.substeps", "forces.wind" (None removes a field). threads:
/// worker threads of this simulation (default: one per core); the results
/// are the same bits for any number.
#[pyfunction]
#[pyo3(signature = (scene, overrides = None, threads = None))]
pub fn load_scene(py: Python<'_>, scene: PathBuf, overrides: Option<&Bound<'_, PyDict>>, threads: Option<usize>) -> PyResult<Simulation> {
    let arg = scene.to_string_lossy().into_owned();
    let loaded = match overrides.filter(|o| !o.is_empty()) {
        None => py.detach(|| plan_scene_arg(&arg).and_then(|p| p.build())).map_err(scene_error)?,
        Some(overrides) => {
            let SceneText { name, label, text, files } = read_scene_arg(&arg).map_err(scene_error)?;
            let edited = overridden(&text, overrides).map_err(|e| match e {
                // The file itself does not parse: its own message says where.
                Overridden::Unreadable => plan_scene(&name, &label, &text, files.as_ref()).err().map(scene_error).unwrap_or_else(|| value_error("cannot apply the overrides")),
                Overridden::Bad(e) => e,
            })?;
            let label = format!("{label} (with overrides)");
            py.detach(|| plan_scene(&name, &label, &edited, files.as_ref()).and_then(|p| p.build())).map_err(scene_error)?
        }
    };
    Simulation::new(py, loaded, threads)
}

/// build_scene(document, meshes, name="scene", overrides=None, threads=None)
/// --
///
/// Builds a Simulation from a scene described in Python: `document` is a
/// dict with the structure of a scene file (None values are left out), and
/// `meshes` maps the mesh names it uses ("mesh" fields) to (vertices (N, 3)
/// float32, faces (F, 3) int32) arrays. drape.SceneBuilder writes both.
/// `overrides` and `threads` as for load_scene.
#[pyfunction]
#[pyo3(signature = (document, meshes, name = "scene".to_string(), overrides = None, threads = None))]
pub fn build_scene(py: Python<'_>, document: &Bound<'_, PyDict>, meshes: &Bound<'_, PyDict>, name: String, overrides: Option<&Bound<'_, PyDict>>, threads: Option<usize>) -> PyResult<Simulation> {
    let mut table = match to_toml(document.as_any(), "scene")? {
        Some(toml::Value::Table(t)) => t,
        _ => return Err(value_error("scene: expected a dict")),
    };
    if let Some(overrides) = overrides {
        apply(&mut table, overrides)?;
    }
    let text = toml::to_string(&table).map_err(|e| value_error(format!("scene: {e}")))?;
    let mut files = Vec::new();
    for (key, value) in meshes.iter() {
        let path: String = key.extract().map_err(|_| value_error("meshes: expected names (str) as keys"))?;
        let (vertices, faces): (Bound<'_, PyAny>, Bound<'_, PyAny>) = value.extract().map_err(|_| value_error(format!("meshes[{path:?}]: expected a (vertices, faces) pair of arrays")))?;
        let positions = arrays::points(&vertices, &format!("meshes[{path:?}].vertices"), None)?;
        let triangles = arrays::triangles(&faces, &format!("meshes[{path:?}].faces"), positions.len())?;
        let mut obj = Vec::new();
        write_obj(&mut obj, "written by drape's Python scene builder", &[ObjGroup { name: &path, positions: &positions, normals: &[], triangles: &triangles }])
            .map_err(|e| value_error(format!("meshes[{path:?}]: {e}")))?;
        files.push((path, String::from_utf8(obj).expect("OBJ text is ASCII")));
    }
    let files = StoredFiles { files, origin: "built in Python".into() };
    let label = format!("{name}.toml (built in Python)");
    let scene = py.detach(|| plan_scene(&name, &label, &text, &files).and_then(|p| p.build())).map_err(scene_error)?;
    Simulation::new(py, scene, threads)
}

/// builtin_scenes()
/// --
///
/// The built-in scenes: [(name, one-line description)].
#[pyfunction]
pub fn builtin_scenes() -> Vec<(String, String)> {
    builtin::BUILTINS.iter().map(|b| (b.name.to_string(), b.description())).collect()
}

enum Overridden {
    Unreadable,
    Bad(PyErr),
}

/// The scene text with the overrides written into it.
fn overridden(text: &str, overrides: &Bound<'_, PyDict>) -> Result<String, Overridden> {
    let mut table: toml::Table = text.parse().map_err(|_| Overridden::Unreadable)?;
    apply(&mut table, overrides).map_err(Overridden::Bad)?;
    toml::to_string(&table).map_err(|e| Overridden::Bad(value_error(format!("overrides: {e}"))))
}

fn apply(table: &mut toml::Table, overrides: &Bound<'_, PyDict>) -> PyResult<()> {
    for (key, value) in overrides.iter() {
        let path: String = key.extract().map_err(|_| value_error("overrides: expected field paths (str) as keys"))?;
        let value = to_toml(&value, &path)?;
        set(table, &path, value).map_err(|m| value_error(format!("overrides: {path}: {m}")))?;
    }
    Ok(())
}

/// Sets `path` ("cloth[0].stiffness.bend") in `table`, making the tables on
/// the way; a missing array element is an error (`None` removes the field).
fn set(table: &mut toml::Table, path: &str, value: Option<toml::Value>) -> Result<(), String> {
    const EXPECTED: &str = "expected a field path such as cloth[0].mass (names, and one [index] after a list's name)";
    let mut steps = Vec::new();
    for part in path.split('.') {
        let (key, index) = match part.split_once('[') {
            None => (part, None),
            Some((key, rest)) => (key, Some(rest.strip_suffix(']').and_then(|s| s.parse::<usize>().ok()).ok_or(EXPECTED)?)),
        };
        if key.is_empty() || key.contains(']') {
            return Err(EXPECTED.into());
        }
        steps.push((key.to_string(), index));
    }
    let (last, parents) = steps.split_last().ok_or("empty field path")?;
    let mut here = table;
    for (key, index) in parents {
        let entry = here.entry(key.clone()).or_insert_with(|| toml::Value::Table(toml::Table::new()));
        let entry = match (entry, index) {
            (toml::Value::Array(items), Some(i)) => {
                let n = items.len();
                items.get_mut(*i).ok_or_else(|| format!("the scene has {n} {key} entries"))?
            }
            (e, None) => e,
            (_, Some(_)) => return Err(format!("{key} is not a list")),
        };
        here = entry.as_table_mut().ok_or_else(|| format!("{key} is not a table"))?;
    }
    match (last.1, value) {
        (None, Some(v)) => {
            here.insert(last.0.clone(), v);
        }
        (None, None) => {
            here.remove(&last.0);
        }
        (Some(i), v) => {
            let items = here.get_mut(&last.0).and_then(toml::Value::as_array_mut).ok_or_else(|| format!("{} is not a list", last.0))?;
            let n = items.len();
            let slot = items.get_mut(i).ok_or_else(|| format!("the scene has {n} {} entries", last.0))?;
            *slot = v.ok_or("cannot remove a list element")?;
        }
    }
    Ok(())
}

/// A Python value as TOML: bool, int, float, str, lists, tuples, dicts and
/// numpy arrays or scalars (through `tolist`); None is "not given".
fn to_toml(obj: &Bound<'_, PyAny>, path: &str) -> PyResult<Option<toml::Value>> {
    if obj.is_none() {
        return Ok(None);
    }
    if obj.is_instance_of::<PyBool>() {
        return Ok(Some(toml::Value::Boolean(obj.extract()?)));
    }
    if obj.is_instance_of::<PyInt>() {
        let i: i64 = obj.extract().map_err(|_| value_error(format!("{path}: expected an integer that fits 64 bits")))?;
        return Ok(Some(toml::Value::Integer(i)));
    }
    if obj.is_instance_of::<PyFloat>() {
        return Ok(Some(toml::Value::Float(obj.extract()?)));
    }
    if obj.is_instance_of::<PyString>() {
        return Ok(Some(toml::Value::String(obj.extract()?)));
    }
    if let Ok(d) = obj.cast::<PyDict>() {
        let mut t = toml::Table::new();
        for (k, v) in d.iter() {
            let k: String = k.extract().map_err(|_| value_error(format!("{path}: expected str keys")))?;
            if let Some(v) = to_toml(&v, &format!("{path}.{k}"))? {
                t.insert(k, v);
            }
        }
        return Ok(Some(toml::Value::Table(t)));
    }
    if obj.is_instance_of::<PyList>() || obj.is_instance_of::<PyTuple>() {
        let mut items = Vec::new();
        for (i, item) in obj.try_iter()?.enumerate() {
            let item = item?;
            items.push(to_toml(&item, &format!("{path}[{i}]"))?.ok_or_else(|| value_error(format!("{path}[{i}]: None in a list")))?);
        }
        return Ok(Some(toml::Value::Array(items)));
    }
    if obj.hasattr("tolist")? {
        return to_toml(&obj.call_method0("tolist")?, path);
    }
    Err(value_error(format!("{path}: cannot be written in a scene: {}", obj.get_type().name()?)))
}
