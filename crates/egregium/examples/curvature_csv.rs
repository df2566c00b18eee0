//! Curvature of a mesh file to CSV: one row per vertex of the file, in loading order.
//!
//! ```sh
//! cargo run --release -p egregium --example curvature_csv -- [MESH] [OUT.csv]
//! ```
//!
//! Defaults: `crates/egregium-cli/src/spot.obj`, and `curvature.csv` in the system's
//! temporary folder.

use std::fmt::Write as _;

use egregium::prelude::*;

mod tasks;

fn main() -> Result<()> {
    let (input, output) = tasks::input_and_output("curvature.csv");
    let soup = read(&input)?.soup;
    let c = soup_curvatures(&soup)?;
    let (k, p) = (&c.curvatures, &c.principal);
    let mut csv = String::from("vertex,gaussian,mean,k1,k2\n");
    for v in 0..soup.n_vertices() {
        let _ = writeln!(
            csv,
            "{v},{},{},{},{}",
            k.gaussian[v], k.mean[v], p.k1[v], p.k2[v]
        );
    }
    std::fs::write(&output, csv)?;
    let total: f64 = c.total_angle_defect;
    println!(
        "{}: {} vertices -> {}; total angle defect {total:.6} = 2π·{} (Gauss–Bonnet)",
        input.display(),
        soup.n_vertices(),
        output.display(),
        c.euler_characteristic
    );
    Ok(())
}
