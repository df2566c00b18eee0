//! Marching cubes on the quartic torus `R = 1, r = 0.4` sampled on n³ points over
//! `[-1.5, 1.5]³`, field evaluation included (`torus_polygonize`), and on the precomputed
//! grid alone (`torus_marching_cubes`), at three sizes.
//!
//! `cargo bench -p egregium-implicit --bench marching_cubes`. skimage's `marching_cubes` is
//! timed on the same precomputed grid by `bench/implicit_peers.py` (BENCHMARKS.md,
//! "Implicit surfaces").

use divan::Bencher;
use egregium_implicit::{Grid, GridOptions, Torus, marching_cubes, polygonize};

fn main() {
    divan::main();
}

const SIZES: [usize; 3] = [64, 128, 256];
const BOUNDS: [[f64; 3]; 2] = [[-1.5; 3], [1.5; 3]];

#[divan::bench(args = SIZES, sample_count = 10)]
fn torus_polygonize(b: Bencher, n: usize) {
    let t = Torus::new(1.0, 0.4).unwrap();
    b.bench(|| {
        polygonize(
            &t,
            BOUNDS,
            [divan::black_box(n); 3],
            &GridOptions::default(),
        )
        .unwrap()
    });
}

#[divan::bench(args = SIZES, sample_count = 10)]
fn torus_marching_cubes(b: Bencher, n: usize) {
    let t = Torus::new(1.0, 0.4).unwrap();
    let g = Grid::sample(&t, BOUNDS, [n; 3], &GridOptions::default()).unwrap();
    b.bench(|| marching_cubes(divan::black_box(&g)));
}
