//! Reflection-symmetry detection: the issue-4 target is under 2 s for 100 k faces.
//!
//! `cargo bench -p egregium-shape --bench symmetry`. The meshes are testkit tori of
//! `n × n/2` quads split into triangles (`n²` triangles, fixed, no randomness), deformed so
//! that `y → −y` is their only mirror symmetry, at three sizes up to 100 k triangles. The
//! default options sample a fixed number of points, so the time grows only with the
//! sampling pass and the kd-tree build beyond small meshes.

use divan::Bencher;
use egregium_core::PolygonSoup;
use egregium_shape::{SymmetryOptions, symmetry};

fn main() {
    divan::main();
}

/// A torus of `n²` triangles, mirror symmetric in y only.
fn mesh(n: u32) -> PolygonSoup {
    let mut s = egregium_testkit::torus(n, n / 2);
    for p in &mut s.positions {
        let [x, y, z] = *p;
        *p = [
            1.3 * x + 0.12 * x * x + 0.2 * z,
            0.8 * y * (1.0 + 0.1 * x),
            0.6 * z + 0.05 * x * x + 0.1 * x * z + 0.05 * y * y,
        ];
    }
    s
}

const SIZES: [u32; 3] = [32, 100, 316];

#[divan::bench(args = SIZES, sample_count = 3)]
fn symmetry_default(b: Bencher, n: u32) {
    let s = mesh(n);
    b.bench(|| symmetry(divan::black_box(&s), &SymmetryOptions::default()).unwrap());
}
