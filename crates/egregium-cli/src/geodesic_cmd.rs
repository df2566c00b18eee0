//! `egregium geodesic`: distances from source vertices, a thin layer over
//! `egregium_geom::soup_geodesic`.

use std::fmt::Write as _;
use std::io::Write;
use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::{Args, ValueEnum};
use egregium_geom::{GeodesicMethod, HeatBoundary, HeatLaplacian, HeatOptions, soup_geodesic};
use serde::Serialize;

use crate::input::{ReadArgs, load};
use crate::numbers::num;
use crate::progress::Progress;

/// Arguments of `egregium geodesic`.
#[derive(Debug, Args)]
pub struct GeodesicArgs {
    /// The mesh file (.obj, .ply, .stl, .off).
    pub file: PathBuf,
    /// The source vertices (0-based ids in loading order), comma-separated.
    #[arg(long, value_name = "V[,V...]", value_delimiter = ',', required = true)]
    pub source: Vec<u32>,
    /// How to measure: the heat method, or shortest paths along the edges.
    #[arg(long, value_enum, default_value_t = MethodArg::Heat)]
    pub method: MethodArg,
    /// Heat method: m in the time step t = m·h² (h the mean edge length).
    #[arg(long, default_value_t = 1.0, value_name = "M")]
    pub time_factor: f64,
    /// Heat method: the boundary condition of the heat flow on meshes with boundary.
    #[arg(long, value_enum, default_value_t = BoundaryArg::Average)]
    pub boundary: BoundaryArg,
    /// Heat method: the Laplacian, robust (intrinsic Delaunay, as potpourri3d) or cotan.
    #[arg(long, value_enum, default_value_t = LaplacianArg::Robust)]
    pub laplacian: LaplacianArg,
    /// Heat method: s in the Poisson step (L + s·I) φ = b; 0 solves it exactly, else s
    /// must lie in 1e-12..=1e-2.
    /// potpourri3d / geometry-central use 1e-6 (with `--boundary neumann` this reproduces
    /// their distances); the shift biases distances on fine meshes.
    #[arg(long, default_value_t = 0.0, value_name = "S")]
    pub poisson_shift: f64,
    /// Write the per-vertex CSV here (replaced if it exists) instead of to stdout.
    #[arg(short = 'o', long = "output", value_name = "OUT.csv")]
    pub output: Option<PathBuf>,
    /// Print a JSON summary on stdout instead of the CSV; with -o the CSV still goes to OUT.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub read: ReadArgs,
}

/// A distance method named on the command line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum MethodArg {
    /// The heat method (Crane et al. 2013).
    Heat,
    /// Exact shortest paths along the mesh edges (Dijkstra).
    Graph,
}

/// A heat-flow boundary condition named on the command line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum BoundaryArg {
    /// The mean of the Neumann and Dirichlet solutions (the paper's recommendation).
    Average,
    /// Zero normal derivative.
    Neumann,
    /// Zero heat on the boundary.
    Dirichlet,
}

/// A heat-method Laplacian named on the command line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum LaplacianArg {
    /// The intrinsic Delaunay triangulation of the mollified tufted cover (Sharp and Crane).
    Robust,
    /// The cotangent Laplacian of the mesh itself.
    Cotan,
}

impl GeodesicArgs {
    /// The library's method and options.
    pub fn method(&self) -> GeodesicMethod {
        match self.method {
            MethodArg::Graph => GeodesicMethod::Graph,
            MethodArg::Heat => GeodesicMethod::Heat(HeatOptions {
                time_factor: self.time_factor,
                boundary: match self.boundary {
                    BoundaryArg::Average => HeatBoundary::Average,
                    BoundaryArg::Neumann => HeatBoundary::Neumann,
                    BoundaryArg::Dirichlet => HeatBoundary::Dirichlet,
                },
                laplacian: match self.laplacian {
                    LaplacianArg::Robust => HeatLaplacian::Robust,
                    LaplacianArg::Cotan => HeatLaplacian::Cotan,
                },
                poisson_shift: self.poisson_shift,
                ..HeatOptions::default()
            }),
        }
    }
}

/// What `geodesic --json` prints.
#[derive(Debug, Serialize)]
struct GeodesicSummary<'a> {
    input: String,
    method: MethodArg,
    sources: &'a [u32],
    n_vertices: usize,
    /// Vertices no source reaches (other components): `inf` in the CSV.
    n_unreachable: usize,
    /// Vertices in no face: `nan` in the CSV.
    n_unreferenced: usize,
    /// The largest finite distance (`null` if none).
    max_distance: Option<f64>,
    /// The mean finite distance (`null` if none).
    mean_distance: Option<f64>,
}

/// A distance as CSV text: `inf` for unreachable, `nan` for unreferenced vertices.
fn cell(x: f64) -> String {
    if x == f64::INFINITY {
        "inf".to_owned()
    } else {
        num(x)
    }
}

/// `egregium geodesic`.
pub fn geodesic(args: &GeodesicArgs, out: &mut dyn Write) -> Result<()> {
    let name = args.file.display().to_string();
    let loaded = load(&args.file, &args.read)?;
    let mut progress = Progress::new("geodesic");
    progress.step("distances");
    let d = soup_geodesic(&loaded.soup, &args.source, &args.method())
        // The library error names the bad source or element; the file goes in front.
        .map_err(|e| anyhow::anyhow!("{name}: {e}"))?;
    progress.done();
    let csv = || {
        let mut s = String::with_capacity(24 * (d.len() + 1));
        s.push_str("vertex,distance\n");
        for (v, x) in d.iter().enumerate() {
            let _ = writeln!(s, "{v},{}", cell(*x));
        }
        s
    };
    if let Some(o) = &args.output {
        std::fs::write(o, csv()).with_context(|| o.display().to_string())?;
    }
    if args.json {
        let finite: Vec<f64> = d.iter().copied().filter(|x| x.is_finite()).collect();
        let summary = GeodesicSummary {
            input: name,
            method: args.method,
            sources: &args.source,
            n_vertices: d.len(),
            n_unreachable: d.iter().filter(|x| **x == f64::INFINITY).count(),
            n_unreferenced: d.iter().filter(|x| x.is_nan()).count(),
            max_distance: finite.iter().copied().reduce(f64::max),
            mean_distance: (!finite.is_empty())
                .then(|| finite.iter().sum::<f64>() / finite.len() as f64),
        };
        serde_json::to_writer_pretty(&mut *out, &summary)?;
        writeln!(out)?;
    } else if let Some(o) = &args.output {
        writeln!(
            out,
            "{name} -> {}: {} vertices (distance)",
            o.display(),
            d.len()
        )?;
    } else {
        out.write_all(csv().as_bytes())?;
    }
    Ok(())
}
