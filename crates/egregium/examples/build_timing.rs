//! Times the soup → half-edge mesh build of one file: the first, fastest and median of `N`
//! builds in this process, each mesh dropped before the next (as `time_ops` does, so the
//! allocator's handling of the freed ~60 MB shows in the median; the fastest is the build
//! least disturbed). `cargo run --release -p egregium --example build_timing -- FILE [N]`;
//! BENCHMARKS.md runs it in fresh processes, interleaved with the code it compares against.

use std::time::Instant;

use egregium::core::SurfaceMesh;

fn main() {
    let mut args = std::env::args().skip(1);
    let (Some(path), runs) = (args.next(), args.next()) else {
        eprintln!("usage: build_timing FILE [N]");
        std::process::exit(2);
    };
    let runs = runs.and_then(|r| r.parse().ok()).unwrap_or(15usize).max(1);
    let soup = match egregium::io::read(&path) {
        Ok(l) => l.soup,
        Err(e) => {
            eprintln!("build_timing: {e}");
            std::process::exit(2);
        }
    };
    let mut ms = Vec::with_capacity(runs);
    for _ in 0..runs {
        let t = Instant::now();
        let built = SurfaceMesh::from_soup(&soup);
        ms.push(t.elapsed().as_secs_f64() * 1e3);
        if let Err(e) = built {
            eprintln!("build_timing: {e}");
            std::process::exit(2);
        }
    }
    let first = ms[0];
    ms.sort_by(f64::total_cmp);
    println!(
        "{path}: first {first:.1} ms, fastest {:.1} ms, median {:.1} ms of {runs} builds",
        ms[0],
        ms[runs / 2]
    );
}
