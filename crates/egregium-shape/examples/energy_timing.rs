//! Times `mesh_energies` between a mesh file and an anisotropically scaled copy of it
//! (x·1.2, y, z·0.9: every energy but none of the degenerate cases), printing the fastest
//! and the median of `N` runs and the totals (shortest round-trip digits), so that two builds can be
//! compared for speed and for equal results. `cargo run --release -p egregium-shape
//! --example energy_timing MESH [N]`; under `valgrind --tool=callgrind
//! --toggle-collect='egregium_shape::energy::mesh_energies'` with `N = 1` it gives the
//! instruction count of the energies alone (the file read and mesh build excluded).

use std::time::Instant;

use egregium_geom::{Geometry, TriangleMesh};
use egregium_shape::{EnergyOptions, mesh_energies};

fn main() {
    let mut args = std::env::args().skip(1);
    let path = args.next().expect("usage: energy_timing MESH [N]");
    let n: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(5);
    let soup = egregium_io::read(&path).expect("read").soup;
    let tm = TriangleMesh::from_soup(&soup).expect("mesh");
    let scaled: Vec<[f64; 3]> = soup
        .positions
        .iter()
        .map(|p| [1.2 * p[0], p[1], 0.9 * p[2]])
        .collect();
    let dp = scaled.clone();
    let mut times = Vec::with_capacity(n.max(1));
    let mut last = None;
    for _ in 0..n.max(1) {
        // fresh caches each run: the energies pay for the normals and Laplacians they use
        let gr = tm.geometry().expect("reference geometry");
        let gd = Geometry::new(&tm, &dp).expect("deformed geometry");
        let t = Instant::now();
        let e = mesh_energies(&gr, &gd, &EnergyOptions::default()).expect("energies");
        times.push(t.elapsed().as_secs_f64());
        last = Some(e.totals);
    }
    times.sort_by(f64::total_cmp);
    println!(
        "{path}: {} triangles, mesh_energies {:.1} ms (median {:.1}) of {} runs",
        tm.mesh.n_faces(),
        times[0] * 1e3,
        times[times.len() / 2] * 1e3,
        times.len()
    );
    println!("{:?}", last.expect("one run"));
}
