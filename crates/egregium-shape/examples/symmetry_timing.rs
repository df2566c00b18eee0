//! Times `symmetry` (default options) on a ~100 k-triangle mirror-symmetric bent torus,
//! printing the minimum of `N` runs (the run least disturbed on a loaded machine) and the
//! plane found. `cargo run --release -p egregium-shape --example symmetry_timing [N]`.

use std::time::Instant;

use egregium_shape::{SymmetryOptions, symmetry};

#[path = "../benches/common/mirror_torus.rs"]
mod mirror_torus;

use mirror_torus::mirror_torus;

fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(5);
    let s = mirror_torus(316);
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
