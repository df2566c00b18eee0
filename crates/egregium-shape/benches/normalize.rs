//! Normalization of large meshes: the issue-4 target is under 50 ms for 1 M faces.
//!
//! `cargo bench -p egregium-shape --bench normalize`. The meshes are testkit tori of
//! `n × n/2` quads split into triangles (fixed, no randomness), at three sizes up to
//! 1 M triangles, made asymmetric by a smooth bump so that the PCA has no ambiguity.

use divan::Bencher;
use egregium_core::PolygonSoup;
use egregium_shape::{Center, NormalizeOptions, Scale, normalize};

fn main() {
    divan::main();
}

/// A torus of `n · n/2` quads, `n²` triangles, stretched and bent so that its principal
/// axes are distinct and its third moments non-zero.
fn mesh(n: u32) -> PolygonSoup {
    let mut s = egregium_testkit::torus(n, n / 2);
    for p in &mut s.positions {
        let [x, y, z] = *p;
        *p = [
            1.3 * x + 0.1 * y * y,
            0.8 * y + 0.06 * x * x + 0.05 * x * z,
            0.5 * z + 0.03 * x * x + 0.02 * y * z,
        ];
    }
    s
}

const SIZES: [u32; 3] = [100, 316, 1000];

#[divan::bench(args = SIZES, sample_count = 10)]
fn normalize_default(b: Bencher, n: u32) {
    let s = mesh(n);
    b.bench(|| normalize(divan::black_box(&s), &NormalizeOptions::default()).unwrap());
}

#[divan::bench(args = SIZES, sample_count = 10)]
fn normalize_and_apply(b: Bencher, n: u32) {
    let s = mesh(n);
    b.with_inputs(|| s.positions.clone()).bench_local_refs(|p| {
        let t = normalize(&s, &NormalizeOptions::default()).unwrap();
        t.apply(p);
    });
}

#[divan::bench(args = SIZES, sample_count = 10)]
fn normalize_volume_minsphere(b: Bencher, n: u32) {
    let s = mesh(n);
    let o = NormalizeOptions {
        center: Center::Volume,
        scale: Scale::MinSphere,
        ..Default::default()
    };
    b.bench(|| normalize(divan::black_box(&s), &o).unwrap());
}
