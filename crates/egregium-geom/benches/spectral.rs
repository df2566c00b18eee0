//! Benchmarks of the robust Laplacian and the Laplace spectrum (k = 10) on
//! `tests/data/fertility.off` (a mid-size mesh, 19 k vertices) and on
//! `../shared/meshes/bunny_ascii.ply` (35 k vertices, some unreferenced) when present.

use divan::Bencher;
use egregium_core::PolygonSoup;
use egregium_geom::robust::robust_laplacian_soup;
use egregium_geom::{
    MassKind, RobustOptions, SpectrumOptions, TriangleMesh, mass_matrix, spectrum,
};

fn main() {
    divan::main();
}

const MESHES: [&str; 2] = ["fertility.off", "bunny_ascii.ply"];

fn soup(name: &str) -> Option<PolygonSoup> {
    let data = egregium_testkit::data(name);
    let p = if data.is_file() {
        data
    } else {
        egregium_testkit::shared_meshes()?.join(name)
    };
    Some(egregium_io::read(&p).ok()?.soup)
}

#[divan::bench(args = MESHES, sample_count = 5, sample_size = 1)]
fn robust_laplacian(bencher: Bencher, name: &str) {
    let Some(s) = soup(name) else { return };
    bencher.bench_local(|| {
        robust_laplacian_soup(divan::black_box(&s), &RobustOptions::default())
            .unwrap()
            .report
            .flips
    });
}

#[divan::bench(args = MESHES, sample_count = 5, sample_size = 1)]
fn spectrum_robust_k10(bencher: Bencher, name: &str) {
    let Some(s) = soup(name) else { return };
    let r = robust_laplacian_soup(&s, &RobustOptions::default()).unwrap();
    bencher.bench_local(|| {
        spectrum(&r.laplacian, &r.mass, 10, &SpectrumOptions::default())
            .unwrap()
            .values[9]
    });
}

#[divan::bench(args = MESHES, sample_count = 5, sample_size = 1)]
fn spectrum_cotan_k10(bencher: Bencher, name: &str) {
    let Some(s) = soup(name) else { return };
    let tm = TriangleMesh::from_soup(&s).unwrap();
    let g = tm.geometry().unwrap();
    let (l, m) = (
        g.cotan_laplacian().clone(),
        mass_matrix(&g, MassKind::MixedVoronoi),
    );
    bencher.bench_local(|| {
        spectrum(&l, &m, 10, &SpectrumOptions::default())
            .unwrap()
            .values[9]
    });
}
