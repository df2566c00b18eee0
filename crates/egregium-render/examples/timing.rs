//! Wall and CPU time per render of the benchmark scenes, for a loaded machine where wall
//! time alone misleads: `cargo run -p egregium-render --release --example timing [RUNS]`.
//! CPU time is the thread's on-CPU time from `/proc/thread-self/schedstat` (Linux).

use std::time::Instant;

use egregium_render::{RenderOptions, View, render};
use egregium_testkit::{grid, torus};

/// Nanoseconds this thread has run on a CPU, if the kernel says.
fn cpu_ns() -> Option<u64> {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    s.split_whitespace().next()?.parse().ok()
}

fn main() {
    let runs: u32 = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(5);
    let scenes = [
        (
            "grid 700x700 (980k tris), front, 1024^2, ss 1",
            grid(700, 700),
            View::Front,
            1,
        ),
        (
            "grid 700x700 (980k tris), front, 1024^2, ss 2",
            grid(700, 700),
            View::Front,
            2,
        ),
        (
            "torus 1000x500 (1M tris), iso, 1024^2, ss 1",
            torus(1000, 500),
            View::Iso,
            1,
        ),
        (
            "torus 1000x500 (1M tris), iso, 1024^2, ss 2",
            torus(1000, 500),
            View::Iso,
            2,
        ),
    ];
    for (name, soup, view, ss) in scenes {
        let opts = RenderOptions {
            size: (1024, 1024),
            view,
            supersample: ss,
            ..Default::default()
        };
        let mut best_wall = f64::INFINITY;
        let mut best_cpu = f64::INFINITY;
        for _ in 0..runs {
            let (t, c) = (Instant::now(), cpu_ns());
            std::hint::black_box(render(&soup, &opts));
            best_wall = best_wall.min(t.elapsed().as_secs_f64() * 1e3);
            if let (Some(a), Some(b)) = (c, cpu_ns()) {
                best_cpu = best_cpu.min((b - a) as f64 * 1e-6);
            }
        }
        println!("{name}: best of {runs}: wall {best_wall:.1} ms, cpu {best_cpu:.1} ms");
    }
}
