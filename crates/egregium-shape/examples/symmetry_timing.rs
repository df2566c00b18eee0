//! Times `symmetry` (default options) on a ~100 k-triangle mirror-symmetric bent torus,
//! printing the minimum of `N` runs (the run least disturbed on a loaded machine) and the
//! plane found. `cargo run --release -p egregium-shape --example symmetry_timing [N]`.

use std::time::Instant;

use egregium_shape::{SymmetryOptions, symmetry};

fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(5);
    let mut s = egregium_testkit::torus(316, 158);
    for p in &mut s.positions {
        let [x, y, z] = *p;
        *p = [
            1.3 * x + 0.12 * x * x + 0.2 * z,
            0.8 * y * (1.0 + 0.1 * x),
            0.6 * z + 0.05 * x * x + 0.1 * x * z + 0.05 * y * y,
        ];
    }
    let mut best = f64::INFINITY;
    let mut last = None;
    for _ in 0..n {
        let t = Instant::now();
        let r = symmetry(&s, &SymmetryOptions::default()).expect("symmetry");
        best = best.min(t.elapsed().as_secs_f64());
        last = Some(r);
    }
    let r = last.expect("at least one run");
    println!(
        "{} triangles: symmetry {:.1} ms (min of {n}); best plane n = {:?}, d = {:.3e}, score {:.4}",
        s.n_faces(),
        best * 1e3,
        r.planes[0].plane.normal,
        r.planes[0].plane.offset,
        r.planes[0].score
    );
}
