//! Times PCA normals with k = 30 on a cloud (the vertices of a mesh or a cloud file):
//! `cargo run --release -p egregium-points --example normals_timing -- FILE [THREADS] [RUNS]`.
//! Prints one line per run: `threads=T seconds=S`.

use std::time::Instant;

use egregium_points::{Neighbourhood, NormalOptions, estimate_normals, read_cloud};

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
        let t = Instant::now();
        let n = estimate_normals(&cloud.positions, &opts)?;
        let s = t.elapsed().as_secs_f64();
        println!(
            "threads={threads} seconds={s:.4} n={} undetermined={}",
            cloud.len(),
            n.n_undetermined
        );
    }
    Ok(())
}
