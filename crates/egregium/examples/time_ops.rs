//! Times egregium's foundation operations on mesh files, for `bench/peers.py`, which runs the
//! peers on the same files in the same session and writes the ratios to BENCHMARKS.md.
//!
//! `cargo run --release -p egregium --example time_ops -- [--runs N] FILE...` prints one JSON
//! object per file: median and minimum seconds of each operation, single thread.

use std::time::Instant;

use egregium::core::diagnosis::diagnose;
use egregium::core::surface_mesh::SurfaceMesh;

fn time<T>(runs: usize, mut f: impl FnMut() -> T) -> (f64, f64) {
    let mut t: Vec<f64> = (0..runs)
        .map(|_| {
            let s = Instant::now();
            std::hint::black_box(f());
            s.elapsed().as_secs_f64()
        })
        .collect();
    t.sort_by(f64::total_cmp);
    (t[t.len() / 2], t[0])
}

/// The heat-method precomputation with the default (robust) Laplacian: Geometry, the
/// intrinsic Delaunay cover, its L and M, the factorizations; and one query from
/// vertex 0: the comparison with potpourri3d's `MeshHeatMethodDistanceSolver`.
fn time_geodesic(
    tm: &egregium_geom::TriangleMesh,
    runs: usize,
    ops: &mut Vec<(&'static str, f64, f64)>,
) {
    use egregium_geom::{HeatGeodesics, HeatOptions};
    let opts = HeatOptions::default();
    let precompute = || {
        let g = tm.geometry().ok()?;
        HeatGeodesics::new(&g, &opts).ok()
    };
    let (m, lo) = time(runs, precompute);
    ops.push(("geodesic_heat_precompute", m, lo));
    if let Some(solver) = precompute() {
        let src = [egregium::core::VertexId(0)];
        let (m, lo) = time(runs, || solver.distance(&src).map(|d| d.len()));
        ops.push(("geodesic_heat_query", m, lo));
    }
}

fn main() {
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    let mut runs = 5;
    if let Some(i) = args.iter().position(|a| a == "--runs") {
        runs = args
            .get(i + 1)
            .and_then(|s| s.parse().ok())
            .unwrap_or(5)
            .max(1);
        args.drain(i..(i + 2).min(args.len()));
    }
    for path in &args {
        let bytes = std::fs::metadata(path).map(|m| m.len()).unwrap_or(0);
        let soup = match egregium::io::read(path) {
            Ok(l) => l.soup,
            Err(e) => {
                eprintln!("time_ops: {e}");
                std::process::exit(2);
            }
        };
        let mut ops = Vec::new();
        let (m, lo) = time(runs, || egregium::io::read(path).map(|l| l.soup.n_faces()));
        ops.push(("read", m, lo));
        let (m, lo) = time(runs, || {
            SurfaceMesh::from_soup(&soup).map(|(h, _)| h.n_halfedges())
        });
        ops.push(("halfedge_build", m, lo));
        let (m, lo) = time(runs, || diagnose(&soup));
        ops.push(("diagnose", m, lo));
        // All curvatures with principal directions and classes, from the soup (half-edge
        // build included): the comparison with libigl's `principal_curvature`.
        let (m, lo) = time(runs, || {
            egregium_geom::soup_curvatures(&soup).map(|c| c.principal.k1.len())
        });
        ops.push(("curvatures_all", m, lo));
        if let Ok(tm) = egregium_geom::TriangleMesh::from_soup(&soup) {
            let (m, lo) = time(runs, || {
                tm.geometry()
                    .map(|g| egregium_geom::principal_curvatures(&g).k1.len())
            });
            ops.push(("principal_curvatures", m, lo));
        }
        let (mesh, _) = SurfaceMesh::from_soup(&soup).expect("built above");
        if let Ok(tm) = egregium_geom::TriangleMesh::from_soup(&soup) {
            time_geodesic(&tm, runs, &mut ops);
        }
        let ops_json: Vec<String> = ops
            .iter()
            .map(|(n, m, lo)| format!("\"{n}\": {{\"median_s\": {m:.6}, \"min_s\": {lo:.6}}}"))
            .collect();
        println!(
            "{{\"file\": \"{}\", \"bytes\": {bytes}, \"n_vertices\": {}, \"n_faces\": {}, \"n_triangles\": {}, \
             \"halfedge_connectivity_bytes\": {}, \"runs\": {runs}, \"ops\": {{{}}}}}",
            path.replace('\\', "\\\\").replace('"', "\\\""),
            soup.n_vertices(),
            soup.n_faces(),
            soup.fan_triangles().0.len(),
            mesh.connectivity_bytes(),
            ops_json.join(", ")
        );
    }
}
