//! The first eigenfunctions of the Laplace–Beltrami operator (`L φ = λ M φ`, cotangent
//! Laplacian and mixed Voronoi mass on the file's vertices), written as CSV columns.
//!
//! ```sh
//! cargo run --release -p egregium --example eigenfunctions -- [MESH] [OUT.csv]
//! ```
//!
//! Defaults: `crates/egregium-cli/src/spot.obj`, and `eigenfunctions.csv` in the system's temporary
//! folder.

use std::fmt::Write as _;

use egregium::prelude::*;

mod tasks;

fn main() -> Result<()> {
    let (input, output) = tasks::input_and_output("eigenfunctions.csv");
    let soup = read(&input)?.soup;
    let tm = TriangleMesh::from_soup(&soup)?;
    let geom = tm.geometry()?;
    let mass = mass_matrix(&geom, MassKind::MixedVoronoi);
    let s = spectrum(
        geom.cotan_laplacian(),
        &mass,
        6,
        &SpectrumOptions::default(),
    )?;
    let mut csv = String::from("vertex");
    for j in 0..s.values.len() {
        let _ = write!(csv, ",phi{j}");
    }
    csv.push('\n');
    for v in 0..geom.n_vertices() {
        let _ = write!(csv, "{v}");
        for phi in &s.vectors {
            let _ = write!(csv, ",{}", phi[v]);
        }
        csv.push('\n');
    }
    std::fs::write(&output, csv)?;
    println!(
        "{}: eigenvalues {:?} -> {}",
        input.display(),
        s.values,
        output.display()
    );
    Ok(())
}
