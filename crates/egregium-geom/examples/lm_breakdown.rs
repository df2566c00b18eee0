//! Times the steps of the cotangent Laplacian + mixed Voronoi mass on one mesh file:
//! `cargo run --release -p egregium-geom --example lm_breakdown -- MESH [RUNS]`. Each step
//! is timed on a fresh `Geometry` (empty caches); the minimum over the runs is printed.

use std::time::Instant;

use egregium_geom::{MassKind, TriangleMesh};

fn main() {
    let mut args = std::env::args().skip(1);
    let path = args.next().expect("usage: lm_breakdown MESH [RUNS]");
    let runs: usize = args
        .next()
        .map_or(5, |r| r.parse().expect("RUNS is a number"));
    let soup = egregium_io::read(&path).expect("readable mesh").soup;
    let tm = TriangleMesh::from_soup(&soup).expect("mesh builds");
    println!(
        "{path}: {} vertices, {} faces",
        tm.mesh.n_vertices(),
        tm.mesh.n_faces()
    );
    let mut best = [f64::INFINITY; 6];
    for _ in 0..runs {
        let t0 = Instant::now();
        let g = tm.geometry().unwrap();
        let t1 = Instant::now();
        let _ = g.face_areas();
        let t2 = Instant::now();
        let _ = g.edge_cotan_weights();
        let t3 = Instant::now();
        let l = g.cotan_laplacian();
        let t4 = Instant::now();
        let m = g.vertex_areas(MassKind::MixedVoronoi);
        let t5 = Instant::now();
        std::hint::black_box((l.nnz(), m.len()));
        let t = [t0, t1, t2, t3, t4, t5];
        for k in 0..5 {
            best[k] = best[k].min((t[k + 1] - t[k]).as_secs_f64());
        }
        best[5] = best[5].min((t5 - t0).as_secs_f64());
    }
    let names = [
        "Geometry::new",
        "face data",
        "edge weights",
        "assemble L",
        "Voronoi mass",
        "total L + M",
    ];
    for (n, b) in names.iter().zip(best) {
        println!("{n:>14}: {:8.2} ms", 1e3 * b);
    }
}
