//! The integration tests of egregium-subdivision: libigl's Loop on closed and open meshes,
//! hand-computed Catmull–Clark stencils, creases and corners, bad input, and every
//! OpenSubdiv regression shape of ../shared.

mod catmark;
mod creases;
mod libigl;
mod opensubdiv;
mod robust;

use std::path::PathBuf;

use egregium_core::PolygonSoup;

/// `tests/data/NAME` of this crate.
pub fn data(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests")
        .join("data")
        .join(name)
}

/// Reads a mesh file.
pub fn load(path: &std::path::Path) -> PolygonSoup {
    egregium_io::read(path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .soup
}

/// Diagonal of the bounding box.
pub fn bbox_diagonal(p: &[[f64; 3]]) -> f64 {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for q in p {
        for i in 0..3 {
            lo[i] = lo[i].min(q[i]);
            hi[i] = hi[i].max(q[i]);
        }
    }
    (0..3).map(|i| (hi[i] - lo[i]).powi(2)).sum::<f64>().sqrt()
}

/// Largest coordinate difference between two points.
pub fn dist(a: [f64; 3], b: [f64; 3]) -> f64 {
    (0..3).map(|i| (a[i] - b[i]).abs()).fold(0.0, f64::max)
}
