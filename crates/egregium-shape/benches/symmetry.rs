//! Reflection-symmetry detection: the issue-4 target is under 2 s for 100 k faces.
//!
//! `cargo bench -p egregium-shape --bench symmetry`. The meshes are testkit tori of
//! `n × n/2` quads split into triangles (`n²` triangles, fixed, no randomness), deformed so
//! that `y → −y` is their only mirror symmetry, at three sizes up to 100 k triangles. The
//! default options sample a fixed number of points, so the time grows only with the
//! sampling pass and the kd-tree build beyond small meshes.

use divan::Bencher;
use egregium_shape::{SymmetryOptions, symmetry};

#[path = "common/mirror_torus.rs"]
mod mirror_torus;

use mirror_torus::mirror_torus;

fn main() {
    divan::main();
}

const SIZES: [u32; 3] = [32, 100, 316];

#[divan::bench(args = SIZES, sample_count = 3)]
fn symmetry_default(b: Bencher, n: u32) {
    let s = mirror_torus(n);
    b.bench(|| symmetry(divan::black_box(&s), &SymmetryOptions::default()).unwrap());
}
