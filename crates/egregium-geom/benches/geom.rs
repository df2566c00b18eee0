//! Benchmarks of egregium-geom at three sizes (icospheres of 20·4^k triangles, k = 4, 6, 7:
//! 5 k, 82 k and 328 k faces) and on `../shared/meshes/igea_loop1.ply` (1.07 M faces) when
//! present: the cotangent Laplacian + mixed Voronoi mass (the comparison with libigl's
//! `cotmatrix` + `massmatrix`), the full mass matrix, harmonic interpolation, vertex normals, all curvature scalars, principal curvatures,
//! everything `soup_curvatures` computes, corner normals, gradient and divergence, and the heat-method geodesic precomputation and
//! query (and Dijkstra on igea_loop1). Each iteration
//! starts from a fresh `Geometry` (empty caches) over an already built half-edge mesh;
//! `build_and_lm` adds the half-edge build from the soup.

use std::sync::OnceLock;

use divan::Bencher;
use egregium_core::{PolygonSoup, VertexId};
use egregium_geom::{
    HeatGeodesics, HeatOptions, MassKind, NormalWeighting, TriangleMesh, corner_normals,
    curvatures, divergence, face_gradients, full_mass_matrix, graph_distances, harmonic,
    principal_curvatures, soup_curvatures,
};

fn main() {
    divan::main();
}

const LEVELS: [u32; 3] = [4, 6, 7];

fn sphere(level: u32) -> TriangleMesh {
    TriangleMesh::from_soup(&egregium_testkit::icosphere(level, 1.0)).unwrap()
}

fn igea() -> Option<&'static (PolygonSoup, TriangleMesh)> {
    static M: OnceLock<Option<(PolygonSoup, TriangleMesh)>> = OnceLock::new();
    M.get_or_init(|| {
        let p = egregium_testkit::shared_meshes()?.join("igea_loop1.ply");
        let soup = egregium_io::read(&p).ok()?.soup;
        let tm = TriangleMesh::from_soup(&soup).ok()?;
        Some((soup, tm))
    })
    .as_ref()
}

fn lm(tm: &TriangleMesh) -> usize {
    let g = tm.geometry().unwrap();
    let l = g.cotan_laplacian();
    let m = g.vertex_areas(MassKind::MixedVoronoi);
    l.nnz() + m.len()
}

#[divan::bench(args = LEVELS)]
fn laplacian_and_mass(bencher: Bencher, level: u32) {
    let tm = sphere(level);
    bencher.bench_local(|| lm(divan::black_box(&tm)));
}

#[divan::bench(args = LEVELS)]
fn normals_area(bencher: Bencher, level: u32) {
    let tm = sphere(level);
    bencher.bench_local(|| {
        let g = tm.geometry().unwrap();
        g.vertex_normals(NormalWeighting::Area).normals.len()
    });
}

#[divan::bench(args = LEVELS)]
fn curvature_scalars(bencher: Bencher, level: u32) {
    let tm = sphere(level);
    bencher.bench_local(|| {
        let g = tm.geometry().unwrap();
        curvatures(&g).mean.len()
    });
}

#[divan::bench(args = LEVELS)]
fn principal(bencher: Bencher, level: u32) {
    let tm = sphere(level);
    bencher.bench_local(|| {
        let g = tm.geometry().unwrap();
        principal_curvatures(&g).k1.len()
    });
}

#[divan::bench(sample_count = 10, sample_size = 1)]
fn igea_loop1_laplacian_and_mass(bencher: Bencher) {
    let Some((_, tm)) = igea() else { return };
    bencher.bench_local(|| lm(tm));
}

/// Harmonic (k = 1) and biharmonic (k = 2) interpolation on igea_loop1 with every 97th
/// vertex fixed (to its x coordinate), from a fresh `Geometry`: the comparison with libigl's
/// `harmonic(V, F, b, bc, k)`.
#[divan::bench(args = [1, 2], sample_count = 3, sample_size = 1)]
fn igea_loop1_harmonic(bencher: Bencher, k: u32) {
    let Some((_, tm)) = igea() else { return };
    let fixed: Vec<VertexId> = (0..tm.positions.len() as u32)
        .step_by(97)
        .map(VertexId)
        .collect();
    let values: Vec<f64> = fixed.iter().map(|v| tm.positions[v.idx()][0]).collect();
    bencher.bench_local(|| {
        let g = tm.geometry().unwrap();
        harmonic(&g, &fixed, &values, k).unwrap().len()
    });
}

/// The full finite-element mass matrix from a fresh `Geometry`: the comparison with libigl's
/// `massmatrix(V, F, MASSMATRIX_TYPE_FULL)`.
#[divan::bench(sample_count = 10, sample_size = 1)]
fn igea_loop1_full_mass(bencher: Bencher) {
    let Some((_, tm)) = igea() else { return };
    bencher.bench_local(|| {
        let g = tm.geometry().unwrap();
        full_mass_matrix(&g).nnz()
    });
}

#[divan::bench(sample_count = 5, sample_size = 1)]
fn igea_loop1_build_and_lm(bencher: Bencher) {
    let Some((soup, _)) = igea() else { return };
    bencher.bench_local(|| lm(&TriangleMesh::from_soup(soup).unwrap()));
}

#[divan::bench(sample_count = 10, sample_size = 1)]
fn igea_loop1_normals(bencher: Bencher) {
    let Some((_, tm)) = igea() else { return };
    bencher.bench_local(|| {
        let g = tm.geometry().unwrap();
        g.vertex_normals(NormalWeighting::Area).normals.len()
    });
}

#[divan::bench(sample_count = 5, sample_size = 1)]
fn igea_loop1_curvatures(bencher: Bencher) {
    let Some((_, tm)) = igea() else { return };
    bencher.bench_local(|| {
        let g = tm.geometry().unwrap();
        curvatures(&g).mean.len()
    });
}

/// Area-weighted per-corner normals at libigl's default crease angle (20°), from the soup:
/// the comparison with libigl's `per_corner_normals(V, F, 20)`.
#[divan::bench(sample_count = 10, sample_size = 1)]
fn igea_loop1_corner_normals(bencher: Bencher) {
    let Some((soup, _)) = igea() else { return };
    bencher.bench_local(|| {
        corner_normals(soup, NormalWeighting::Area, 20f64.to_radians())
            .unwrap()
            .normals
            .len()
    });
}

/// The gradient of a vertex function and the divergence of that field, from a fresh
/// `Geometry` (face normals and areas included): the comparison with libigl's `grad(V, F)`
/// and one product `G u`.
#[divan::bench(sample_count = 10, sample_size = 1)]
fn igea_loop1_gradient_divergence(bencher: Bencher) {
    let Some((_, tm)) = igea() else { return };
    let u: Vec<f64> = tm.positions.iter().map(|p| p[0] * p[1]).collect();
    bencher.bench_local(|| {
        let g = tm.geometry().unwrap();
        let grad = face_gradients(&g, &u).unwrap();
        divergence(&g, &grad).unwrap().len()
    });
}

/// Everything `egregium curvature` computes, from the soup (the comparison with libigl's
/// `principal_curvature`, 12.7 s on this mesh).
#[divan::bench(sample_count = 5, sample_size = 1)]
fn igea_loop1_all_curvatures(bencher: Bencher) {
    let Some((soup, _)) = igea() else { return };
    bencher.bench_local(|| soup_curvatures(soup).unwrap().principal.k1.len());
}

/// Heat-method precomputation (L, M and both factorizations) from a fresh `Geometry`:
/// the comparison with potpourri3d's `MeshHeatMethodDistanceSolver(V, F)`.
fn heat_precompute(tm: &TriangleMesh) -> HeatGeodesics {
    let g = tm.geometry().unwrap();
    HeatGeodesics::new(&g, &HeatOptions::default()).unwrap()
}

#[divan::bench(args = LEVELS, sample_count = 10, sample_size = 1)]
fn geodesic_heat_precompute(bencher: Bencher, level: u32) {
    let tm = sphere(level);
    bencher.bench_local(|| heat_precompute(&tm).n_vertices());
}

#[divan::bench(args = LEVELS, sample_count = 10, sample_size = 1)]
fn geodesic_heat_query(bencher: Bencher, level: u32) {
    let tm = sphere(level);
    let solver = heat_precompute(&tm);
    bencher.bench_local(|| solver.distance(&[VertexId(0)]).unwrap().len());
}

#[divan::bench(sample_count = 3, sample_size = 1)]
fn igea_loop1_geodesic_heat_precompute(bencher: Bencher) {
    let Some((_, tm)) = igea() else { return };
    bencher.bench_local(|| heat_precompute(tm).n_vertices());
}

#[divan::bench(sample_count = 5, sample_size = 1)]
fn igea_loop1_geodesic_heat_query(bencher: Bencher) {
    let Some((_, tm)) = igea() else { return };
    let solver = heat_precompute(tm);
    bencher.bench_local(|| solver.distance(&[VertexId(0)]).unwrap().len());
}

#[divan::bench(sample_count = 5, sample_size = 1)]
fn igea_loop1_geodesic_graph(bencher: Bencher) {
    let Some((_, tm)) = igea() else { return };
    let g = tm.geometry().unwrap();
    bencher.bench_local(|| graph_distances(&g, &[VertexId(0)]).unwrap().len());
}
