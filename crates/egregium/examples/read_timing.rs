//! Times reading one mesh file into a soup (the file read included): the first, fastest and
//! median of `N` reads in this process, each soup dropped before the next.
//! `cargo run --release -p egregium --example read_timing -- FILE [N]`; BENCHMARKS.md runs
//! it in fresh processes, interleaved with the code it compares against.

use std::time::Instant;

fn main() {
    let mut args = std::env::args().skip(1);
    let (Some(path), runs) = (args.next(), args.next()) else {
        eprintln!("usage: read_timing FILE [N]");
        std::process::exit(2);
    };
    let runs = runs.and_then(|r| r.parse().ok()).unwrap_or(15usize).max(1);
    let mut ms = Vec::with_capacity(runs);
    for _ in 0..runs {
        let t = Instant::now();
        let read = egregium::io::read(&path);
        ms.push(t.elapsed().as_secs_f64() * 1e3);
        if let Err(e) = read {
            eprintln!("read_timing: {e}");
            std::process::exit(2);
        }
    }
    let first = ms[0];
    ms.sort_by(f64::total_cmp);
    println!(
        "{path}: first {first:.1} ms, fastest {:.1} ms, median {:.1} ms of {runs} reads",
        ms[0],
        ms[runs / 2]
    );
}
