//! numpy in and out: read-only views of buffers that the simulation owns,
//! and the checks that arrays from Python pass before they are used.

use crate::errors::value_error;
use glam::Vec3;
use numpy::ndarray::ArrayView2;
use numpy::{PyArray2, PyArrayDescrMethods, PyArrayMethods, PyUntypedArray, PyUntypedArrayMethods, dtype};
use pyo3::prelude::*;

/// A `(len, 3)` float32 numpy array over `data`, read-only, holding
/// `owner` as its base.
///
/// # Safety
/// `owner` owns `data`, and keeps it alive and at the same address for as
/// long as it lives.
pub unsafe fn view<'py>(data: &[Vec3], owner: Bound<'py, PyAny>) -> Bound<'py, PyArray2<f32>> {
    // SAFETY: Vec3 is three packed f32; the array keeps `owner`, and so the buffer, alive.
    let array = unsafe { ArrayView2::from_shape_ptr((data.len(), 3), data.as_ptr() as *const f32) };
    let out = unsafe { PyArray2::borrow_from_array(&array, owner) };
    let _ = out.readwrite().make_nonwriteable();
    out
}

/// "a (5, 2) float64 array", for messages.
fn describe(a: &Bound<'_, PyUntypedArray>) -> String {
    let shape = a.shape().iter().map(|d| d.to_string()).collect::<Vec<_>>().join(", ");
    let comma = if a.ndim() == 1 { "," } else { "" };
    format!(
        "a ({shape}{comma}) {} array",
        a.dtype()
            .str()
            .map(|s| s.to_string())
            .unwrap_or_else(|_| "?".into())
            .trim_start_matches(['<', '>', '=', '|'])
            .replace("f4", "float32")
            .replace("f8", "float64")
            .replace("i4", "int32")
            .replace("i8", "int64")
    )
}

fn untyped<'py>(obj: &Bound<'py, PyAny>, what: &str, expected: &str) -> PyResult<Bound<'py, PyUntypedArray>> {
    obj.cast::<PyUntypedArray>().cloned().map_err(|_| value_error(format!("{what}: expected {expected}, got {}", obj.get_type().name().map(|n| n.to_string()).unwrap_or_default())))
}

/// `(n, 3)` float32 points, every value finite; `n` is checked when given.
pub fn points(obj: &Bound<'_, PyAny>, what: &str, n: Option<usize>) -> PyResult<Vec<Vec3>> {
    let expected = match n {
        Some(n) => format!("a ({n}, 3) float32 numpy array"),
        None => "an (N, 3) float32 numpy array".to_string(),
    };
    let a = untyped(obj, what, &expected)?;
    let py = obj.py();
    if !a.dtype().is_equiv_to(&dtype::<f32>(py)) || a.ndim() != 2 || a.shape()[1] != 3 || n.is_some_and(|n| a.shape()[0] != n) {
        let hint = if a.dtype().is_equiv_to(&dtype::<f64>(py)) { " (convert with .astype(numpy.float32))" } else { "" };
        return Err(value_error(format!("{what}: expected {expected}, got {}{hint}", describe(&a))));
    }
    let a = a.cast::<PyArray2<f32>>()?.readonly();
    let a = a.as_array();
    let mut out = Vec::with_capacity(a.nrows());
    for (i, row) in a.rows().into_iter().enumerate() {
        let p = Vec3::new(row[0], row[1], row[2]);
        if !p.is_finite() {
            return Err(value_error(format!("{what}[{i}]: expected finite numbers, got [{}, {}, {}]", p.x, p.y, p.z)));
        }
        out.push(p);
    }
    Ok(out)
}

/// `(f, 3)` int32 or int64 triangles, each index below `vertices`.
pub fn triangles(obj: &Bound<'_, PyAny>, what: &str, vertices: usize) -> PyResult<Vec<[u32; 3]>> {
    let expected = "an (F, 3) int32 numpy array";
    let a = untyped(obj, what, expected)?;
    let py = obj.py();
    if a.ndim() != 2 || a.shape()[1] != 3 {
        return Err(value_error(format!("{what}: expected {expected}, got {}", describe(&a))));
    }
    let rows: Vec<[i64; 3]> = if a.dtype().is_equiv_to(&dtype::<i32>(py)) {
        let a = a.cast::<PyArray2<i32>>()?.readonly();
        a.as_array().rows().into_iter().map(|r| [r[0] as i64, r[1] as i64, r[2] as i64]).collect()
    } else if a.dtype().is_equiv_to(&dtype::<i64>(py)) {
        let a = a.cast::<PyArray2<i64>>()?.readonly();
        a.as_array().rows().into_iter().map(|r| [r[0], r[1], r[2]]).collect()
    } else {
        return Err(value_error(format!("{what}: expected {expected}, got {}", describe(&a))));
    };
    rows.iter()
        .enumerate()
        .map(|(i, r)| {
            let mut t = [0u32; 3];
            for (k, &index) in r.iter().enumerate() {
                if index < 0 || index as u64 >= vertices as u64 {
                    return Err(value_error(format!("{what}[{i}][{k}]: expected a vertex index from 0 to {}, got {index}", vertices as i64 - 1)));
                }
                t[k] = index as u32;
            }
            Ok(t)
        })
        .collect()
}

/// Vertex indices: a 1-d integer array or a sequence of ints, each below `n`.
pub fn indices(obj: &Bound<'_, PyAny>, what: &str, n: usize) -> PyResult<Vec<u32>> {
    let values: Vec<i64> = match obj.cast::<PyUntypedArray>() {
        Ok(a) if a.ndim() == 1 => obj.call_method0("tolist")?.extract().map_err(|_| value_error(format!("{what}: expected integer vertex indices, got {}", describe(a))))?,
        Ok(a) => return Err(value_error(format!("{what}: expected a 1-d array of vertex indices, got {}", describe(a)))),
        Err(_) => obj.extract().map_err(|_| value_error(format!("{what}: expected a sequence of vertex indices")))?,
    };
    values
        .iter()
        .enumerate()
        .map(|(i, &v)| if v < 0 || v as u64 >= n as u64 { Err(value_error(format!("{what}[{i}]: expected a vertex index from 0 to {}, got {v}", n as i64 - 1))) } else { Ok(v as u32) })
        .collect()
}

/// A 3-vector from any sequence of three finite numbers.
pub fn vec3(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Vec3> {
    let v: Vec<f32> = match obj.cast::<PyUntypedArray>() {
        Ok(_) => obj.call_method0("tolist")?.extract(),
        Err(_) => obj.extract(),
    }
    .map_err(|_| value_error(format!("{what}: expected three numbers [x, y, z]")))?;
    match v[..] {
        [x, y, z] if x.is_finite() && y.is_finite() && z.is_finite() => Ok(Vec3::new(x, y, z)),
        [_, _, _] => Err(value_error(format!("{what}: expected finite numbers, got {v:?}"))),
        _ => Err(value_error(format!("{what}: expected three numbers [x, y, z], got {}", v.len()))),
    }
}
