//! Signed distance to meshes and generalized winding numbers (`egregium sdf`'s library
//! calls): `signed_distance(mesh, points, sign, exact, beta, threads)` and
//! `winding_number(mesh, points, exact, beta, threads)`, NumPy in and out, the GIL released
//! around the work.

use egregium::implicit::{MeshSdf, Sign, Winding};
use numpy::{IntoPyArray, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::{as_mesh, choice, contiguous, input_error, rows, to_py};

/// Query points from an array-like of shape (n, 3), float64, finite.
fn query_points(obj: &Bound<'_, PyAny>) -> PyResult<Vec<[f64; 3]>> {
    let py = obj.py();
    let a = contiguous(obj, "float64")?;
    let a: numpy::PyReadonlyArrayDyn<'_, f64> = a.extract()?;
    let shape = a.shape();
    if !(shape.len() == 2 && shape[1] == 3 || shape == [0]) {
        return Err(input_error(
            py,
            format!("points must have shape (n, 3), not {shape:?}"),
        ));
    }
    let flat = a.as_slice().map_err(|e| input_error(py, e.to_string()))?;
    if let Some(i) = flat.iter().position(|x| !x.is_finite()) {
        return Err(input_error(
            py,
            format!("point {}: coordinate {} is not finite", i / 3, flat[i]),
        ));
    }
    Ok(flat.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect())
}

/// The winding mode of `exact` and `beta`.
fn winding(py: Python<'_>, exact: bool, beta: f64) -> PyResult<Winding> {
    if exact {
        Ok(Winding::EXACT)
    } else {
        Winding::fast(beta).map_err(|e| input_error(py, e.to_string()))
    }
}

/// The field of `mesh` (a Mesh or a (vertices, faces) pair), built without the GIL.
fn field(mesh: &Bound<'_, PyAny>, sign: Sign) -> PyResult<MeshSdf> {
    let py = mesh.py();
    let m = as_mesh(mesh)?;
    let m = m.get();
    py.detach(|| MeshSdf::from_soup(&m.soup, sign))
        .map_err(|e| to_py(py, e.into()))
}

/// Signed distances, winding numbers, closest points and faces at the points.
#[pyfunction]
#[pyo3(signature = (mesh, points, sign = "winding", exact = false, beta = Winding::DEFAULT_BETA, threads = 0))]
fn signed_distance<'py>(
    py: Python<'py>,
    mesh: &Bound<'py, PyAny>,
    points: &Bound<'py, PyAny>,
    sign: &str,
    exact: bool,
    beta: f64,
    threads: usize,
) -> PyResult<Bound<'py, PyDict>> {
    let w = winding(py, exact, beta)?;
    let sign = choice(
        py,
        "sign",
        sign,
        &[
            ("winding", Sign::Winding(w)),
            ("pseudonormal", Sign::Pseudonormal),
        ],
    )?;
    let pts = query_points(points)?;
    let sdf = field(mesh, sign)?.with_winding(w);
    let q = py
        .detach(|| sdf.query_batch(&pts, threads))
        .map_err(|e| to_py(py, e.into()))?;
    let d = PyDict::new(py);
    d.set_item(
        "distance",
        q.iter()
            .map(|q| q.distance)
            .collect::<Vec<_>>()
            .into_pyarray(py),
    )?;
    d.set_item(
        "winding_number",
        q.iter()
            .map(|q| q.winding_number)
            .collect::<Vec<_>>()
            .into_pyarray(py),
    )?;
    let closest: Vec<[f64; 3]> = q.iter().map(|q| q.closest).collect();
    d.set_item("closest", rows(py, &closest)?)?;
    d.set_item(
        "face",
        q.iter()
            .map(|q| i64::from(sdf.polygon_of(q.face)))
            .collect::<Vec<_>>()
            .into_pyarray(py),
    )?;
    Ok(d)
}

/// Generalized winding numbers at the points.
#[pyfunction]
#[pyo3(signature = (mesh, points, exact = false, beta = Winding::DEFAULT_BETA, threads = 0))]
fn winding_number<'py>(
    py: Python<'py>,
    mesh: &Bound<'py, PyAny>,
    points: &Bound<'py, PyAny>,
    exact: bool,
    beta: f64,
    threads: usize,
) -> PyResult<Bound<'py, numpy::PyArray1<f64>>> {
    let w = winding(py, exact, beta)?;
    let pts = query_points(points)?;
    let sdf = field(mesh, Sign::Winding(w))?;
    let v = py
        .detach(|| sdf.winding_numbers(&pts, w, threads))
        .map_err(|e| to_py(py, e.into()))?;
    Ok(v.into_pyarray(py))
}

/// Adds this module's functions to the extension module.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(signed_distance, m)?)?;
    m.add_function(wrap_pyfunction!(winding_number, m)?)?;
    Ok(())
}
