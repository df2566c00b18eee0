//! Times the mesh signed distance on the queries `bench/sdf_bench.py` also feeds to
//! libigl, and writes the results for it to compare.
//!
//! ```sh
//! sdf_timing MESH QUERIES.f64 THREADS MODE OUT.f64
//! ```
//!
//! MODE: `sdf` (signed distances, the sign from the fast winding number: what libigl's
//! `signed_distance` with `SIGNED_DISTANCE_TYPE_FAST_WINDING_NUMBER` returns), `query` (the
//! CLI's full rows: distance, winding number, closest point, face), `pseudonormal`
//! (signed distances, pseudonormal sign) or `fwn` (fast winding numbers only). QUERIES is
//! raw little-endian f64, 3 per point; OUT gets the distances (or winding numbers). Prints
//! one JSON line: build and query `[wall, cpu]` seconds, the CPU time of the whole process
//! (all threads) from `/proc/self/stat`.

use std::time::Instant;

use egregium_implicit::{MeshSdf, Sign, Winding};

/// This process's CPU time (user + system, all threads) in seconds, from
/// `/proc/self/stat` (clock ticks of 1/100 s); 0 where that file does not exist.
fn cpu() -> f64 {
    let Ok(s) = std::fs::read_to_string("/proc/self/stat") else {
        return 0.0;
    };
    // the fields after the command name in parentheses; utime and stime are 14 and 15
    let rest = s.rsplit(')').next().unwrap_or("");
    let f: Vec<&str> = rest.split_whitespace().collect();
    let t = |i: usize| f.get(i).and_then(|x| x.parse::<f64>().ok()).unwrap_or(0.0);
    (t(11) + t(12)) / 100.0
}

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let [_, mesh, queries, threads, mode, out] = &a[..] else {
        eprintln!("usage: sdf_timing MESH QUERIES.f64 THREADS sdf|query|pseudonormal|fwn OUT.f64");
        std::process::exit(2);
    };
    let threads: usize = threads.parse().expect("THREADS");
    let soup = egregium_io::read(mesh).expect("mesh").soup;
    let bytes = std::fs::read(queries).expect("queries");
    let q: Vec<[f64; 3]> = bytes
        .chunks_exact(24)
        .map(|c| {
            std::array::from_fn(|i| f64::from_le_bytes(c[8 * i..8 * i + 8].try_into().unwrap()))
        })
        .collect();
    let sign = if mode == "pseudonormal" {
        Sign::Pseudonormal
    } else {
        Sign::default()
    };
    let (w0, c0) = (Instant::now(), cpu());
    let sdf = MeshSdf::from_soup(&soup, sign).expect("sdf");
    if sign != Sign::Pseudonormal {
        // the expansions are built on the first winding query: count them in the build
        let _ = sdf.winding_number(q[0], Winding::default());
    }
    let build = [w0.elapsed().as_secs_f64(), cpu() - c0];
    let (w1, c1) = (Instant::now(), cpu());
    let v: Vec<f64> = match mode.as_str() {
        "sdf" | "pseudonormal" => sdf.signed_distances(&q, threads).unwrap(),
        "query" => sdf
            .query_batch(&q, threads)
            .unwrap()
            .iter()
            .map(|r| r.distance)
            .collect(),
        "fwn" => sdf
            .winding_numbers(&q, Winding::default(), threads)
            .unwrap(),
        m => panic!("unknown mode {m}"),
    };
    let query = [w1.elapsed().as_secs_f64(), cpu() - c1];
    let bytes: Vec<u8> = v.iter().flat_map(|x| x.to_le_bytes()).collect();
    std::fs::write(out, bytes).expect("write");
    println!(
        "{{\"build\": [{}, {}], \"query\": [{}, {}]}}",
        build[0], build[1], query[0], query[1]
    );
}
