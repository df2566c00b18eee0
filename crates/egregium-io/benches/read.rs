//! Reader benchmarks: each format at three sizes, from bytes in memory, single thread.
//! The meshes are triangulated grids (fixed, so runs compare), written by our own writers.
//! `cargo bench -p egregium-io --bench read`

use egregium_io::{Encoding, Format, ReadOptions, WriteOptions, read_bytes, write_to};
use egregium_testkit::grid;

fn main() {
    divan::main();
}

/// Grid sizes giving about 20 k, 200 k and 2 M triangles.
const SIDES: [u32; 3] = [100, 316, 1000];

fn encoded(side: u32, format: Format, encoding: Encoding) -> Vec<u8> {
    let mut soup = grid(side, side);
    // Non-trivial coordinates, so the number parser does real work.
    for (i, p) in soup.positions.iter_mut().enumerate() {
        p[2] = ((i as f64) * 0.618_033_988_75).sin() * 0.1;
    }
    let mut out = Vec::new();
    let opts = WriteOptions {
        encoding: Some(encoding),
        ..WriteOptions::default()
    };
    write_to(&mut out, &soup, format, &opts).expect("grid writes");
    out
}

fn bench(b: divan::Bencher, side: u32, format: Format, encoding: Encoding) {
    let bytes = encoded(side, format, encoding);
    let opts = ReadOptions::default();
    b.counter(divan::counter::BytesCount::new(bytes.len()))
        .bench(|| read_bytes(divan::black_box(&bytes), format, &opts).map(|l| l.soup.n_faces()));
}

#[divan::bench(args = SIDES)]
fn obj(b: divan::Bencher, side: u32) {
    bench(b, side, Format::Obj, Encoding::Ascii);
}

#[divan::bench(args = SIDES)]
fn off(b: divan::Bencher, side: u32) {
    bench(b, side, Format::Off, Encoding::Ascii);
}

#[divan::bench(args = SIDES)]
fn ply_binary(b: divan::Bencher, side: u32) {
    bench(b, side, Format::Ply, Encoding::BinaryLittleEndian);
}

#[divan::bench(args = SIDES)]
fn ply_ascii(b: divan::Bencher, side: u32) {
    bench(b, side, Format::Ply, Encoding::Ascii);
}

#[divan::bench(args = SIDES)]
fn stl_binary(b: divan::Bencher, side: u32) {
    bench(b, side, Format::Stl, Encoding::BinaryLittleEndian);
}

#[divan::bench(args = SIDES)]
fn stl_ascii(b: divan::Bencher, side: u32) {
    bench(b, side, Format::Stl, Encoding::Ascii);
}
