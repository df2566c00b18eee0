//! Render times, single-threaded: issue 5 asks for 1 M faces at 1024×1024 in under 0.5 s.
//!
//! `cargo bench -p egregium-render` (each render includes triangulation, vertex normals,
//! framing, rasterization, shading and the box filter; PNG encoding is timed separately).

use divan::{Bencher, black_box};
use egregium_render::{RenderOptions, View, render};
use egregium_testkit::{grid, torus};

fn main() {
    divan::main();
}

/// A flat grid of `2 n²` triangles seen from the front (about 1e3, 1e5 and 1e6 faces; at
/// n = 700, 980 000 triangles of about one pixel each), no supersampling.
#[divan::bench(args = [22, 224, 700], sample_count = 10)]
fn grid_front_1024(bencher: Bencher, n: u32) {
    let soup = grid(n, n);
    let opts = RenderOptions {
        size: (1024, 1024),
        view: View::Front,
        supersample: 1,
        ..Default::default()
    };
    bencher.bench_local(|| render(black_box(&soup), black_box(&opts)));
}

/// The same 980 000-triangle grid at the default 2×2 supersampling.
#[divan::bench(sample_count = 10)]
fn grid_700_front_1024_ss2(bencher: Bencher) {
    let soup = grid(700, 700);
    let opts = RenderOptions {
        size: (1024, 1024),
        view: View::Front,
        supersample: 2,
        ..Default::default()
    };
    bencher.bench_local(|| render(black_box(&soup), black_box(&opts)));
}

/// A closed torus of 1 000 000 triangles in the iso view (half of them facing away).
#[divan::bench(sample_count = 10)]
fn torus_1m_iso_1024(bencher: Bencher) {
    let soup = torus(1000, 500);
    let opts = RenderOptions {
        size: (1024, 1024),
        view: View::Iso,
        supersample: 1,
        ..Default::default()
    };
    bencher.bench_local(|| render(black_box(&soup), black_box(&opts)));
}

/// PNG encoding of a 1024×1024 render.
#[divan::bench(sample_count = 10)]
fn png_encode_1024(bencher: Bencher) {
    let image = render(
        &torus(200, 100),
        &RenderOptions {
            size: (1024, 1024),
            ..Default::default()
        },
    );
    bencher.bench_local(|| black_box(&image).to_png_bytes().expect("encode"));
}
