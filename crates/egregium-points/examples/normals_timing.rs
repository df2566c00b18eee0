//! Times PCA normals with k = 30 on a cloud (the vertices of a mesh or a cloud file):
//! `cargo run --release -p egregium-points --example normals_timing -- FILE [THREADS] [RUNS] [mst]`.
//! With `mst`, also times `orient_mst` with k = 10 on the normals (`mst_cpu_seconds=`).
//! Prints one line per run: `threads=T seconds=S cpu_seconds=C` (wall time of the call, and
//! the CPU time of the calling thread from `/proc/thread-self/schedstat`, which is all the
//! work when T = 1; 0 where that file does not exist).

use std::time::Instant;

use egregium_points::{Neighbourhood, NormalOptions, estimate_normals, orient_mst, read_cloud};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let path = args
        .get(1)
        .ok_or("usage: normals_timing FILE [THREADS] [RUNS]")?;
    let threads: usize = args.get(2).map_or(Ok(1), |t| t.parse())?;
    let runs: usize = args.get(3).map_or(Ok(3), |t| t.parse())?;
    let cloud = read_cloud(path)?.cloud;
    let opts = NormalOptions {
        neighbourhood: Neighbourhood::Knn(30),
        threads,
    };
    for _ in 0..runs {
        let c0 = thread_cpu();
        let t = Instant::now();
        let n = estimate_normals(&cloud.positions, &opts)?;
        let s = t.elapsed().as_secs_f64();
        let c = thread_cpu() - c0;
        print!("cpu_seconds={c:.4} ");
        if args.get(4).is_some_and(|a| a == "mst") {
            let mut normals = n.normals.clone();
            let c0 = thread_cpu();
            let o = orient_mst(&cloud.positions, &mut normals, 10)?;
            print!(
                "mst_cpu_seconds={:.4} components={} ",
                thread_cpu() - c0,
                o.n_components
            );
        }
        println!(
            "threads={threads} seconds={s:.4} n={} undetermined={}",
            cloud.len(),
            n.n_undetermined
        );
    }
    Ok(())
}

/// The calling thread's CPU time in seconds (Linux), or 0.
fn thread_cpu() -> f64 {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|s| s.split_whitespace().next()?.parse::<f64>().ok())
        .map_or(0.0, |ns| ns * 1e-9)
}
