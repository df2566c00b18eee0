//! The stages of `egregium patches teapot.bpt --steps N -o OUT` timed in one process, each
//! the median of `RUNS` runs: reading the `.bpt`, the welded tessellation, and writing it as
//! OBJ and PLY into memory and to a file. Whole-process times (what the target
//! is about) come from `bench/time_patches.sh`; this says where they go.
//!
//! `cargo run --release -p egregium-parametric --example teapot_timing [STEPS] [OUT_DIR]`

use std::time::{Duration, Instant};

use egregium_io::{Format, WriteOptions};
use egregium_parametric::{NetworkOptions, PatchNetwork, read_bpt_file};

const RUNS: usize = 15;

/// The median and the minimum of `RUNS` runs (on a shared machine the minimum is the
/// steadier figure).
fn median(mut f: impl FnMut()) -> (Duration, Duration) {
    let mut t: Vec<Duration> = (0..RUNS)
        .map(|_| {
            let s = Instant::now();
            f();
            s.elapsed()
        })
        .collect();
    t.sort();
    (t[RUNS / 2], t[0])
}

fn main() {
    let mut args = std::env::args().skip(1);
    let steps: usize = args.next().map_or(64, |s| s.parse().expect("STEPS"));
    let dir = std::path::PathBuf::from(args.next().unwrap_or_else(|| "/tmp".into()));
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/teapot.bpt");
    let net = PatchNetwork::new(read_bpt_file(&path).unwrap(), NetworkOptions::default()).unwrap();
    let mesh = net.tessellate(steps).unwrap();
    println!(
        "teapot, {steps} steps per patch edge: {} vertices, {} triangles; median of {RUNS}",
        mesh.soup.n_vertices(),
        mesh.soup.n_faces()
    );
    let ms = |(m, lo): (Duration, Duration)| {
        format!(
            "{:7.2} ms (min {:7.2})",
            m.as_secs_f64() * 1e3,
            lo.as_secs_f64() * 1e3
        )
    };
    let t = median(|| {
        std::hint::black_box(read_bpt_file(&path).unwrap());
    });
    println!("read .bpt                         {}", ms(t));
    let t = median(|| {
        std::hint::black_box(net.tessellate(steps).unwrap());
    });
    println!("tessellate                        {}", ms(t));
    if std::env::var_os("TESSELLATE_ONLY").is_some() {
        for _ in 0..200 {
            std::hint::black_box(net.tessellate(steps).unwrap());
        }
        return;
    }
    for (format, normals) in [
        (Format::Obj, false),
        (Format::Obj, true),
        (Format::Ply, true),
    ] {
        let mut soup = mesh.soup.clone();
        if format == Format::Obj {
            soup.attributes.extra_vertex.clear();
        }
        if !normals {
            soup.attributes.vertex_normals = None;
        }
        let format_name = if normals {
            format!("{format} + normals")
        } else {
            format!("{format}")
        };
        let mut buf = Vec::new();
        let t = median(|| {
            buf.clear();
            egregium_io::write_to(&mut buf, &soup, format, &WriteOptions::default()).unwrap();
        });
        println!(
            "write {format_name:<13} to memory {} ({:.1} MB)",
            ms(t),
            buf.len() as f64 / 1e6
        );
        let out = dir.join(format!("teapot_timing.{}", format.extension()));
        let t = median(|| egregium_io::write(&out, &soup, &WriteOptions::default()).unwrap());
        println!("write {format_name:<13} to a file   {}", ms(t));
        let _ = std::fs::remove_file(&out);
    }
}
