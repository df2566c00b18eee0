//! Times the spatial indices on files the peers' script (`bench/spatial_peers.py`) also
//! feeds to scipy, libigl and Embree, and writes the results for it to compare.
//!
//! ```sh
//! spatial_timing knn POINTS.f64 QUERIES.f64 K RUNS OUT.u32     # k-d tree, k nearest
//! spatial_timing closest MESH QUERIES.f64 RUNS OUT.f64         # BVH closest points
//! spatial_timing rays MESH RAYS.f64 RUNS OUT.f64               # BVH first hits
//! ```
//!
//! Inputs are raw little-endian f64: points and queries 3 per row, rays 6 (origin,
//! direction). Prints one JSON line: the build and query `[wall, cpu]` seconds of each run. Writes the
//! last run's results: the k indices per query (u32), the squared distances (f64), or the
//! first hits' `t` (f64, `inf` for a miss).

use std::time::Instant;

use egregium_spatial::{KdTree, Ray, TriangleBvh};

fn read_f64(path: &str, per_row: usize) -> Vec<Vec<f64>> {
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let v: Vec<f64> = bytes
        .chunks_exact(8)
        .map(|c| f64::from_le_bytes(c.try_into().expect("8 bytes")))
        .collect();
    v.chunks_exact(per_row).map(|c| c.to_vec()).collect()
}

fn triples(path: &str) -> Vec<[f64; 3]> {
    read_f64(path, 3)
        .iter()
        .map(|r| [r[0], r[1], r[2]])
        .collect()
}

fn mesh(path: &str) -> (Vec<[f64; 3]>, Vec<[u32; 3]>) {
    let loaded = egregium_io::read(path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let (t, _) = loaded.soup.fan_triangles();
    (loaded.soup.positions, t)
}

/// This thread's CPU time in seconds (`/proc/thread-self/schedstat`, nanoseconds on a
/// CPU), 0 where that file does not exist: on a loaded machine it counts the time this
/// process ran, not the time it waited.
fn cpu() -> f64 {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|s| s.split_whitespace().next()?.parse::<f64>().ok())
        .map_or(0.0, |ns| ns * 1e-9)
}

/// A stopwatch of wall and CPU time.
struct Watch(Instant, f64);

impl Watch {
    fn start() -> Self {
        Watch(Instant::now(), cpu())
    }

    /// `[wall, cpu]` seconds since the start.
    fn stop(&self) -> [f64; 2] {
        [self.0.elapsed().as_secs_f64(), cpu() - self.1]
    }
}

fn write(path: &str, bytes: Vec<u8>) {
    std::fs::write(path, bytes).unwrap_or_else(|e| panic!("{path}: {e}"));
}

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let usage = "usage: spatial_timing knn|closest|rays ... (see the source)";
    let mode = a.get(1).expect(usage).as_str();
    let (mut build, mut query) = (Vec::new(), Vec::new());
    match mode {
        "knn" => {
            let points = triples(&a[2]);
            let queries = triples(&a[3]);
            let k: usize = a[4].parse().expect("K");
            let runs: usize = a[5].parse().expect("RUNS");
            let mut last = None;
            for _ in 0..runs {
                let t = Watch::start();
                let tree = KdTree::new(&points).expect("finite points");
                build.push(t.stop());
                let t = Watch::start();
                let b = tree.k_nearest_batch(&queries, k).expect("finite queries");
                query.push(t.stop());
                last = Some(b);
            }
            let b = last.expect("RUNS ≥ 1");
            write(
                &a[6],
                b.indices.iter().flat_map(|i| i.to_le_bytes()).collect(),
            );
        }
        "closest" => {
            let (p, tris) = mesh(&a[2]);
            let queries = triples(&a[3]);
            let runs: usize = a[4].parse().expect("RUNS");
            let mut d = Vec::new();
            for _ in 0..runs {
                let t = Watch::start();
                let bvh = TriangleBvh::new(&p, &tris).expect("a valid mesh");
                build.push(t.stop());
                let t = Watch::start();
                d = queries
                    .iter()
                    .map(|&q| bvh.distance_squared(q))
                    .collect::<Vec<f64>>();
                query.push(t.stop());
            }
            write(&a[5], d.iter().flat_map(|x| x.to_le_bytes()).collect());
        }
        "rays" => {
            let (p, tris) = mesh(&a[2]);
            let rays: Vec<Ray> = read_f64(&a[3], 6)
                .iter()
                .map(|r| Ray::new([r[0], r[1], r[2]], [r[3], r[4], r[5]]).expect("a ray"))
                .collect();
            let runs: usize = a[4].parse().expect("RUNS");
            let mut ts = Vec::new();
            for _ in 0..runs {
                let t = Watch::start();
                let bvh = TriangleBvh::new(&p, &tris).expect("a valid mesh");
                build.push(t.stop());
                let t = Watch::start();
                ts = rays
                    .iter()
                    .map(|r| bvh.first_hit(r).map_or(f64::INFINITY, |h| h.t))
                    .collect::<Vec<f64>>();
                query.push(t.stop());
            }
            write(&a[4 + 1], ts.iter().flat_map(|x| x.to_le_bytes()).collect());
        }
        _ => panic!("{usage}"),
    }
    println!("{{\"build\": {build:?}, \"query\": {query:?}}}");
}
