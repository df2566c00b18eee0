//! `egregium render`: a mesh file to a PNG picture, through egregium-render.

use std::io::{self, Write};
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use clap::{Args, ValueEnum};
use egregium_render::{
    ColorMap, Highlight, Projection, RenderOptions, ScalarField, ScalarRange, Shading, UpAxis,
    View, Wireframe,
};

use crate::input::{Input, ReadArgs, non_finite};

/// Arguments of `egregium render`.
#[derive(Debug, Args)]
pub struct RenderArgs {
    /// The mesh file (.obj, .ply, .stl, .off).
    pub file: PathBuf,
    /// The PNG file to write (replaced if it exists).
    #[arg(short, long, value_name = "OUT.png")]
    pub output: PathBuf,
    /// Colour the surface by a per-vertex field: `gaussian`, `mean`, `k1` or `k2` curvature
    /// (computed as `egregium curvature` does), `geodesic` (with `--source`), or `CSV:COLUMN`, the column named COLUMN of a CSV
    /// file with a header row and one row per vertex in loading order (empty or `nan` cells
    /// are drawn grey). Signed fields get the diverging map centred at zero.
    #[arg(long, value_name = "gaussian|mean|k1|k2|geodesic|CSV:COLUMN")]
    pub scalar: Option<String>,
    /// The source vertices of `--scalar geodesic` (heat-method distance, as `egregium
    /// geodesic` computes it; unreachable vertices are grey), comma-separated ids.
    #[arg(long, value_name = "V[,V...]", value_delimiter = ',')]
    pub source: Vec<u32>,
    /// Which view: front, side, top, iso or a turntable strip of --views views.
    #[arg(long, value_enum, default_value_t = ViewArg::Iso)]
    pub view: ViewArg,
    /// Number of views of the turntable.
    #[arg(long, default_value_t = 8, value_name = "N")]
    pub views: u32,
    /// Picture size in pixels, WIDTHxHEIGHT (default 1024x768; for a turntable 256 per view
    /// by 256).
    #[arg(long, value_name = "WxH", value_parser = parse_size)]
    pub size: Option<(u32, u32)>,
    /// Overlay the polygons' edges.
    #[arg(long)]
    pub wireframe: bool,
    /// Draw boundary edges in red and non-manifold edges in orange.
    #[arg(long)]
    pub highlight_defects: bool,
    /// Flat shading (one normal per triangle) instead of smooth.
    #[arg(long)]
    pub flat: bool,
    /// Perspective camera instead of orthographic.
    #[arg(long)]
    pub perspective: bool,
    /// Colour map of --scalar.
    #[arg(long, value_enum, default_value_t = ColormapArg::Auto)]
    pub colormap: ColormapArg,
    /// Value range of the colour map of --scalar: `robust` (the 2nd to 98th percentile of
    /// the finite values, so a few outliers do not wash out the picture), `full` (smallest to
    /// largest), `pLOW,pHIGH` (percentiles 0–100, e.g. `p5,p95`) or `MIN,MAX` (fixed values,
    /// e.g. `0,1.5` to compare pictures on one scale). The diverging map makes it symmetric
    /// about 0.
    #[arg(long, value_name = "robust|full|pLOW,pHIGH|MIN,MAX", value_parser = parse_range,
          default_value = "robust", allow_hyphen_values = true, requires = "scalar")]
    pub range: ScalarRange,
    /// Which axis points up.
    #[arg(long, value_enum, default_value_t = UpArg::Y)]
    pub up: UpArg,
    /// Samples per pixel along each axis (anti-aliasing), 1 to 8.
    #[arg(long, default_value_t = 3, value_parser = clap::value_parser!(u32).range(1..=8))]
    pub supersample: u32,
    #[command(flatten)]
    pub read: ReadArgs,
    /// Keep NaN and infinite coordinates (with a warning; their faces are not drawn)
    /// instead of failing on them.
    #[arg(long)]
    pub keep_non_finite: bool,
}

/// A view named on the command line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum ViewArg {
    /// From the front.
    Front,
    /// From the right side.
    Side,
    /// From above.
    Top,
    /// Isometric.
    Iso,
    /// Views all round, side by side.
    Turntable,
}

/// A colour map named on the command line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum ColormapArg {
    /// Diverging for signed fields, viridis otherwise.
    Auto,
    /// Sequential viridis.
    Viridis,
    /// Diverging blue-white-red, centred at zero.
    Diverging,
}

/// The up axis named on the command line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum UpArg {
    /// +Y up (OBJ convention).
    Y,
    /// +Z up (CAD, STL).
    Z,
}

/// Where the values of `--scalar` come from.
#[derive(Debug, PartialEq)]
enum Scalar {
    /// A curvature computed from the mesh.
    Gaussian,
    /// See [`Scalar::Gaussian`].
    Mean,
    /// The larger principal curvature (as `egregium curvature` computes it).
    K1,
    /// The smaller principal curvature.
    K2,
    /// The heat-method distance from `--source`.
    Geodesic,
    /// A column of a CSV file.
    Csv(PathBuf, String),
}

fn parse_size(s: &str) -> Result<(u32, u32), String> {
    let (w, h) = s
        .split_once(['x', 'X'])
        .ok_or_else(|| format!("expected WIDTHxHEIGHT, e.g. 800x600, got {s:?}"))?;
    let parse = |t: &str| {
        t.trim()
            .parse::<u32>()
            .ok()
            .filter(|&v| (1..=8192).contains(&v))
            .ok_or_else(|| format!("size {t:?} is not a whole number from 1 to 8192"))
    };
    Ok((parse(w)?, parse(h)?))
}

/// Reads column `column` of a CSV file: a header row of names, then one row per vertex.
fn read_scalar_csv(path: &Path, column: &str, n_vertices: usize) -> Result<Vec<f64>> {
    let text =
        std::fs::read_to_string(path).map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?;
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty());
    let (_, header) = lines
        .next()
        .with_context(|| format!("{}: empty CSV file", path.display()))?;
    let unquote = |s: &str| s.trim().trim_matches('"').to_owned();
    let names: Vec<String> = header.split(',').map(unquote).collect();
    let col = names.iter().position(|n| n == column).with_context(|| {
        format!(
            "{}: no column {column:?} (columns: {})",
            path.display(),
            names.join(", ")
        )
    })?;
    let mut values = Vec::with_capacity(n_vertices);
    for (i, line) in lines {
        let cell = line.split(',').nth(col).map(unquote).unwrap_or_default();
        let v = if cell.is_empty() || cell.eq_ignore_ascii_case("nan") {
            f64::NAN
        } else {
            cell.parse::<f64>().map_err(|_| {
                anyhow::anyhow!(
                    "{}: {cell:?} in column {column:?} is not a number (line {})",
                    path.display(),
                    i + 1
                )
            })?
        };
        values.push(v);
    }
    if values.len() != n_vertices {
        bail!(
            "{}: {} rows of values, but the mesh has {n_vertices} vertices (one row per \
             vertex, in loading order)",
            path.display(),
            values.len()
        );
    }
    Ok(values)
}

/// A built-in field name, or `CSV:COLUMN` split at its last colon.
fn scalar_source(spec: &str) -> Result<Scalar> {
    match spec.to_ascii_lowercase().as_str() {
        "gaussian" => return Ok(Scalar::Gaussian),
        "mean" => return Ok(Scalar::Mean),
        "k1" => return Ok(Scalar::K1),
        "k2" => return Ok(Scalar::K2),
        "geodesic" => return Ok(Scalar::Geodesic),
        _ => {}
    }
    match spec.rsplit_once(':') {
        Some((file, column)) if !file.is_empty() && !column.is_empty() => {
            Ok(Scalar::Csv(PathBuf::from(file), column.to_owned()))
        }
        _ => bail!(
            "--scalar {spec:?}: expected gaussian, mean, k1, k2, geodesic (with --source) or \
             CSV:COLUMN, e.g. curvature.csv:mean"
        ),
    }
}

/// The per-vertex values of `--scalar`, one per input vertex.
fn scalar_values(
    source: &Scalar,
    soup: &egregium::core::PolygonSoup,
    name: &str,
    sources: &[u32],
) -> Result<Vec<f64>> {
    let curvature = || egregium_geom::soup_curvatures(soup).with_context(|| name.to_owned());
    Ok(match source {
        Scalar::Gaussian => curvature()?.curvatures.gaussian,
        Scalar::Mean => curvature()?.curvatures.mean,
        Scalar::K1 => curvature()?.principal.k1,
        Scalar::K2 => curvature()?.principal.k2,
        Scalar::Geodesic => {
            if sources.is_empty() {
                bail!("--scalar geodesic needs --source V[,V...]");
            }
            let method = egregium_geom::GeodesicMethod::default();
            egregium_geom::soup_geodesic(soup, sources, &method)
                .map_err(|e| anyhow::anyhow!("{name}: {e}"))?
        }
        Scalar::Csv(csv, column) => read_scalar_csv(csv, column, soup.n_vertices())?,
    })
}

/// Parses `--range`: `robust`, `full`, `pLOW,pHIGH` or `MIN,MAX`.
fn parse_range(s: &str) -> Result<ScalarRange, String> {
    match s {
        "robust" => return Ok(ScalarRange::Robust),
        "full" => return Ok(ScalarRange::Full),
        _ => {}
    }
    let expected = || {
        format!(
            "{s:?}: expected robust, full, pLOW,pHIGH (percentiles, 0 <= LOW < HIGH <= 100) or MIN,MAX (finite, MIN < MAX)"
        )
    };
    let (a, b) = s.split_once(',').ok_or_else(expected)?;
    let (a, b) = (a.trim(), b.trim());
    let percent = |x: &str| x.strip_prefix('p').and_then(|v| v.parse::<f64>().ok());
    let number = |x: &str| x.parse::<f64>().ok().filter(|v| v.is_finite());
    if let (Some(low), Some(high)) = (percent(a), percent(b)) {
        if (0.0..=100.0).contains(&low) && (0.0..=100.0).contains(&high) && low < high {
            return Ok(ScalarRange::Percentile { low, high });
        }
    } else if let (Some(min), Some(max)) = (number(a), number(b))
        && min < max
    {
        return Ok(ScalarRange::Fixed { min, max });
    }
    Err(expected())
}

/// `egregium render`.
pub fn render(args: &RenderArgs, out: &mut dyn Write) -> Result<()> {
    let scalar_spec = args.scalar.as_deref().map(scalar_source).transpose()?;
    let input = Input::read(&args.file, &args.read, non_finite(args.keep_non_finite))?;
    let name = &input.name;
    let soup = &input.loaded.soup;
    let scalar = match &scalar_spec {
        Some(source) => Some(ScalarField {
            values: scalar_values(source, soup, name, &args.source)?,
            range: args.range,
        }),
        None => None,
    };
    let view = match args.view {
        ViewArg::Front => View::Front,
        ViewArg::Side => View::Side,
        ViewArg::Top => View::Top,
        ViewArg::Iso => View::Iso,
        ViewArg::Turntable => View::Turntable {
            views: args.views.clamp(1, 64),
            elevation: 20.0,
        },
    };
    let size = args.size.unwrap_or(match view {
        View::Turntable { views, .. } => (256 * views, 256),
        _ => (1024, 768),
    });
    let opts = RenderOptions {
        size,
        view,
        projection: if args.perspective {
            Projection::Perspective { fov_y: 30.0 }
        } else {
            Projection::Orthographic
        },
        up: match args.up {
            UpArg::Y => UpAxis::Y,
            UpArg::Z => UpAxis::Z,
        },
        shading: if args.flat {
            Shading::Flat
        } else {
            Shading::Smooth
        },
        wireframe: if args.wireframe {
            Wireframe::Polygons
        } else {
            Wireframe::None
        },
        highlight: if args.highlight_defects {
            Highlight::Defects
        } else {
            Highlight::None
        },
        scalar,
        colormap: match args.colormap {
            ColormapArg::Auto => ColorMap::Auto,
            ColormapArg::Viridis => ColorMap::Viridis,
            ColormapArg::Diverging => ColorMap::Diverging,
        },
        supersample: args.supersample,
        ..RenderOptions::default()
    };
    let (image, report) = egregium_render::render_with_report(soup, &opts);
    image.write_png(&args.output)?;
    if report.is_empty() {
        let _ = writeln!(
            io::stderr(),
            "egregium: warning: {name}: nothing to draw (no face with three distinct, finite, \
             non-collinear corners); wrote a blank picture"
        );
    }
    write!(
        out,
        "{name} -> {}: {}x{}, {} of {} triangles drawn",
        args.output.display(),
        image.width(),
        image.height(),
        report.n_drawn(),
        report.n_triangles
    )?;
    if let (Some((lo, hi)), Some(map)) = (report.scalar_range, report.colormap) {
        let map = if map == ColorMap::Diverging {
            "diverging"
        } else {
            "viridis"
        };
        write!(out, ", {map} {lo:.6e} to {hi:.6e}")?;
    }
    if report.n_nan_values > 0 {
        write!(
            out,
            ", {} vertices without a value (grey)",
            report.n_nan_values
        )?;
    }
    if args.highlight_defects {
        write!(
            out,
            ", {} boundary and {} non-manifold edges",
            report.n_boundary_edges, report.n_nonmanifold_edges
        )?;
    }
    writeln!(out)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_and_scalar_specs_parse() {
        assert_eq!(parse_size("800x600"), Ok((800, 600)));
        assert_eq!(parse_size("64X48"), Ok((64, 48)));
        assert!(parse_size("0x10").is_err());
        assert!(parse_size("800").is_err());
        assert!(parse_size("axb").is_err());
        assert_eq!(
            scalar_source("C:\\data\\k.csv:mean").unwrap(),
            Scalar::Csv(PathBuf::from("C:\\data\\k.csv"), "mean".into())
        );
        assert_eq!(scalar_source("Gaussian").unwrap(), Scalar::Gaussian);
        assert_eq!(scalar_source("mean").unwrap(), Scalar::Mean);
        assert_eq!(scalar_source("K1").unwrap(), Scalar::K1);
        assert_eq!(scalar_source("k2").unwrap(), Scalar::K2);
        assert_eq!(scalar_source("geodesic").unwrap(), Scalar::Geodesic);
        assert!(scalar_source("values.csv").is_err());
        assert!(scalar_source("values.csv:").is_err());
    }
}
