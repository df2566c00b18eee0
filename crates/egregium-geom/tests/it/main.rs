//! Integration tests of egregium-geom: operator identities, analytic values, agreement with
//! the peers (libigl through `../shared/peers`), bad geometry.

mod analytic;
mod bad;
mod corner_normals;
mod fans;
mod geodesic;
mod gradient;
mod harmonic;
mod identities;
mod operators;
mod peers;
mod principal;
mod robust;
mod spectral;

use std::path::Path;

use egregium_core::PolygonSoup;
use egregium_geom::TriangleMesh;

/// Reads a mesh file into a soup.
pub fn read(path: &Path) -> PolygonSoup {
    egregium_io::read(path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .soup
}

/// The triangle mesh of a file of `tests/data`.
pub fn data_mesh(name: &str) -> TriangleMesh {
    TriangleMesh::from_soup(&read(&egregium_testkit::data(name))).expect("mesh builds")
}

/// The triangle mesh of a file of `../shared/meshes`, if that folder exists.
pub fn shared_mesh(name: &str) -> Option<TriangleMesh> {
    let p = egregium_testkit::shared_meshes()?.join(name);
    p.is_file()
        .then(|| TriangleMesh::from_soup(&read(&p)).expect("mesh builds"))
}

/// The numeric rows of `tests/data/reference/geom/<name>` (a CSV with a header line).
pub fn reference_rows(name: &str) -> Vec<Vec<f64>> {
    let csv = egregium_testkit::data(&format!("reference/geom/{name}"));
    let text = std::fs::read_to_string(&csv).unwrap_or_else(|e| panic!("{csv:?}: {e}"));
    text.lines()
        .skip(1)
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect()
}

pub use egregium_testkit::Rng;

/// Bounding-box diagonal of the positions.
pub fn bbox_diagonal(p: &[[f64; 3]]) -> f64 {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for q in p {
        for k in 0..3 {
            lo[k] = lo[k].min(q[k]);
            hi[k] = hi[k].max(q[k]);
        }
    }
    ((hi[0] - lo[0]).powi(2) + (hi[1] - lo[1]).powi(2) + (hi[2] - lo[2]).powi(2)).sqrt()
}
