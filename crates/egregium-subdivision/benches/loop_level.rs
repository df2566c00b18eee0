//! One Loop level (`subdivide`, libigl's weights and default ones) of icospheres of three
//! sizes (fixed, 20·4^k triangles) and of `../shared/meshes/igea_loop1.ply` (1.07 M
//! triangles → 4.3 M) when it is there; two Catmull–Clark levels of a 30 k-quad torus.
//! libigl's `loop` on the same mesh, interleaved with this crate's in one run, is timed by
//! `benches/time_loop_peers.py` (BENCHMARKS.md).

use divan::Bencher;
use egregium_core::PolygonSoup;
use egregium_subdivision::{LoopWeights, Scheme, SubdivideOptions, subdivide};

fn main() {
    divan::main();
}

fn one_level(weights: LoopWeights) -> SubdivideOptions {
    SubdivideOptions {
        levels: 1,
        loop_weights: weights,
        ..Default::default()
    }
}

#[divan::bench(args = [3, 5, 7])]
fn loop_icosphere(b: Bencher, k: u32) {
    let soup = egregium_testkit::icosphere(k, 1.0);
    let opts = one_level(LoopWeights::Loop);
    b.bench_local(|| subdivide(&soup, Scheme::Loop, &opts).unwrap());
}

fn igea() -> Option<PolygonSoup> {
    let path = egregium_testkit::shared_meshes()?.join("igea_loop1.ply");
    Some(egregium_io::read(path).ok()?.soup)
}

#[divan::bench(sample_count = 10, sample_size = 1)]
fn loop_igea_loop1(b: Bencher) {
    let Some(soup) = igea() else { return };
    let opts = one_level(LoopWeights::Warren);
    b.bench_local(|| subdivide(&soup, Scheme::Loop, &opts).unwrap());
}

#[divan::bench(sample_count = 20)]
fn catmull_clark_two_levels_30k_quads(b: Bencher) {
    // a torus of 200 × 150 quads
    let (n, m) = (200u32, 150u32);
    let mut p = Vec::new();
    for j in 0..m {
        for i in 0..n {
            let (u, v) = (
                std::f64::consts::TAU * f64::from(i) / f64::from(n),
                std::f64::consts::TAU * f64::from(j) / f64::from(m),
            );
            p.push([
                (2.0 + v.cos()) * u.cos(),
                (2.0 + v.cos()) * u.sin(),
                v.sin(),
            ]);
        }
    }
    let id = |i: u32, j: u32| (j % m) * n + (i % n);
    let quads: Vec<[u32; 4]> = (0..m)
        .flat_map(|j| (0..n).map(move |i| [id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)]))
        .collect();
    let soup = PolygonSoup::from_polygons(p, &quads);
    let opts = SubdivideOptions {
        levels: 2,
        ..Default::default()
    };
    b.bench_local(|| subdivide(&soup, Scheme::CatmullClark, &opts).unwrap());
}
