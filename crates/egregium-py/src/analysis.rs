//! Procrustes superimposition and deformation energies (egregium-shape; as `egregium
//! align` and `egregium energy`).

use egregium::shape::{
    AlignmentSummary, EnergyCounts, EnergyOptions, EnergyTotals, ProcrustesOptions, Reflection,
    Scaling, energies,
};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::points::finite_rows;
use crate::{Mesh, as_mesh, column, json_to_py, rows, to_py};

/// The points of a `Mesh` (its vertices), of a `(vertices, faces)` pair, or of an (n, 3)
/// array.
fn configuration(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Vec<[f64; 3]>> {
    if obj.cast::<Mesh>().is_ok() || obj.cast::<pyo3::types::PyTuple>().is_ok() {
        return Ok(as_mesh(obj)?.get().soup.positions.clone());
    }
    finite_rows::<3>(obj, what)
}

/// Ordinary Procrustes superimposition of `source` onto `target` (as `egregium align
/// --json`), with the aligned source.
#[pyfunction]
#[pyo3(signature = (source, target, scaling = false, reflection = false))]
fn procrustes<'py>(
    py: Python<'py>,
    source: &Bound<'py, PyAny>,
    target: &Bound<'py, PyAny>,
    scaling: bool,
    reflection: bool,
) -> PyResult<Bound<'py, PyAny>> {
    let (a, b) = (
        configuration(source, "source")?,
        configuration(target, "target")?,
    );
    let opts = ProcrustesOptions {
        scaling: if scaling {
            Scaling::Uniform
        } else {
            Scaling::Fixed
        },
        reflection: if reflection {
            Reflection::Allow
        } else {
            Reflection::Forbid
        },
    };
    let (summary, fit) = py
        .detach(|| AlignmentSummary::new(&a, &b, &opts))
        .map_err(|e| to_py(py, e.into()))?;
    let d = json_to_py(py, &summary)?;
    d.set_item("aligned", rows(py, &fit.aligned)?)?;
    Ok(d)
}

/// `energy --json` without the file names, in its order.
#[derive(serde::Serialize)]
struct EnergyReport {
    options: EnergyOptions,
    n_faces: usize,
    dropped_faces: usize,
    totals: EnergyTotals,
    counts: EnergyCounts,
}

/// Bending and stretching energies between two meshes of the same connectivity (as
/// `egregium energy --json`), with the per-face energies as columns.
#[pyfunction]
#[pyo3(signature = (reference, deformed, mu = 1.0, lambda_ = 1.0))]
fn deformation_energies<'py>(
    py: Python<'py>,
    reference: &Bound<'py, PyAny>,
    deformed: &Bound<'py, PyAny>,
    mu: f64,
    lambda_: f64,
) -> PyResult<Bound<'py, PyAny>> {
    let (r, d) = (as_mesh(reference)?, as_mesh(deformed)?);
    let opts = EnergyOptions {
        mu,
        lambda: lambda_,
    };
    let (rm, dm) = (r.get(), d.get());
    let e = py
        .detach(|| energies(&rm.soup, &dm.soup, &opts))
        .map_err(|e| to_py(py, e.into()))?;
    let report = EnergyReport {
        options: opts,
        n_faces: e.faces.len(),
        dropped_faces: e.dropped_faces,
        totals: e.totals,
        counts: e.counts,
    };
    let out = json_to_py(py, &report)?;
    let faces = PyDict::new(py);
    let col = |f: fn(&egregium::shape::FaceEnergy) -> f64| e.faces.iter().map(f).collect();
    let columns: [(&str, Vec<f64>); 13] = [
        ("reference_area", col(|f| f.reference_area)),
        ("deformed_area", col(|f| f.deformed_area)),
        ("trace_g", col(|f| f.trace_g)),
        ("det_g", col(|f| f.det_g)),
        ("log_area_ratio", col(|f| f.log_area_ratio)),
        ("shape_strain", col(|f| f.shape_strain)),
        ("membrane", col(|f| f.membrane)),
        ("area", col(|f| f.area)),
        ("shape", col(|f| f.shape)),
        ("metric", col(|f| f.metric)),
        ("bending_shell", col(|f| f.bending_shell)),
        ("bending_mean", col(|f| f.bending_mean)),
        ("bending_shape_operator", col(|f| f.bending_shape_operator)),
    ];
    for (k, v) in columns {
        faces.set_item(k, column(py, v))?;
    }
    out.set_item("faces", faces)?;
    Ok(out)
}

/// Adds this module's functions to the extension module.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(procrustes, m)?)?;
    m.add_function(wrap_pyfunction!(deformation_energies, m)?)?;
    Ok(())
}
