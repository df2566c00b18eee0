//! The spatial indices at three sizes, fixed seeds: k-d tree build, 10 nearest and radius
//! queries over uniform random points; triangle BVH build, closest points and first ray
//! hits and fast winding numbers (β = 2) on testkit tori (n² triangles).
//!
//! `cargo bench -p egregium-spatial --bench spatial`. Each query benchmark runs a batch
//! of 10 000 queries per iteration, so per-query time is the reported time / 10 000.
//! The peers (scipy's cKDTree, libigl, Embree) are timed on the same data by
//! `bench/spatial_peers.py` (BENCHMARKS.md, "Spatial indices").

use divan::Bencher;
use egregium_core::rng::SplitMix64;
use egregium_spatial::{KdTree, Ray, TriangleBvh};

fn main() {
    divan::main();
}

const POINTS: [usize; 3] = [10_000, 100_000, 1_000_000];
const TORI: [u32; 3] = [100, 316, 1000];
const QUERIES: usize = 10_000;

fn cloud(n: usize, seed: u64) -> Vec<[f64; 3]> {
    let mut g = SplitMix64::new(seed);
    (0..n)
        .map(|_| [g.uniform(), g.uniform(), g.uniform()])
        .collect()
}

#[divan::bench(args = POINTS, sample_count = 5)]
fn kdtree_build(b: Bencher, n: usize) {
    let p = cloud(n, 1);
    b.bench(|| KdTree::new(divan::black_box(&p)).unwrap());
}

#[divan::bench(args = POINTS, sample_count = 10)]
fn kdtree_knn10(b: Bencher, n: usize) {
    let tree = KdTree::new(&cloud(n, 1)).unwrap();
    let q = cloud(QUERIES, 2);
    b.bench(|| tree.k_nearest_batch(divan::black_box(&q), 10).unwrap());
}

#[divan::bench(args = POINTS, sample_count = 10)]
fn kdtree_radius_30(b: Bencher, n: usize) {
    // the radius holding 30 points on average: (4/3)π r³ n = 30
    let tree = KdTree::new(&cloud(n, 1)).unwrap();
    let q = cloud(QUERIES, 2);
    let r = (30.0 / (n as f64 * 4.0 / 3.0 * std::f64::consts::PI)).cbrt();
    let mut out = Vec::new();
    b.bench_local(|| {
        let mut total = 0;
        for &x in &q {
            tree.within_radius_into(x, r, &mut out);
            total += out.len();
        }
        total
    });
}

fn torus(n: u32) -> (Vec<[f64; 3]>, Vec<[u32; 3]>) {
    let s = egregium_testkit::torus(n, n / 2);
    let (t, _) = s.fan_triangles();
    (s.positions, t)
}

#[divan::bench(args = TORI, sample_count = 5)]
fn bvh_build(b: Bencher, n: u32) {
    let (p, t) = torus(n);
    b.bench(|| TriangleBvh::new(divan::black_box(&p), &t).unwrap());
}

#[divan::bench(args = TORI, sample_count = 10)]
fn bvh_closest_point(b: Bencher, n: u32) {
    let (p, t) = torus(n);
    let bvh = TriangleBvh::new(&p, &t).unwrap();
    // queries in the torus's box, [-3, 3]² × [-1, 1]
    let q: Vec<[f64; 3]> = cloud(QUERIES, 3)
        .iter()
        .map(|c| [6.0 * c[0] - 3.0, 6.0 * c[1] - 3.0, 2.0 * c[2] - 1.0])
        .collect();
    b.bench(|| {
        q.iter()
            .map(|&x| bvh.closest_point(x).unwrap().distance_squared)
            .sum::<f64>()
    });
}

#[divan::bench(args = TORI, sample_count = 10)]
fn bvh_first_hit(b: Bencher, n: u32) {
    let (p, t) = torus(n);
    let bvh = TriangleBvh::new(&p, &t).unwrap();
    // rays from a sphere of radius 6 towards random points of the torus's box
    let mut g = SplitMix64::new(4);
    let rays: Vec<Ray> = (0..QUERIES)
        .map(|_| {
            let o = [6.0 * g.uniform() - 3.0, 6.0 * g.uniform() - 3.0, 5.0];
            let to = [4.0 * g.uniform() - 2.0, 4.0 * g.uniform() - 2.0, 0.0];
            Ray::new(o, [to[0] - o[0], to[1] - o[1], to[2] - o[2]]).unwrap()
        })
        .collect();
    b.bench(|| {
        rays.iter()
            .filter_map(|r| bvh.first_hit(r))
            .map(|h| h.t)
            .sum::<f64>()
    });
}

#[divan::bench(args = TORI, sample_count = 10)]
fn bvh_fast_winding_number(b: Bencher, n: u32) {
    let (p, t) = torus(n);
    let bvh = TriangleBvh::new(&p, &t).unwrap();
    // the closest-point queries; the expansions built before timing
    let q: Vec<[f64; 3]> = cloud(QUERIES, 3)
        .iter()
        .map(|c| [6.0 * c[0] - 3.0, 6.0 * c[1] - 3.0, 2.0 * c[2] - 1.0])
        .collect();
    let _ = bvh.winding_number(q[0]);
    b.bench(|| {
        q.iter()
            .map(|&x| bvh.winding_number(x).unwrap())
            .sum::<f64>()
    });
}
