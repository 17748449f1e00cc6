//! `drape.Control`: the run-time inputs of a simulation — vertices held by
//! the caller, colliders moved or switched off, marbles on or off — read at
//! every `step` and `frame`, so the scene stays as built.

use crate::arrays;
use crate::errors::value_error;
use drape::collide::Pose;
use drape::{Model, Quat, Vec3};
use pyo3::prelude::*;
use std::collections::{BTreeMap, BTreeSet};

/// The run-time inputs of a Simulation (its `control` attribute).
///
/// hold(vertices, targets): the vertices are carried in a straight line to
/// the targets [m] over the next step() or frame() call, and held there
/// after it, until release(). move_collider(c, translation, rotation): the
/// collider goes to that pose over the next call, its surface moving with
/// the velocity that takes; it stays there until moved again or
/// release_collider(c). A checkpoint holds none of this: a resumed run
/// starts with an empty Control.
/// enable_collider(c, False): the cloth passes through it.
#[pyclass(module = "drape._drape")]
#[derive(Debug, Clone, Default)]
pub struct Control {
    /// Held vertex → where it is at the end of the next call [m].
    pub(crate) held: BTreeMap<u32, Vec3>,
    /// Collider → where it is at the end of the next call.
    pub(crate) poses: BTreeMap<usize, Pose>,
    /// Colliders given back to their scene motion.
    pub(crate) released: BTreeSet<usize>,
    pub(crate) disabled: Vec<usize>,
    /// None: as the scene says.
    pub(crate) marbles: Option<bool>,
    /// Colliders by name, to resolve names given by the caller.
    pub(crate) collider_names: Vec<String>,
    pub(crate) vertex_count: usize,
}

impl Control {
    pub fn for_model(model: &Model) -> Control {
        Control { collider_names: model.colliders().iter().map(|c| c.name().to_string()).collect(), vertex_count: model.vertex_count(), ..Control::default() }
    }

    fn collider(&self, c: &Bound<'_, PyAny>) -> PyResult<usize> {
        let n = self.collider_names.len();
        if let Ok(i) = c.extract::<i64>() {
            return usize::try_from(i).ok().filter(|&i| i < n).ok_or_else(|| value_error(format!("collider: expected an index from 0 to {}, got {i} (the scene has {n} colliders)", n as i64 - 1)));
        }
        let name: String = c.extract().map_err(|_| value_error("collider: expected an index or a name"))?;
        self.collider_names.iter().position(|x| *x == name).ok_or_else(|| value_error(format!("collider: no collider named {name:?} (colliders: {})", self.collider_names.join(", "))))
    }
}

#[pymethods]
impl Control {
    /// Holds `vertices` (int array (k,)) and carries them to `targets`
    /// ((k, 3) float32 [m]) over the next call. Pinned vertices cannot be held.
    fn hold(&mut self, vertices: &Bound<'_, PyAny>, targets: &Bound<'_, PyAny>) -> PyResult<()> {
        let v = arrays::indices(vertices, "vertices", self.vertex_count)?;
        let t = arrays::points(targets, "targets", Some(v.len()))?;
        self.held.extend(v.into_iter().zip(t));
        Ok(())
    }

    /// Lets the given vertices go (all when None); they keep their velocity.
    #[pyo3(signature = (vertices = None))]
    fn release(&mut self, vertices: Option<&Bound<'_, PyAny>>) -> PyResult<()> {
        match vertices {
            None => self.held.clear(),
            Some(v) => {
                for i in arrays::indices(v, "vertices", self.vertex_count)? {
                    self.held.remove(&i);
                }
            }
        }
        Ok(())
    }

    /// The held vertices, in increasing order.
    #[getter]
    fn held(&self) -> Vec<u32> {
        self.held.keys().copied().collect()
    }

    /// Moves collider `collider` (index or name) to `translation` [m] and
    /// `rotation` (a rotation vector in degrees, axis × angle, as in scene
    /// files; default none) over the next call.
    #[pyo3(signature = (collider, translation, rotation = None))]
    fn move_collider(&mut self, collider: &Bound<'_, PyAny>, translation: &Bound<'_, PyAny>, rotation: Option<&Bound<'_, PyAny>>) -> PyResult<()> {
        let i = self.collider(collider)?;
        let t = arrays::vec3(translation, "translation")?;
        let r = match rotation {
            Some(r) => arrays::vec3(r, "rotation")?,
            None => Vec3::ZERO,
        };
        let q = if r == Vec3::ZERO { Quat::IDENTITY } else { Quat::from_axis_angle(r.normalize(), r.length().to_radians()) };
        self.poses.insert(i, Pose::new(t, q));
        self.released.remove(&i);
        Ok(())
    }

    /// Gives collider `collider` back to the motion of the scene (it jumps
    /// to where that motion has it at the next call).
    fn release_collider(&mut self, collider: &Bound<'_, PyAny>) -> PyResult<()> {
        let i = self.collider(collider)?;
        self.poses.remove(&i);
        self.released.insert(i);
        Ok(())
    }

    /// Switches collider `collider` (index or name) on or off.
    fn enable_collider(&mut self, collider: &Bound<'_, PyAny>, enabled: bool) -> PyResult<()> {
        let i = self.collider(collider)?;
        self.disabled.retain(|&d| d != i);
        if !enabled {
            self.disabled.push(i);
        }
        Ok(())
    }

    /// Cloth–cloth collisions: True or False to force them on (with the
    /// scene's settings, or the defaults) or off, None as the scene says.
    #[getter]
    fn get_marbles(&self) -> Option<bool> {
        self.marbles
    }
    #[setter]
    fn set_marbles(&mut self, on: Option<bool>) {
        self.marbles = on;
    }

    fn __repr__(&self) -> String {
        format!("Control(held={} vertices, moved colliders={:?}, disabled colliders={:?}, marbles={:?})", self.held.len(), self.poses.keys().collect::<Vec<_>>(), self.disabled, self.marbles)
    }
}
