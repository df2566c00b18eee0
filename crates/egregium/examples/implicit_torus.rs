//! The curvature of a torus' level set and its marching-cubes mesh (the README's
//! "Implicit surfaces" example): `cargo run --release -p egregium --example implicit_torus`.

use egregium::implicit::{GridOptions, Torus, curvature, polygonize};

fn main() -> egregium::Result<()> {
    let torus = Torus::new(1.0, 0.4)?;
    let c = curvature(&torus, [1.4, 0.0, 0.0]).unwrap(); // outer equator
    println!("H = {}, K = {}", c.mean, c.gaussian); // (1/0.4 + 1/1.4)/2, 1/(0.4·1.4)
    let mesh = polygonize(
        &torus,
        [[-1.5; 3], [1.5; 3]],
        [128; 3],
        &GridOptions::default(),
    )?;
    let d = egregium::core::diagnose(&mesh);
    assert!(d.is_watertight && d.is_edge_manifold && d.genus == Some(1));
    println!(
        "{} vertices, {} faces, area {:.6}, volume {:.6}",
        d.n_vertices, d.n_faces, d.surface_area, d.volume
    );
    Ok(())
}
