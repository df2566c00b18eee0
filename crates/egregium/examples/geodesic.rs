//! Geodesic distances from one vertex (the heat method on the robust Laplacian, as
//! potpourri3d), written as CSV, and the farthest vertex.
//!
//! ```sh
//! cargo run --release -p egregium --example geodesic -- [MESH] [OUT.csv]
//! ```
//!
//! The source is vertex 0. Defaults: `crates/egregium-cli/src/spot.obj`, and `geodesic.csv`
//! in the system's temporary folder.

use std::fmt::Write as _;

use egregium::prelude::*;

mod tasks;

fn main() -> Result<()> {
    let (input, output) = tasks::input_and_output("geodesic.csv");
    let soup = read(&input)?.soup;
    let d = soup_geodesic(&soup, &[0], &GeodesicMethod::Heat(HeatOptions::default()))?;
    let mut csv = String::from("vertex,distance\n");
    for (v, x) in d.iter().enumerate() {
        let _ = writeln!(csv, "{v},{x}");
    }
    std::fs::write(&output, csv)?;
    // NaN (vertices in no face) and +∞ (other components) are not "farthest".
    let far = d
        .iter()
        .enumerate()
        .filter(|(_, x)| x.is_finite())
        .max_by(|a, b| a.1.total_cmp(b.1));
    if let Some((v, x)) = far {
        println!(
            "{}: farthest from vertex 0 is vertex {v} at {x:.6}; all distances -> {}",
            input.display(),
            output.display()
        );
    }
    Ok(())
}
