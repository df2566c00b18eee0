//! Depth maps (egregium-points; as `egregium depth to-points` and `depth from-mesh`).

use egregium::points::{
    BackProjectOptions, Convention, DepthMap, Intrinsics, back_project, depth_from_mesh,
    read_depth as read_depth_file, write_depth as write_depth_file,
};
use numpy::{IntoPyArray, PyArray2, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::{Mesh, as_mesh, choice, contiguous, input_error, rows, to_py};

fn convention(py: Python<'_>, name: &str) -> PyResult<Convention> {
    choice(
        py,
        "convention",
        name,
        &[
            ("opencv", Convention::OpenCv),
            ("opengl", Convention::OpenGl),
        ],
    )
}

fn camera(py: Python<'_>, intrinsics: [f64; 4]) -> PyResult<Intrinsics> {
    let [fx, fy, cx, cy] = intrinsics;
    Intrinsics::new(fx, fy, cx, cy).map_err(|e| to_py(py, e.into()))
}

/// A depth map from a path (read with `scale`) or an (H, W) array of depths.
fn depth_arg(obj: &Bound<'_, PyAny>, scale: f64) -> PyResult<DepthMap> {
    let py = obj.py();
    if let Ok(path) = obj.extract::<std::path::PathBuf>() {
        return py
            .detach(|| read_depth_file(&path, scale))
            .map_err(|e| to_py(py, e.into()));
    }
    let a = contiguous(obj, "float64")?;
    let a: numpy::PyReadonlyArrayDyn<'_, f64> = a.extract()?;
    let shape = a.shape().to_vec();
    let [h, w] = shape[..] else {
        return Err(input_error(
            py,
            format!("depth must have shape (height, width), not {shape:?}"),
        ));
    };
    let values = a.as_slice().map_err(|e| input_error(py, e.to_string()))?;
    DepthMap::new(w, h, values.to_vec()).map_err(|e| to_py(py, e.into()))
}

fn image<'py>(py: Python<'py>, map: DepthMap) -> PyResult<Bound<'py, PyArray2<f64>>> {
    map.depth.into_pyarray(py).reshape([map.height, map.width])
}

/// Reads a depth image as an (H, W) float64 array of `z`.
#[pyfunction]
#[pyo3(signature = (path, scale = 1000.0))]
fn read_depth<'py>(
    py: Python<'py>,
    path: std::path::PathBuf,
    scale: f64,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let map = py
        .detach(|| read_depth_file(&path, scale))
        .map_err(|e| to_py(py, e.into()))?;
    image(py, map)
}

/// Writes an (H, W) depth array as a 16-bit PNG or a float32 `.npy`.
#[pyfunction]
#[pyo3(signature = (path, depth, scale = 1000.0))]
fn write_depth(
    py: Python<'_>,
    path: std::path::PathBuf,
    depth: &Bound<'_, PyAny>,
    scale: f64,
) -> PyResult<()> {
    let map = depth_arg(depth, scale)?;
    py.detach(|| write_depth_file(&path, &map, scale))
        .map_err(|e| to_py(py, e.into()))
}

/// Back-projects a depth map: the cloud of `depth to-points`, or with `mesh` its
/// triangulated pixel grid.
#[pyfunction]
#[pyo3(signature = (depth, intrinsics, scale = 1000.0, truncate = None, convention = "opencv", normals = false, mesh = false, max_jump = 0.05))]
#[allow(clippy::too_many_arguments)] // the CLI's options, one keyword each
fn depth_to_points<'py>(
    py: Python<'py>,
    depth: &Bound<'py, PyAny>,
    intrinsics: [f64; 4],
    scale: f64,
    truncate: Option<f64>,
    convention: &str,
    normals: bool,
    mesh: bool,
    max_jump: f64,
) -> PyResult<Bound<'py, PyAny>> {
    let cam = camera(py, intrinsics)?;
    let opts = BackProjectOptions {
        truncate,
        convention: self::convention(py, convention)?,
    };
    if !(max_jump.is_finite() && max_jump >= 0.0) {
        return Err(input_error(
            py,
            format!("max_jump {max_jump}: must be finite and ≥ 0"),
        ));
    }
    let map = depth_arg(depth, scale)?;
    let grid = py.detach(|| back_project(&map, &cam, &opts));
    let n = normals.then(|| py.detach(|| grid.normals(max_jump)));
    if mesh {
        let mut soup = py.detach(|| grid.triangulate(max_jump));
        if let Some(n) = &n {
            let keep = grid.points.iter().zip(n).filter(|(p, _)| !p[0].is_nan());
            soup.attributes.vertex_normals = Some(keep.map(|(_, n)| *n).collect());
        }
        return Ok(Bound::new(py, Mesh::new(soup, None, Vec::new()))?.into_any());
    }
    let cloud = grid.to_cloud(n.as_deref());
    let d = PyDict::new(py);
    d.set_item("points", rows(py, &cloud.positions)?)?;
    if let Some(n) = &cloud.normals {
        d.set_item("normals", rows(py, n)?)?;
    }
    for f in cloud.fields {
        let ints: Vec<i64> = f.values.iter().map(|&x| x as i64).collect();
        d.set_item(f.name, ints.into_pyarray(py))?;
    }
    Ok(d.into_any())
}

/// The depth map a pinhole camera sees of a mesh, as an (H, W) float64 array.
#[pyfunction]
#[pyo3(signature = (mesh, intrinsics, size, pose = None, convention = "opencv"))]
fn depth_from_mesh_py<'py>(
    py: Python<'py>,
    mesh: &Bound<'py, PyAny>,
    intrinsics: [f64; 4],
    size: (usize, usize),
    pose: Option<&Bound<'py, PyAny>>,
    convention: &str,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let cam = camera(py, intrinsics)?;
    let conv = self::convention(py, convention)?;
    let pose = pose
        .map(|p| -> PyResult<[[f64; 4]; 4]> {
            let a = contiguous(p, "float64")?;
            let a: numpy::PyReadonlyArrayDyn<'_, f64> = a.extract()?;
            if a.shape() != [4, 4] {
                return Err(input_error(
                    py,
                    format!("pose must have shape (4, 4), not {:?}", a.shape()),
                ));
            }
            let v = a.as_slice().map_err(|e| input_error(py, e.to_string()))?;
            Ok(std::array::from_fn(|r| {
                std::array::from_fn(|c| v[4 * r + c])
            }))
        })
        .transpose()?;
    let mesh = as_mesh(mesh)?;
    let m = mesh.get();
    let (w, h) = size;
    let map = py
        .detach(|| depth_from_mesh(&m.soup, &cam, w, h, pose.as_ref(), conv))
        .map_err(|e| to_py(py, e.into()))?;
    image(py, map)
}

/// Adds this module's functions to the extension module.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(read_depth, m)?)?;
    m.add_function(wrap_pyfunction!(write_depth, m)?)?;
    m.add_function(wrap_pyfunction!(depth_to_points, m)?)?;
    m.add_function(wrap_pyfunction!(depth_from_mesh_py, m)?)?;
    Ok(())
}
