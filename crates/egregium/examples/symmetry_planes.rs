//! The reflection-symmetry planes of a shape, after normalization (centroid, scale, PCA
//! axes with sign rules).
//!
//! ```sh
//! cargo run --release -p egregium --example symmetry_planes -- [MESH]
//! ```
//!
//! Default: `crates/egregium-cli/src/spot.obj`.

use egregium::prelude::*;

mod tasks;

fn main() -> Result<()> {
    let (input, _) = tasks::input_and_output("unused");
    let soup = read(&input)?.soup;
    let n = normalize(&soup, &NormalizeOptions::default())?;
    println!(
        "{}: centroid {:?}, scale {:.6}, PCA eigenvalues {:?}",
        input.display(),
        n.centroid,
        n.scale,
        n.eigenvalues
    );
    let s = symmetry(&soup, &SymmetryOptions::default())?;
    for p in &s.planes {
        println!(
            "plane normal {:?} offset {:.6}: score {:.4}",
            p.plane.normal, p.plane.offset, p.score
        );
    }
    Ok(())
}
