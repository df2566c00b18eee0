//! Morphable models (egregium-morph): `morph_build`, `morph_fit`, `morph_sample`,
//! `morph_evaluate`. The model lives in its `.npz` file (which `numpy.load` opens too);
//! these functions read and write it, as the CLI's `egregium morph` commands do.

use std::path::{Path, PathBuf};

use egregium::morph::{
    Align, BuildOptions, Components, FitOptions, MorphableModel, QualityOptions, TrainingSet,
    evaluate,
};
use numpy::{IntoPyArray, PyArray2, PyArray3, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::{Kind, input_error, py_error};

/// Registers the functions on the extension module.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(morph_build, m)?)?;
    m.add_function(wrap_pyfunction!(morph_fit, m)?)?;
    m.add_function(wrap_pyfunction!(morph_sample, m)?)?;
    m.add_function(wrap_pyfunction!(morph_evaluate, m)?)?;
    Ok(())
}

/// The error as a Python exception: `FileError` for files that cannot be read or written
/// (models, meshes, folders), `InputError` for the rest, with the one-line message.
fn to_py(py: Python<'_>, e: egregium::Error) -> PyErr {
    use egregium::morph::Error as M;
    let file = matches!(
        &e,
        egregium::Error::Morph(M::Io { .. })
            | egregium::Error::Morph(M::Mesh(egregium::io::Error::Io { .. }))
            | egregium::Error::Io(egregium::io::Error::Io { .. })
            | egregium::Error::Os(_)
    );
    py_error(
        py,
        if file { Kind::File } else { Kind::Input },
        e.to_string(),
    )
}

fn align(py: Python<'_>, s: &str) -> PyResult<Align> {
    Align::from_name(s).ok_or_else(|| {
        input_error(
            py,
            format!("align must be 'none', 'rigid' or 'similarity', not {s:?}"),
        )
    })
}

/// The mesh files of `inputs`: files as given, folders' mesh files in name order (as the
/// CLI).
fn expand(inputs: &[PathBuf]) -> Result<Vec<PathBuf>, egregium::Error> {
    let mut files = Vec::new();
    for p in inputs {
        if p.is_dir() {
            let mut v: Vec<PathBuf> = std::fs::read_dir(p)?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|f| f.is_file() && egregium::io::Format::from_path(f).is_ok())
                .collect();
            v.sort();
            files.extend(v);
        } else {
            files.push(p.clone());
        }
    }
    Ok(files)
}

fn training_set(inputs: &[PathBuf]) -> Result<TrainingSet, egregium::Error> {
    let files = expand(inputs)?;
    let mut set = TrainingSet::with_capacity(files.len(), 0);
    for f in &files {
        set.push_file(f)?;
        if set.len() == 1 {
            set.reserve(files.len() - 1);
        }
    }
    Ok(set)
}

fn load(path: &Path) -> Result<MorphableModel, egregium::Error> {
    Ok(MorphableModel::load(path)?)
}

/// Builds a model from mesh files (or folders of them) and writes it; returns the CLI's
/// `morph build --json` report.
#[pyfunction]
#[pyo3(signature = (inputs, output, align_method = "none", components = None, variance = None, weights = None))]
fn morph_build<'py>(
    py: Python<'py>,
    inputs: Vec<PathBuf>,
    output: PathBuf,
    align_method: &str,
    components: Option<usize>,
    variance: Option<f64>,
    weights: Option<Vec<f64>>,
) -> PyResult<Bound<'py, PyDict>> {
    let method = align(py, align_method)?;
    let components = match (components, variance) {
        (Some(_), Some(_)) => {
            return Err(input_error(py, "give components or variance, not both"));
        }
        (Some(k), None) => Components::Count(k),
        (None, Some(f)) => Components::Variance(f),
        (None, None) => Components::All,
    };
    let (model, n, nv) = py
        .detach(|| -> Result<_, egregium::Error> {
            let set = training_set(&inputs)?;
            let (n, nv) = (set.len(), set.n_vertices());
            let model = MorphableModel::build(
                set,
                &BuildOptions {
                    align: method,
                    components,
                    weights,
                    ..Default::default()
                },
            )?;
            model.save(&output)?;
            Ok((model, n, nv))
        })
        .map_err(|e| to_py(py, e))?;
    let d = PyDict::new(py);
    d.set_item("n_samples", n)?;
    d.set_item("n_vertices", nv)?;
    d.set_item("n_components", model.n_components())?;
    d.set_item("sigma", model.sigma().to_vec().into_pyarray(py))?;
    d.set_item(
        "explained_variance_ratio",
        model.explained_variance_ratio().to_vec().into_pyarray(py),
    )?;
    d.set_item("compactness", model.compactness().into_pyarray(py))?;
    let a = PyDict::new(py);
    let al = model.alignment();
    a.set_item("method", al.method.name())?;
    a.set_item("iterations", al.iterations)?;
    a.set_item("residual", al.residual)?;
    d.set_item("alignment", a)?;
    Ok(d)
}

/// `(n, 3)` float64 positions from an array-like.
fn positions(obj: &Bound<'_, PyAny>) -> PyResult<Vec<[f64; 3]>> {
    let py = obj.py();
    let kwargs = PyDict::new(py);
    kwargs.set_item("dtype", "float64")?;
    let a = py
        .import("numpy")?
        .call_method("ascontiguousarray", (obj,), Some(&kwargs))?;
    let a: numpy::PyReadonlyArrayDyn<'_, f64> = a.extract()?;
    let shape = a.shape().to_vec();
    if shape.len() != 2 || shape[1] != 3 {
        return Err(input_error(
            py,
            format!("vertices must have shape (n, 3), not {shape:?}"),
        ));
    }
    let flat = a.as_slice().map_err(|e| input_error(py, e.to_string()))?;
    Ok(flat.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect())
}

fn to_n3<'py>(py: Python<'py>, coords: Vec<f64>) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let n = coords.len() / 3;
    coords
        .into_pyarray(py)
        .reshape([n, 3])
        .map_err(|e| input_error(py, e.to_string()))
}

/// Fits a model to vertices `(N, 3)`: `{b, rms_error, mahalanobis, fitted}`.
#[pyfunction]
#[pyo3(signature = (model, vertices, components = None, prior = 0.0))]
fn morph_fit<'py>(
    py: Python<'py>,
    model: PathBuf,
    vertices: &Bound<'py, PyAny>,
    components: Option<usize>,
    prior: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let p = positions(vertices)?;
    let f = py
        .detach(|| -> Result<_, egregium::Error> {
            let m = load(&model)?;
            Ok(m.fit(&p, &FitOptions { components, prior })?)
        })
        .map_err(|e| to_py(py, e))?;
    let d = PyDict::new(py);
    d.set_item("b", f.b.into_pyarray(py))?;
    d.set_item("rms_error", f.rms_error)?;
    d.set_item("mahalanobis", f.mahalanobis)?;
    d.set_item("fitted", to_n3(py, f.fitted)?)?;
    Ok(d)
}

/// Synthesizes one shape from `b` (`(N, 3)`), or `count` random ones (`(count, N, 3)`,
/// with their coefficients `(count, k)`).
#[pyfunction]
#[pyo3(signature = (model, b = None, count = None, seed = 0))]
fn morph_sample<'py>(
    py: Python<'py>,
    model: PathBuf,
    b: Option<Vec<f64>>,
    count: Option<usize>,
    seed: u64,
) -> PyResult<Bound<'py, PyAny>> {
    match (b, count) {
        (Some(b), None) => {
            let s = py
                .detach(|| -> Result<_, egregium::Error> { Ok(load(&model)?.synthesize(&b)?) })
                .map_err(|e| to_py(py, e))?;
            Ok(to_n3(py, s)?.into_any())
        }
        (None, Some(count)) => {
            if count == 0 {
                return Err(input_error(py, "count must be at least 1"));
            }
            let (nv, k, shapes, coefs) = py
                .detach(|| -> Result<_, egregium::Error> {
                    let m = load(&model)?;
                    let (nv, k) = (m.n_vertices(), m.n_components());
                    // the arrays asked for, reserved first: too many samples are an
                    // error, not an abort
                    let too_big = |_| {
                        egregium::morph::Error::Invalid(format!(
                            "{count} samples of {nv} vertices do not fit in memory"
                        ))
                    };
                    let mut shapes = Vec::new();
                    shapes
                        .try_reserve_exact(count.saturating_mul(nv * 3))
                        .map_err(too_big)?;
                    let mut coefs = Vec::new();
                    coefs
                        .try_reserve_exact(count.saturating_mul(k))
                        .map_err(too_big)?;
                    for b in m.random_coefficients_iter(seed).take(count) {
                        shapes.extend(m.synthesize(&b)?);
                        coefs.extend(b);
                    }
                    Ok((nv, k, shapes, coefs))
                })
                .map_err(|e| to_py(py, e))?;
            let shapes: Bound<'py, PyArray3<f64>> = shapes
                .into_pyarray(py)
                .reshape([count, nv, 3])
                .map_err(|e| input_error(py, e.to_string()))?;
            let coefs = coefs
                .into_pyarray(py)
                .reshape([count, k])
                .map_err(|e| input_error(py, e.to_string()))?;
            Ok((shapes, coefs).into_pyobject(py)?.into_any())
        }
        _ => Err(input_error(py, "give b or count (one of them)")),
    }
}

/// Compactness, generalization and specificity of the models of mesh files (as
/// `egregium morph evaluate --json`).
#[pyfunction]
#[pyo3(signature = (inputs, align_method = "none", max_components = None, samples = 100, seed = 0))]
fn morph_evaluate<'py>(
    py: Python<'py>,
    inputs: Vec<PathBuf>,
    align_method: &str,
    max_components: Option<usize>,
    samples: usize,
    seed: u64,
) -> PyResult<Bound<'py, PyDict>> {
    let method = align(py, align_method)?;
    let q = py
        .detach(|| -> Result<_, egregium::Error> {
            let set = training_set(&inputs)?;
            Ok(evaluate(
                &set,
                &QualityOptions {
                    build: BuildOptions {
                        align: method,
                        ..Default::default()
                    },
                    max_components,
                    specificity_samples: samples,
                    seed,
                },
            )?)
        })
        .map_err(|e| to_py(py, e))?;
    let d = PyDict::new(py);
    d.set_item("compactness", q.compactness.into_pyarray(py))?;
    d.set_item("generalization", q.generalization.into_pyarray(py))?;
    d.set_item("specificity", q.specificity.into_pyarray(py))?;
    Ok(d)
}
