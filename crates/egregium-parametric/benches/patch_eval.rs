//! Bicubic B-spline evaluation on n × n grids (n = 100, 316, 1000), points and first
//! derivatives (`BSplineSurface::evaluate_grid`), on the peers' surface of
//! `../shared/peers/timings_wave2.py --only patch`: the 8 × 8 net `(i, j, sin i cos j)` with
//! the clamped knots `0 0 0 0 .2 .4 .6 .8 1 1 1 1`. Also pointwise `Surface::derivatives`
//! (second order) and the full `geometry` on a 100 × 100 grid. The peers' numbers, in one
//! run with these, come from `benches/time_patch_peers.py` (BENCHMARKS.md).
//!
//! The teapot (`tests/data/teapot.bpt`, 32 bicubic Bézier patches) tessellated as one welded
//! network at 16, 32 and 64 steps per patch edge, with the exact normals and curvatures
//! (`PatchNetwork::tessellate`) and positions only (`tessellate_with(.., None)`, what a plain
//! OBJ needs); the whole `egregium patches` process is timed by `bench/time_patches.py`.

use divan::Bencher;
use egregium_parametric::{
    BSplineSurface, GridDerivatives, NetworkOptions, PatchNetwork, Surface, VertexAttributes,
    read_bpt_file,
};

fn main() {
    divan::main();
}

/// The peers' benchmark surface.
pub fn peer_surface() -> BSplineSurface {
    let knots = vec![0.0, 0.0, 0.0, 0.0, 0.2, 0.4, 0.6, 0.8, 1.0, 1.0, 1.0, 1.0];
    let ctrl = (0..8)
        .flat_map(|i| {
            (0..8).map(move |j| [i as f64, j as f64, (i as f64).sin() * (j as f64).cos()])
        })
        .collect();
    BSplineSurface::new([3, 3], [8, 8], knots.clone(), knots, ctrl).unwrap()
}

fn grid(n: usize) -> Vec<f64> {
    (0..n).map(|i| i as f64 / (n - 1) as f64).collect()
}

#[divan::bench(args = [100, 316, 1000])]
fn grid_points_and_first_derivatives(b: Bencher, n: usize) {
    let s = peer_surface();
    let u = grid(n);
    let mut out = GridDerivatives::default();
    s.evaluate_grid(&u, &u, &mut out);
    b.bench_local(|| {
        s.evaluate_grid(&u, &u, &mut out);
        divan::black_box(&out);
    });
}

#[divan::bench]
fn pointwise_second_derivatives_100x100(b: Bencher) {
    let s = peer_surface();
    let u = grid(100);
    b.bench_local(|| {
        let mut acc = 0.0;
        for &x in &u {
            for &y in &u {
                acc += s.derivatives(x, y).duv[2];
            }
        }
        divan::black_box(acc)
    });
}

#[divan::bench]
fn pointwise_geometry_100x100(b: Bencher) {
    let s = peer_surface();
    let u = grid(100);
    b.bench_local(|| {
        let mut acc = 0.0;
        for &x in &u {
            for &y in &u {
                acc += s.geometry(x, y).mean;
            }
        }
        divan::black_box(acc)
    });
}

fn teapot() -> PatchNetwork {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/teapot.bpt");
    PatchNetwork::new(read_bpt_file(&path).unwrap(), NetworkOptions::default()).unwrap()
}

#[divan::bench(args = [16, 32, 64])]
fn teapot_tessellation_exact(b: Bencher, steps: usize) {
    let net = teapot();
    b.bench_local(|| divan::black_box(net.tessellate(steps).unwrap()));
}

#[divan::bench(args = [16, 32, 64])]
fn teapot_tessellation_positions(b: Bencher, steps: usize) {
    let net = teapot();
    b.bench_local(|| divan::black_box(net.tessellate_with(steps, VertexAttributes::None).unwrap()));
}
