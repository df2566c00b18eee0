//! Connectivity benchmarks at three sizes: soup → half-edge mesh and the diagnosis, on triangulated grids in coherent and shuffled face order (and,
//! for the diagnosis, with the vertices numbered at random, as in a subdivided scan).
//! `cargo bench -p egregium-core --bench build`

use egregium_core::PolygonSoup;
use egregium_core::diagnosis::diagnose;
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
fn diagnosis(b: divan::Bencher, side: u32) {
    let soup = grid(side, side);
    b.bench(|| diagnose(divan::black_box(&soup)));
}

#[divan::bench(args = SIDES)]
fn diagnosis_shuffled_vertices(b: divan::Bencher, side: u32) {
    let soup = grid(side, side);
    let n = soup.positions.len();
    let mut order: Vec<u32> = (0..n as u32).collect();
    let mut s: u64 = 0x2545_F491_4F6C_DD1D;
    for i in (1..n).rev() {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        order.swap(i, (s % (i as u64 + 1)) as usize);
    }
    let mut positions = vec![[0.0; 3]; n];
    for (old, &new) in order.iter().enumerate() {
        positions[new as usize] = soup.positions[old];
    }
    let (tris, _) = soup.fan_triangles();
    let tris: Vec<[u32; 3]> = tris.iter().map(|t| t.map(|v| order[v as usize])).collect();
    let soup = PolygonSoup::from_triangles(positions, &tris);
    b.bench(|| diagnose(divan::black_box(&soup)));
}
