//! Connectivity benchmarks at three sizes: soup → half-edge mesh, soup → directed-edge
//! mesh, and the diagnosis, on triangulated grids in coherent and shuffled face order.
//! `cargo bench -p egregium-core --bench build`

use egregium_core::PolygonSoup;
use egregium_core::diagnosis::diagnose;
use egregium_core::directed_edge::DirectedEdgeMesh;
use egregium_core::surface_mesh::SurfaceMesh;
use egregium_testkit::grid;

fn main() {
    divan::main();
}

/// Grid sizes giving about 20 k, 200 k and 2 M triangles.
const SIDES: [u32; 3] = [100, 316, 1000];

/// The grid with its faces in a fixed pseudo-random order (like a badly ordered scan).
fn shuffled(side: u32) -> PolygonSoup {
    let soup = grid(side, side);
    let (mut tris, _) = soup.fan_triangles();
    let mut rng = egregium_core::rng::SplitMix64::new(0x9E37_79B9_7F4A_7C15);
    for i in (1..tris.len()).rev() {
        tris.swap(i, (rng.next_u64() % (i as u64 + 1)) as usize);
    }
    PolygonSoup::from_triangles(soup.positions, &tris)
}

#[divan::bench(args = SIDES)]
fn halfedge(b: divan::Bencher, side: u32) {
    let soup = grid(side, side);
    b.bench(|| SurfaceMesh::from_soup(divan::black_box(&soup)).map(|(m, _)| m.n_halfedges()));
}

#[divan::bench(args = SIDES)]
fn halfedge_shuffled(b: divan::Bencher, side: u32) {
    let soup = shuffled(side);
    b.bench(|| SurfaceMesh::from_soup(divan::black_box(&soup)).map(|(m, _)| m.n_halfedges()));
}

#[divan::bench(args = SIDES)]
fn directed_edge(b: divan::Bencher, side: u32) {
    let soup = grid(side, side);
    b.bench(|| DirectedEdgeMesh::from_soup(divan::black_box(&soup)).map(|(m, _)| m.n_halfedges()));
}

#[divan::bench(args = SIDES)]
fn diagnosis(b: divan::Bencher, side: u32) {
    let soup = grid(side, side);
    b.bench(|| diagnose(divan::black_box(&soup)));
}
