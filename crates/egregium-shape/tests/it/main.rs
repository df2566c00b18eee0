//! Integration tests of egregium-shape: normalization invariance and agreement with the
//! peers' reference values, Procrustes and Kendall distances.

// matrix formulas read best with explicit indices
#![allow(clippy::needless_range_loop)]

mod energy;
mod normalize;
mod procrustes;
mod symmetry;

use egregium_core::PolygonSoup;

pub use egregium_testkit::Rng;

/// `r · p`.
pub fn rotate(r: &[[f64; 3]; 3], p: [f64; 3]) -> [f64; 3] {
    [0, 1, 2].map(|i| r[i][0] * p[0] + r[i][1] * p[1] + r[i][2] * p[2])
}

/// Euclidean distance.
pub fn dist(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

/// Bounding-box diagonal of all positions.
pub fn bbox_diagonal(p: &[[f64; 3]]) -> f64 {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for q in p {
        for d in 0..3 {
            lo[d] = lo[d].min(q[d]);
            hi[d] = hi[d].max(q[d]);
        }
    }
    dist(lo, hi)
}

/// Reads a mesh of `tests/data`.
pub fn load(name: &str) -> PolygonSoup {
    egregium_io::read(egregium_testkit::data(name))
        .unwrap_or_else(|e| panic!("{name}: {e}"))
        .soup
}

/// A testkit torus bent and stretched so that its principal axes are distinct and no axis
/// has a vanishing third moment (the plain torus is symmetric: every sign is ambiguous).
pub fn bent_torus() -> PolygonSoup {
    let mut s = egregium_testkit::torus(48, 24);
    for p in &mut s.positions {
        let [x, y, z] = *p;
        *p = [
            1.3 * x + 0.1 * y * y,
            0.8 * y + 0.06 * x * x + 0.05 * x * z,
            0.5 * z + 0.03 * x * x + 0.02 * y * z,
        ];
    }
    s
}

/// The soup with vertices renumbered by a random permutation, faces shuffled and each
/// triangle's corners cyclically rotated (which keeps the triangle; polygons with more
/// corners keep their first corner, which fixes their fan triangulation). Returns the soup
/// and `new_index[old]`.
pub fn renumber(s: &PolygonSoup, rng: &mut Rng) -> (PolygonSoup, Vec<usize>) {
    let n = s.n_vertices();
    let mut perm: Vec<usize> = (0..n).collect();
    for i in (1..n).rev() {
        perm.swap(i, rng.below(i + 1));
    }
    // perm[new] = old
    let mut new_of = vec![0usize; n];
    for (new, &old) in perm.iter().enumerate() {
        new_of[old] = new;
    }
    let positions = perm.iter().map(|&old| s.positions[old]).collect();
    let mut faces: Vec<Vec<u32>> = s
        .polygons()
        .map(|p| p.iter().map(|&v| new_of[v as usize] as u32).collect())
        .collect();
    for i in (1..faces.len()).rev() {
        faces.swap(i, rng.below(i + 1));
    }
    for f in &mut faces {
        if f.len() == 3 {
            let k = rng.below(3);
            f.rotate_left(k);
        }
    }
    (PolygonSoup::from_polygons(positions, &faces), new_of)
}
