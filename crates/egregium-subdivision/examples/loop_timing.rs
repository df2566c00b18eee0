//! Times one Loop level (libigl's weights) of a triangle mesh file: the median of `RUNS`
//! runs, in seconds, as one line `loop_seconds MEDIAN MIN` (for benches/time_loop_peers.py,
//! which interleaves it with libigl's `loop` in one run).
//!
//! `cargo run --release -p egregium-subdivision --example loop_timing -- MESH [RUNS]`

use egregium_subdivision::{LoopWeights, Scheme, SubdivideOptions, subdivide};

fn main() {
    let mut args = std::env::args().skip(1);
    let Some(path) = args.next() else {
        eprintln!("usage: loop_timing MESH [RUNS]");
        std::process::exit(2);
    };
    let runs: usize = args.next().and_then(|r| r.parse().ok()).unwrap_or(5);
    let soup = match egregium_io::read(&path) {
        Ok(l) => l.soup,
        Err(e) => {
            eprintln!("loop_timing: {e}");
            std::process::exit(2);
        }
    };
    let opts = SubdivideOptions {
        levels: 1,
        loop_weights: LoopWeights::Warren,
        ..Default::default()
    };
    let mut times = Vec::new();
    for _ in 0..runs.max(1) {
        let t = std::time::Instant::now();
        let s = subdivide(&soup, Scheme::Loop, &opts);
        times.push(t.elapsed().as_secs_f64());
        match s {
            Ok(s) => assert!(s.soup.n_faces() == 4 * soup.n_faces()),
            Err(e) => {
                eprintln!("loop_timing: {e}");
                std::process::exit(2);
            }
        }
    }
    times.sort_by(f64::total_cmp);
    println!("loop_seconds {} {}", times[times.len() / 2], times[0]);
}
