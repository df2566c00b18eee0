//! The signed distance to a mesh with holes (README, "Implicit surfaces"). Run from the
//! repository root: `cargo run --release -p egregium --example mesh_sdf`.

use egregium::implicit::{Implicit, MeshSdf, Sign, Winding};

fn main() -> egregium::Result<()> {
    let soup = egregium::io::read("tests/data/suzanne.obj")?.soup; // 4 holes
    let sdf = MeshSdf::from_soup(&soup, Sign::default())?;
    let q = sdf.query([-2.5, 1.25, 4.1]).unwrap();
    assert!(q.distance < 0.0 && q.winding_number > 0.5); // inside, despite the holes
    let exact = sdf
        .winding_number([-2.5, 1.25, 4.1], Winding::EXACT)
        .unwrap();
    assert!((exact - q.winding_number).abs() < 1e-2);
    assert!(sdf.value([-2.5, 1.25, 8.0]) > 0.0);
    println!(
        "distance {}, winding number {} (exact {exact}), closest point {:?} on polygon {}",
        q.distance,
        q.winding_number,
        q.closest,
        sdf.polygon_of(q.face)
    );
    Ok(())
}
