//! A picture: the mesh shaded and coloured by its mean curvature, as PNG.
//!
//! ```sh
//! cargo run --release -p egregium --example picture -- [MESH] [OUT.png]
//! ```
//!
//! Defaults: `crates/egregium-cli/src/spot.obj`, and `mean_curvature.png` in the system's temporary
//! folder.

use egregium::prelude::*;
use egregium::render::ScalarField;

mod tasks;

fn main() -> Result<()> {
    let (input, output) = tasks::input_and_output("mean_curvature.png");
    let soup = read(&input)?.soup;
    let mean = soup_curvatures(&soup)?.curvatures.mean;
    let opts = RenderOptions {
        size: (640, 480),
        scalar: Some(ScalarField::new(mean)),
        ..RenderOptions::default()
    };
    render(&soup, &opts).write_png(&output)?;
    println!(
        "{}: mean curvature -> {}",
        input.display(),
        output.display()
    );
    Ok(())
}
