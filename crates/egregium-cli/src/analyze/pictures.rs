//! The report's PNG pictures, rendered by egregium-render (640×480, 2× supersampled):
//!
//! - `shaded_front.png`, `shaded_side.png`, `shaded_top.png`, `shaded_iso.png`: smooth
//!   shading, orthographic;
//! - `gaussian.png`, `mean.png` (when the curvatures could be computed): iso view, the
//!   diverging map centred at zero over the robust (2–98th percentile) range, with the
//!   colour bar;
//! - `defects.png` (when the mesh has boundary or non-manifold edges): iso view with the
//!   polygons' wireframe (up to 20 000 faces), boundary edges in red and non-manifold edges in orange.

use egregium::core::PolygonSoup;
use egregium::core::diagnosis::Diagnosis;
use egregium_render::{
    ColorMap, Highlight, RenderOptions, ScalarField, View, Wireframe, render_with_report,
};
use serde::Serialize;

use super::viewer::{Field, map_name};
use crate::progress::Progress;

/// Size of every picture.
const SIZE: (u32, u32) = (640, 480);

/// Most faces for which the defect picture overlays the wireframe.
const MAX_WIREFRAME_FACES: usize = 20_000;

/// A rendered picture.
pub struct Picture {
    /// File name in the report folder.
    pub file: String,
    /// Title for people.
    pub title: String,
    /// What it shows, one sentence (ranges, counts).
    pub caption: String,
    /// The PNG bytes, or why it could not be encoded.
    pub png: Result<Vec<u8>, egregium_render::Error>,
}

/// A picture in `report.json`.
#[derive(Debug, Serialize)]
pub struct PictureInfo {
    /// File name in the report folder.
    pub file: String,
    /// Title.
    pub title: String,
    /// Caption.
    pub caption: String,
    /// Width and height in pixels.
    pub size: (u32, u32),
}

impl Picture {
    /// Its entry in `report.json` (only for pictures that were written).
    pub fn info(&self) -> Option<PictureInfo> {
        self.png.as_ref().ok().map(|_| PictureInfo {
            file: self.file.clone(),
            title: self.title.clone(),
            caption: self.caption.clone(),
            size: SIZE,
        })
    }
}

/// What to render.
struct Plan {
    file: String,
    title: String,
    opts: RenderOptions,
}

/// Renders every picture the mesh calls for.
pub fn render_all(
    soup: &PolygonSoup,
    diagnosis: &Diagnosis,
    fields: &[Field],
    progress: &mut Progress,
) -> Vec<Picture> {
    plans(diagnosis, fields)
        .into_iter()
        .map(|plan| {
            progress.step(&format!("picture {}", plan.file));
            let (image, report) = render_with_report(soup, &plan.opts);
            let mut caption = format!(
                "{} of {} triangles drawn",
                report.n_drawn(),
                report.n_triangles
            );
            if let (Some((lo, hi)), Some(map)) = (report.scalar_range, report.colormap) {
                caption += &format!(
                    "; {} map from {lo:.4e} to {hi:.4e} (2nd–98th percentile)",
                    map_name(map)
                );
            }
            if report.n_nan_values > 0 {
                caption += &format!("; {} vertices without a value (grey)", report.n_nan_values);
            }
            if plan.opts.highlight == Highlight::Defects {
                caption += &format!(
                    "; {} boundary edges (red), {} non-manifold edges (orange)",
                    report.n_boundary_edges, report.n_nonmanifold_edges
                );
            }
            Picture {
                file: plan.file,
                title: plan.title,
                caption,
                png: image.to_png_bytes(),
            }
        })
        .collect()
}

fn plans(diagnosis: &Diagnosis, fields: &[Field]) -> Vec<Plan> {
    let base = RenderOptions {
        size: SIZE,
        ..RenderOptions::default()
    };
    let mut plans: Vec<Plan> = [
        ("front", View::Front),
        ("side", View::Side),
        ("top", View::Top),
        ("iso", View::Iso),
    ]
    .into_iter()
    .map(|(name, view)| Plan {
        file: format!("shaded_{name}.png"),
        title: format!("Shaded, {name} view"),
        opts: RenderOptions {
            view,
            ..base.clone()
        },
    })
    .collect();
    for f in fields
        .iter()
        .filter(|f| matches!(f.key, "gaussian" | "mean"))
    {
        plans.push(Plan {
            file: format!("{}.png", f.key),
            title: capitalised(f.label),
            opts: RenderOptions {
                scalar: Some(ScalarField::new(f.values.clone())),
                colormap: ColorMap::Diverging,
                ..base.clone()
            },
        });
    }
    if diagnosis.n_boundary_edges > 0 || diagnosis.n_nonmanifold_edges > 0 {
        plans.push(Plan {
            file: "defects.png".to_owned(),
            title: "Defects: boundary and non-manifold edges".to_owned(),
            opts: RenderOptions {
                // On dense meshes the wireframe would hide the surface and the highlights.
                wireframe: if diagnosis.n_faces <= MAX_WIREFRAME_FACES {
                    Wireframe::Polygons
                } else {
                    Wireframe::None
                },
                highlight: Highlight::Defects,
                ..base
            },
        });
    }
    plans
}

fn capitalised(s: &str) -> String {
    let mut c = s.chars();
    c.next()
        .map(|f| f.to_uppercase().chain(c).collect())
        .unwrap_or_default()
}
