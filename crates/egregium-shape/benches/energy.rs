//! Deformation energies at three sizes: the cost must be linear in the mesh size.
//!
//! `cargo bench -p egregium-shape --bench energy`. The meshes are testkit tori of
//! `n × n/2` quads split into triangles (`n²` triangles, no randomness), deformed by a
//! smooth map that both bends and stretches.

use divan::Bencher;
use egregium_core::PolygonSoup;
use egregium_geom::{Geometry, TriangleMesh};
use egregium_shape::{EnergyOptions, energies, mesh_energies};

fn main() {
    divan::main();
}

/// The reference torus and its deformation.
fn pair(n: u32) -> (PolygonSoup, PolygonSoup) {
    let r = egregium_testkit::torus(n, n / 2);
    let mut d = r.clone();
    for p in &mut d.positions {
        let [x, y, z] = *p;
        *p = [
            1.3 * x + 0.1 * y * y,
            0.8 * y + 0.05 * x * z,
            0.5 * z + 0.03 * x * x,
        ];
    }
    (r, d)
}

const SIZES: [u32; 3] = [100, 316, 1000];

/// From two soups: correspondence check, fan/half-edge build, both geometries, energies.
#[divan::bench(args = SIZES, sample_count = 5)]
fn soup_energies(b: Bencher, n: u32) {
    let (r, d) = pair(n);
    b.bench(|| energies(divan::black_box(&r), &d, &EnergyOptions::default()).unwrap());
}

/// From a built mesh: both geometries (fresh caches each time) and the energies.
#[divan::bench(args = SIZES, sample_count = 5)]
fn mesh_energies_only(b: Bencher, n: u32) {
    let (r, d) = pair(n);
    let tm = TriangleMesh::from_soup(&r).unwrap();
    let dp = d.positions.clone();
    b.bench(|| {
        let gr = tm.geometry().unwrap();
        let gd = Geometry::new(&tm, &dp).unwrap();
        mesh_energies(&gr, &gd, &EnergyOptions::default()).unwrap()
    });
}
