//! Times `normalize` (default options) on the benchmark's 1 M-triangle bent torus, printing
//! the minimum and the median of `N` runs per step, so that a loaded machine can still be
//! read (the minimum is the run least disturbed). `cargo run --release -p egregium-shape --example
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
    let (mut norm_s, mut apply_s) = (Vec::with_capacity(n), Vec::with_capacity(n));
    let mut p = s.positions.clone();
    for _ in 0..n.max(1) {
        let t = Instant::now();
        let r = normalize(&s, &o).expect("normalize");
        norm_s.push(t.elapsed().as_secs_f64());
        p.copy_from_slice(&s.positions);
        let t = Instant::now();
        r.apply(&mut p);
        apply_s.push(t.elapsed().as_secs_f64());
    }
    let (nm, nd) = min_median(&mut norm_s);
    let (am, ad) = min_median(&mut apply_s);
    println!(
        "{} triangles: normalize {:.2} ms (median {:.2}), apply {:.2} ms (median {:.2}), \
         min of {} runs",
        s.n_faces(),
        nm * 1e3,
        nd * 1e3,
        am * 1e3,
        ad * 1e3,
        norm_s.len()
    );
}

/// The minimum and the median of some timings.
fn min_median(t: &mut [f64]) -> (f64, f64) {
    t.sort_by(f64::total_cmp);
    (t[0], t[t.len() / 2])
}
