//! Subdivision surfaces (egregium-subdivision; as `egregium subdivide`).

use egregium::subdivision::{
    DEFAULT_MAX_FACES, LoopWeights, Positions, Scheme, SubdivideOptions, Summary, subdivide,
};
use pyo3::prelude::*;

use crate::{Mesh, as_mesh, choice, json_to_py, to_py};

/// The mesh refined `levels` times under `scheme`, and the summary of
/// `egregium subdivide --json`.
#[pyfunction]
#[pyo3(signature = (mesh, scheme, levels = 1, limit = false, loop_weights = "loop", max_faces = None))]
fn subdivide_mesh<'py>(
    py: Python<'py>,
    mesh: &Bound<'py, PyAny>,
    scheme: &str,
    levels: u32,
    limit: bool,
    loop_weights: &str,
    max_faces: Option<usize>,
) -> PyResult<(Mesh, Bound<'py, PyAny>)> {
    let scheme = choice(
        py,
        "scheme",
        scheme,
        &[
            ("loop", Scheme::Loop),
            ("catmull-clark", Scheme::CatmullClark),
            ("bilinear", Scheme::Bilinear),
            ("midpoint", Scheme::Midpoint),
            ("sqrt3", Scheme::Sqrt3),
            ("butterfly", Scheme::Butterfly),
            ("doo-sabin", Scheme::DooSabin),
        ],
    )?;
    let loop_weights = choice(
        py,
        "loop_weights",
        loop_weights,
        &[("loop", LoopWeights::Loop), ("warren", LoopWeights::Warren)],
    )?;
    let opts = SubdivideOptions {
        levels,
        loop_weights,
        max_faces: max_faces.unwrap_or(DEFAULT_MAX_FACES),
        positions: if limit {
            Positions::Limit
        } else {
            Positions::Control
        },
    };
    let mesh = as_mesh(mesh)?;
    let (s, summary) = crate::interrupt::on_mesh(py, &mesh, move |m| -> egregium::Result<_> {
        let s = subdivide(&m.soup, scheme, &opts)?;
        let summary = Summary::new(scheme, levels, &m.soup, &s);
        Ok((s, summary))
    })?
    .map_err(|e| to_py(py, e))?;
    Ok((
        Mesh::new(s.soup, None, Vec::new()),
        json_to_py(py, &summary)?,
    ))
}

/// Adds this module's functions to the extension module.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(subdivide_mesh, m)?)?;
    Ok(())
}
