//! Golden pictures: small scenes compared with the PNGs in `tests/golden/`.
//!
//! To (re)create them after a deliberate change, run
//! `EGREGIUM_BLESS=1 cargo test -p egregium-render --test it golden`, then look at every
//! picture before committing it. A failing comparison writes the actual picture next to
//! the temporary folder's `egregium-render-golden/` for inspection.

use std::path::PathBuf;

use egregium_core::PolygonSoup;
use egregium_render::{
    ColorMap, Highlight, Image, Projection, RenderOptions, ScalarField, Shading, View, Wireframe,
    render,
};
use egregium_testkit::{cube_quads, grid, octahedron, torus};

use crate::{diff, px};

/// A channel may differ by this much (8-bit): rounding of the lighting in another libm.
const CHANNEL_TOLERANCE: i32 = 3;
/// Share of pixels that may differ by more: samples exactly on an edge may change triangle
/// under a different floating-point evaluation of the projection.
const OUTLIER_SHARE: f64 = 0.003;

fn golden_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests")
        .join("golden")
}

#[track_caller]
fn check(name: &str, img: &Image) {
    let path = golden_dir().join(format!("{name}.png"));
    if std::env::var("EGREGIUM_BLESS").is_ok_and(|v| v == "1") {
        img.write_png(&path).expect("write golden picture");
        eprintln!("blessed {}", path.display());
        return;
    }
    let want = Image::read_png(&path).unwrap_or_else(|e| {
        panic!("{name}: {e}; create it with EGREGIUM_BLESS=1 (see tests/it/golden.rs)")
    });
    assert_eq!(
        (img.width(), img.height()),
        (want.width(), want.height()),
        "{name}: size"
    );
    let mut outliers = 0usize;
    let mut worst = 0;
    for y in 0..img.height() {
        for x in 0..img.width() {
            let d = diff(px(img, x, y), px(&want, x, y));
            worst = worst.max(d);
            if d > CHANNEL_TOLERANCE {
                outliers += 1;
            }
        }
    }
    let allowed = (OUTLIER_SHARE * f64::from(img.width() * img.height())) as usize;
    if outliers > allowed {
        let dir = std::env::temp_dir().join("egregium-render-golden");
        let _ = std::fs::create_dir_all(&dir);
        let actual = dir.join(format!("{name}.actual.png"));
        let _ = img.write_png(&actual);
        panic!(
            "{name}: {outliers} pixels differ by more than {CHANNEL_TOLERANCE} (at most \
             {allowed} may; worst {worst}); actual picture in {}",
            actual.display()
        );
    }
}

fn opts(w: u32, h: u32) -> RenderOptions {
    RenderOptions {
        size: (w, h),
        ..Default::default()
    }
}

#[test]
fn octahedron_iso_smooth() {
    check(
        "octahedron_iso_smooth",
        &render(&octahedron(), &opts(96, 96)),
    );
}

#[test]
fn octahedron_front_flat() {
    let o = RenderOptions {
        view: View::Front,
        shading: Shading::Flat,
        ..opts(64, 64)
    };
    check("octahedron_front_flat", &render(&octahedron(), &o));
}

#[test]
fn cube_quads_iso_flat_wireframe() {
    // Polygon edges only: no diagonal across the quads.
    let o = RenderOptions {
        shading: Shading::Flat,
        wireframe: Wireframe::Polygons,
        ..opts(96, 96)
    };
    check("cube_quads_iso_flat_wireframe", &render(&cube_quads(), &o));
}

/// A grid bent into a saddle, coloured by a signed field: diverging map, colour bar, red
/// boundary.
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

#[test]
fn saddle_diverging_colorbar_boundary() {
    let (soup, values) = saddle();
    let o = RenderOptions {
        view: View::Orbit {
            azimuth: 20.0,
            elevation: 30.0,
        },
        up: egregium_render::UpAxis::Z,
        scalar: Some(ScalarField::new(values)),
        colormap: ColorMap::Diverging,
        highlight: Highlight::Defects,
        ..opts(160, 112)
    };
    check("saddle_diverging_colorbar_boundary", &render(&soup, &o));
}

#[test]
fn torus_perspective_viridis() {
    let soup = torus(32, 16);
    let values = soup.positions.iter().map(|p| p[2]).collect();
    let o = RenderOptions {
        view: View::Orbit {
            azimuth: 30.0,
            elevation: 40.0,
        },
        projection: Projection::Perspective { fov_y: 35.0 },
        up: egregium_render::UpAxis::Z,
        scalar: Some(ScalarField::new(values)),
        colormap: ColorMap::Viridis,
        ..opts(128, 96)
    };
    check("torus_perspective_viridis", &render(&soup, &o));
}

#[test]
fn torus_turntable() {
    let o = RenderOptions {
        view: View::Turntable {
            views: 4,
            elevation: 25.0,
        },
        up: egregium_render::UpAxis::Z,
        ..opts(256, 64)
    };
    check("torus_turntable", &render(&torus(24, 12), &o));
}
