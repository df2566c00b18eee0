//! Times `normalize` (default options) on the benchmark's 1 M-triangle bent torus, printing
//! the minimum of `N` runs per step, so that a loaded machine can still be read (the
//! minimum is the run least disturbed). `cargo run --release -p egregium-shape --example
//! normalize_timing [N]`.

use std::time::Instant;

use egregium_shape::{NormalizeOptions, normalize};

fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(20);
    let mut s = egregium_testkit::torus(1000, 500);
    for p in &mut s.positions {
        let [x, y, z] = *p;
        *p = [
            1.3 * x + 0.1 * y * y,
            0.8 * y + 0.06 * x * x + 0.05 * x * z,
            0.5 * z + 0.03 * x * x + 0.02 * y * z,
        ];
    }
    let o = NormalizeOptions::default();
    let mut best = f64::INFINITY;
    let mut best_apply = f64::INFINITY;
    let mut p = s.positions.clone();
    for _ in 0..n {
        let t = Instant::now();
        let r = normalize(&s, &o).expect("normalize");
        best = best.min(t.elapsed().as_secs_f64());
        p.copy_from_slice(&s.positions);
        let t = Instant::now();
        r.apply(&mut p);
        best_apply = best_apply.min(t.elapsed().as_secs_f64());
    }
    println!(
        "{} triangles: normalize {:.2} ms, apply {:.2} ms (min of {n})",
        s.n_faces(),
        best * 1e3,
        best_apply * 1e3
    );
}
