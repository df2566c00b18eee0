//! Times the phases of `egregium spectrum FILE --k 10` in one process: the mesh build,
//! `Geometry::new`, the cotangent Laplacian, the mixed Voronoi mass and the eigensolve (for
//! A/B comparisons of one phase, e.g. against an older commit built in another worktree).
//!
//! ```sh
//! cargo run --release -p egregium --example spectrum_phases -- FILE [RUNS]
//! ```
//!
//! Prints one line per phase and run on stderr, then λ₁ and the Laplacian's entry count (so
//! two builds can be checked to solve the same problem). With `NO_SPECTRUM` set in the
//! environment the eigensolve is left out.

use std::time::Instant;

use egregium::geom::{MassKind, SpectrumOptions, TriangleMesh, mass_matrix, spectrum};

fn main() {
    let mut args = std::env::args().skip(1);
    let Some(path) = args.next() else {
        eprintln!("usage: spectrum_phases FILE [RUNS]");
        std::process::exit(2);
    };
    let runs: usize = args.next().and_then(|s| s.parse().ok()).unwrap_or(3);
    let soup = match egregium::io::read(&path) {
        Ok(l) => l.soup,
        Err(e) => {
            eprintln!("spectrum_phases: {e}");
            std::process::exit(2);
        }
    };
    let report = |name: &str, s: Instant| {
        eprintln!("{name:12} {:8.1} ms", s.elapsed().as_secs_f64() * 1e3);
    };
    for _ in 0..runs {
        let s = Instant::now();
        let tm = TriangleMesh::from_soup(&soup).expect("a mesh");
        report("mesh", s);
        let s = Instant::now();
        let g = tm.geometry().expect("finite positions");
        report("geometry", s);
        let s = Instant::now();
        let l = g.cotan_laplacian().clone();
        report("laplacian", s);
        let s = Instant::now();
        let m = mass_matrix(&g, MassKind::MixedVoronoi);
        report("mass", s);
        if std::env::var_os("NO_SPECTRUM").is_some() {
            continue;
        }
        let s = Instant::now();
        let sp = spectrum(&l, &m, 10, &SpectrumOptions::default()).expect("a spectrum");
        report("spectrum", s);
        eprintln!("lambda1 {:?} nnz {}", sp.values[1], l.nnz());
    }
}
