//! Times two Catmull–Clark levels of a 30 k-quad torus (200 × 150 quads → 480 k): the
//! median and minimum of `RUNS` runs in one process, in seconds, as one line
//! `cc_seconds MEDIAN MIN` (for the interleaved before/after runs of BENCHMARKS.md; with
//! `RUNS` = 1 it is the process callgrind counts).
//!
//! `cargo run --release -p egregium-subdivision --example cc_timing -- [RUNS]`

use egregium_subdivision::{Scheme, SubdivideOptions, subdivide};

fn main() {
    let runs: usize = std::env::args()
        .nth(1)
        .and_then(|r| r.parse().ok())
        .unwrap_or(9);
    let soup = egregium_testkit::torus_quads(200, 150);
    let opts = SubdivideOptions {
        levels: 2,
        ..Default::default()
    };
    let mut times = Vec::new();
    for _ in 0..runs.max(1) {
        let t = std::time::Instant::now();
        let s = subdivide(&soup, Scheme::CatmullClark, &opts).expect("a torus subdivides");
        times.push(t.elapsed().as_secs_f64());
        assert_eq!(s.soup.n_faces(), 16 * soup.n_faces());
    }
    times.sort_by(f64::total_cmp);
    println!("cc_seconds {} {}", times[times.len() / 2], times[0]);
}
