//! Writes the golden-test scenes at a larger size into a folder, for looking at them:
//! `cargo run -p egregium-render --release --example gallery -- OUT_DIR [SIZE]`.

use egregium_core::PolygonSoup;
use egregium_render::{
    ColorMap, Highlight, Projection, RenderOptions, ScalarField, Shading, UpAxis, View, Wireframe,
    render_with_report,
};
use egregium_testkit::{cube_quads, grid, octahedron, torus};

fn saddle() -> (PolygonSoup, Vec<f64>) {
    let mut soup = grid(12, 8);
    for p in &mut soup.positions {
        let (x, y) = (p[0] / 12.0 - 0.5, p[1] / 8.0 - 0.5);
        p[2] = 4.0 * (x * x - y * y);
    }
    let values = soup
        .positions
        .iter()
        .map(|p| p[0] * p[1] / 96.0 - 0.2)
        .collect();
    (soup, values)
}

fn main() {
    let mut args = std::env::args().skip(1);
    let dir = std::path::PathBuf::from(args.next().unwrap_or_else(|| "gallery".into()));
    let size: u32 = args.next().and_then(|s| s.parse().ok()).unwrap_or(512);
    std::fs::create_dir_all(&dir).expect("create the output folder");
    let base = RenderOptions {
        size: (size, size * 3 / 4),
        ..Default::default()
    };
    let (saddle, values) = saddle();
    let torus_soup = torus(48, 24);
    let heights: Vec<f64> = torus_soup.positions.iter().map(|p| p[2]).collect();
    let scenes: Vec<(&str, PolygonSoup, RenderOptions)> = vec![
        ("octahedron_iso_smooth", octahedron(), base.clone()),
        (
            "cube_flat_wireframe",
            cube_quads(),
            RenderOptions {
                shading: Shading::Flat,
                wireframe: Wireframe::Polygons,
                ..base.clone()
            },
        ),
        (
            "saddle_diverging",
            saddle,
            RenderOptions {
                view: View::Orbit {
                    azimuth: 20.0,
                    elevation: 30.0,
                },
                up: UpAxis::Z,
                scalar: Some(ScalarField::new(values)),
                colormap: ColorMap::Diverging,
                highlight: Highlight::Defects,
                ..base.clone()
            },
        ),
        (
            "torus_perspective_viridis",
            torus_soup,
            RenderOptions {
                view: View::Orbit {
                    azimuth: 30.0,
                    elevation: 40.0,
                },
                projection: Projection::Perspective { fov_y: 35.0 },
                up: UpAxis::Z,
                scalar: Some(ScalarField::new(heights)),
                wireframe: Wireframe::Polygons,
                ..base.clone()
            },
        ),
    ];
    for (name, soup, opts) in scenes {
        let (img, report) = render_with_report(&soup, &opts);
        let path = dir.join(format!("{name}.png"));
        img.write_png(&path).expect("write");
        println!("{}: {report:?}", path.display());
    }
}
