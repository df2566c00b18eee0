//! Integration tests of egregium-morph: agreement with scikit-learn on the SIMPOP faces,
//! exact fits and synthesis, alignment invariance, weights, storage, quality curves.

// matrix formulas read best with explicit indices
#![allow(clippy::needless_range_loop)]

mod build;
mod quality;
mod storage;

use std::path::PathBuf;

use egregium_morph::TrainingSet;
pub use egregium_testkit::Rng;

/// The SIMPOP face files, sorted, or `None` (with a SKIPPED line) without ../shared.
pub fn simpop_files() -> Option<Vec<PathBuf>> {
    let dir = egregium_testkit::shared_data()?.join("morph/simpop_faces");
    let mut v: Vec<PathBuf> = std::fs::read_dir(&dir)
        .ok()?
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "obj"))
        .collect();
    v.sort();
    assert_eq!(v.len(), 45, "{}", dir.display());
    Some(v)
}

/// The first `n` SIMPOP faces as a training set.
pub fn simpop(n: usize) -> Option<TrainingSet> {
    let files = simpop_files()?;
    let mut set = TrainingSet::with_capacity(n, 7160);
    for f in &files[..n] {
        set.push_file(f).unwrap();
    }
    Some(set)
}

/// A small synthetic set on a 6×6 grid: n shapes = a fixed random surface + random
/// combinations of 5 smooth deformations + noise, so that the PCA has 5 strong modes.
pub fn synthetic(n: usize, seed: u64) -> TrainingSet {
    let grid = egregium_testkit::grid(5, 5);
    let mut rng = Rng(seed);
    let nv = grid.positions.len();
    let base: Vec<[f64; 3]> = grid
        .positions
        .iter()
        .map(|p| [p[0], p[1], 0.3 * rng.uniform()])
        .collect();
    let mut set = TrainingSet::with_capacity(n, nv);
    for i in 0..n {
        let c: Vec<f64> = (0..5).map(|j| rng.normal() / (1.0 + j as f64)).collect();
        let positions: Vec<[f64; 3]> = base
            .iter()
            .map(|p| {
                let (x, y) = (p[0], p[1]);
                let dz = c[0] * x * y + c[1] * (x * x - y) + c[2] * (3.0 * y).sin();
                let dx = c[3] * y * y;
                let dy = c[4] * x;
                [
                    p[0] + dx + 1e-3 * rng.normal(),
                    p[1] + dy + 1e-3 * rng.normal(),
                    p[2] + dz + 1e-3 * rng.normal(),
                ]
            })
            .collect();
        let mut soup = grid.clone();
        soup.positions = positions;
        set.push(&format!("synthetic {i}"), &soup).unwrap();
    }
    set
}

/// `s R p + t`.
pub fn similarity(r: &[[f64; 3]; 3], s: f64, t: [f64; 3], p: [f64; 3]) -> [f64; 3] {
    [0, 1, 2].map(|i| s * (r[i][0] * p[0] + r[i][1] * p[1] + r[i][2] * p[2]) + t[i])
}

/// Largest relative difference `|a − b| / |b|`.
pub fn max_rel(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs() / y.abs())
        .fold(0.0, f64::max)
}

/// The positions of interleaved coordinates.
pub fn positions(c: &[f64]) -> Vec<[f64; 3]> {
    c.chunks_exact(3).map(|p| [p[0], p[1], p[2]]).collect()
}

/// RMS radius of interleaved coordinates about their centroid.
pub fn rms_radius(c: &[f64]) -> f64 {
    let n = (c.len() / 3) as f64;
    let mut m = [0.0; 3];
    for p in c.chunks_exact(3) {
        for k in 0..3 {
            m[k] += p[k] / n;
        }
    }
    let s: f64 = c
        .chunks_exact(3)
        .map(|p| (0..3).map(|k| (p[k] - m[k]).powi(2)).sum::<f64>())
        .sum();
    (s / n).sqrt()
}
