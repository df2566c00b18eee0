//! Times `MorphableModel::build` on a data matrix read from a raw file, for
//! `bench/morph_peers.py time`.
//!
//!     morph_timing DATA.f64 N_SAMPLES N_VERTICES N_COMPONENTS
//!
//! DATA.f64 holds the n × 3N matrix as little-endian float64, row after row (numpy's
//! `X.tofile`), which is the training set's own layout (shape after shape): it becomes the
//! set without a copy. Prints `seconds=` (the build alone, unaligned, the first K
//! components) and `sigma_first3=`.

use std::io::Read;
use std::time::Instant;

use egregium_morph::{BuildOptions, Components, MorphableModel, TrainingSet};

fn main() {
    let a: Vec<String> = std::env::args().collect();
    if a.len() != 5 {
        eprintln!("usage: morph_timing DATA.f64 N_SAMPLES N_VERTICES N_COMPONENTS");
        std::process::exit(2);
    }
    let (n, nv, k): (usize, usize, usize) = (
        a[2].parse().unwrap(),
        a[3].parse().unwrap(),
        a[4].parse().unwrap(),
    );
    // read in 1 MiB chunks straight into the matrix: the process holds one copy
    let mut file = std::fs::File::open(&a[1]).unwrap();
    assert_eq!(
        file.metadata().unwrap().len() as usize,
        n * nv * 3 * 8,
        "file size"
    );
    let mut data = Vec::with_capacity(n * nv * 3);
    let mut buf = vec![0u8; 1 << 20];
    while data.len() < n * nv * 3 {
        let want = ((n * nv * 3 - data.len()) * 8).min(buf.len());
        file.read_exact(&mut buf[..want]).unwrap();
        data.extend(
            buf[..want]
                .chunks_exact(8)
                .map(|c| f64::from_le_bytes(c.try_into().unwrap())),
        );
    }
    let set = TrainingSet::from_coordinates(nv, vec![0], vec![], data).unwrap();
    let t = Instant::now();
    let model = MorphableModel::build(
        set,
        &BuildOptions {
            components: Components::Count(k),
            ..Default::default()
        },
    )
    .unwrap();
    let s = t.elapsed().as_secs_f64();
    let sig: Vec<String> = model.sigma()[..3]
        .iter()
        .map(|v| format!("{v:.17e}"))
        .collect();
    println!("seconds={s:.4} sigma_first3={}", sig.join(","));
}
