//! Wall times of the robust Laplacian and of `spectrum` (k = 10, robust L and M) on one
//! mesh file, median of `RUNS` (default 3), single thread, for BENCHMARKS.md:
//! `cargo run --release -p egregium-geom --example time_spectral -- MESH [RUNS]`.

use std::time::Instant;

use egregium_geom::robust::robust_laplacian_soup;
use egregium_geom::{Multiplicities, RobustOptions, SpectrumOptions, spectrum};

fn median(mut t: Vec<f64>) -> f64 {
    t.sort_by(f64::total_cmp);
    t[t.len() / 2]
}

fn main() {
    let mut args = std::env::args().skip(1);
    let path = args.next().expect("usage: time_spectral MESH [RUNS]");
    let runs: usize = args
        .next()
        .map_or(3, |r| r.parse().expect("RUNS is a number"));
    let soup = egregium_io::read(&path).expect("readable mesh").soup;
    // EGREGIUM_BLOCK overrides the Lanczos block size (to study its effect).
    let mut opts = SpectrumOptions::default();
    if let Some(b) = std::env::var("EGREGIUM_BLOCK")
        .ok()
        .and_then(|b| b.parse().ok())
    {
        opts.block_size = b;
    }
    // EGREGIUM_MULTIPLICITIES=block turns the deflation checks off (the block alone).
    if std::env::var("EGREGIUM_MULTIPLICITIES").is_ok_and(|m| m == "block") {
        opts.multiplicities = Multiplicities::Block;
    }
    let (mut tl, mut ts) = (Vec::new(), Vec::new());
    let mut last = None;
    for _ in 0..runs {
        let t0 = Instant::now();
        let r = robust_laplacian_soup(&soup, &RobustOptions::default()).expect("robust L");
        tl.push(t0.elapsed().as_secs_f64());
        let t1 = Instant::now();
        let s = spectrum(&r.laplacian, &r.mass, 10, &opts).expect("spectrum");
        ts.push(t1.elapsed().as_secs_f64());
        last = Some((r.report, s.values, s.restarts));
    }
    let (report, values, restarts) = last.expect("at least one run");
    println!(
        "{{\"mesh\": {path:?}, \"runs\": {runs}, \"robust_laplacian_s\": {}, \"spectrum_k10_s\": {}, \"flips\": {}, \"restarts\": {restarts}, \"eigenvalues\": {values:?}}}",
        median(tl),
        median(ts),
        report.flips
    );
}
