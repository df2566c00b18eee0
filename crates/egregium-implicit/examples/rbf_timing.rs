//! Times an RBF fit of N random centres (cubic kernel, linear polynomial) and 10 000
//! evaluations: `cargo run --release -p egregium-implicit --example rbf_timing -- 4000`.

use egregium_implicit::{Implicit, Rbf, RbfKernel, RbfOptions};

fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(4000);
    let mut rng = egregium_core::rng::SplitMix64::new(16);
    let mut p = || [rng.uniform(), rng.uniform(), rng.uniform()];
    let centres: Vec<[f64; 3]> = (0..n).map(|_| p()).collect();
    let queries: Vec<[f64; 3]> = (0..10_000).map(|_| p()).collect();
    let f = |c: &[f64; 3]| (3.0 * c[0]).sin() + c[1] * c[1] - 0.5 * c[2];
    let values: Vec<f64> = centres.iter().map(f).collect();
    let opts = RbfOptions {
        kernel: RbfKernel::Cubic,
        ..RbfOptions::default()
    };
    for _ in 0..3 {
        let t = std::time::Instant::now();
        let s = Rbf::fit(&centres, &values, &opts).expect("fit");
        let fit = t.elapsed().as_secs_f64();
        let t = std::time::Instant::now();
        let sum: f64 = queries.iter().map(|q| s.value(*q)).sum();
        let eval = t.elapsed().as_secs_f64();
        println!("{n} centres: fit {fit:.3} s, 10000 evaluations {eval:.3} s (checksum {sum:.6})");
    }
}
