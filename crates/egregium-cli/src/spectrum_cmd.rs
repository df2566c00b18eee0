//! `egregium spectrum`: the smallest Laplace eigenpairs, a thin layer over egregium-geom.

use std::fmt::Write as _;
use std::io::Write;
use std::path::PathBuf;

use anyhow::{Context, Result, anyhow};
use clap::{Args, ValueEnum};
use egregium::core::VertexId;
use egregium_geom::robust::robust_laplacian_soup;
use egregium_geom::{
    MassKind, RobustOptions, RobustReport, SparseMatrix, SpectrumOptions, TriangleMesh,
    full_mass_matrix, mass_matrix, spectrum,
};
use serde::Serialize;

use crate::input::{ReadArgs, load};
use crate::numbers::num;
use crate::progress::Progress;

/// Arguments of `egregium spectrum`.
#[derive(Debug, Args)]
pub struct SpectrumArgs {
    /// The mesh file (.obj, .ply, .stl, .off).
    pub file: PathBuf,
    /// How many of the smallest eigenvalues.
    #[arg(long, default_value_t = 10)]
    pub k: usize,
    /// Which Laplacian.
    #[arg(long, value_enum, default_value_t = LaplacianArg::Cotan)]
    pub laplacian: LaplacianArg,
    /// Which mass matrix for the cotangent Laplacian (the robust one always uses its own
    /// barycentric mass).
    #[arg(long, value_enum, default_value_t = MassArg::MixedVoronoi)]
    pub mass: MassArg,
    /// Write the eigenvectors as CSV here (`vertex,phi0,phi1,...`, one row per input vertex
    /// in loading order, `nan` for unreferenced vertices). Replaced if it exists.
    #[arg(short = 'o', long = "output", value_name = "OUT.csv")]
    pub output: Option<PathBuf>,
    /// The cotangent operator of the half-edge mesh instead of the file's vertices: each fan
    /// of a non-manifold vertex is a vertex of its own (the fans are not coupled). The
    /// eigenvector CSV then has a row per fan after the input vertices, its `vertex` column
    /// naming the input vertex.
    #[arg(long)]
    pub split_non_manifold: bool,
    /// Print JSON on stdout (keys: input, laplacian, mass, vertices, n_vertices,
    /// n_unreferenced_vertices, n_components, k, eigenvalues, restarts, robust).
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub read: ReadArgs,
}

/// A Laplacian named on the command line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum LaplacianArg {
    /// The cotangent Laplacian of the mesh (libigl's cotmatrix, negated).
    Cotan,
    /// Sharp and Crane's robust Laplacian (intrinsic Delaunay on the tufted cover), for
    /// non-manifold and badly shaped meshes.
    Robust,
}

/// A mass matrix named on the command line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum MassArg {
    /// Mixed Voronoi areas (libigl's VORONOI).
    MixedVoronoi,
    /// A third of each face's area per corner.
    Barycentric,
    /// The full (consistent) finite-element mass `∫ φ_i φ_j` (libigl's FULL): not
    /// diagonal; eigenvalues converge from above, where the lumped ones tend to lie below.
    Full,
}

/// What `spectrum --json` prints.
#[derive(Debug, Serialize)]
pub(crate) struct SpectrumJson {
    input: String,
    laplacian: &'static str,
    mass: &'static str,
    /// `file` (the file's vertices) or `split` (`--split-non-manifold`: one row per fan).
    vertices: &'static str,
    n_vertices: usize,
    n_unreferenced_vertices: usize,
    n_components: usize,
    k: usize,
    eigenvalues: Vec<f64>,
    restarts: usize,
    robust: Option<RobustJson>,
}

/// The robust Laplacian's report.
#[derive(Debug, Serialize)]
struct RobustJson {
    flips: usize,
    nonmanifold_edges: usize,
    boundary_edges: usize,
    skipped_triangles: usize,
    mollify_shift: f64,
    area: f64,
}

impl From<&RobustReport> for RobustJson {
    fn from(r: &RobustReport) -> Self {
        Self {
            flips: r.flips,
            nonmanifold_edges: r.nonmanifold_edges,
            boundary_edges: r.boundary_edges,
            skipped_triangles: r.skipped_triangles,
            mollify_shift: r.mollify_shift,
            area: r.area,
        }
    }
}

/// The operator pair, how its rows map to input vertices, and the robust report.
struct Operator {
    l: SparseMatrix,
    m: SparseMatrix,
    /// Per CSV row: the input vertex it names and the operator's row (`None` when the
    /// vertex is in no face).
    row: Vec<(usize, Option<usize>)>,
    robust: Option<RobustReport>,
}

fn operator(
    args: &SpectrumArgs,
    soup: &egregium::core::PolygonSoup,
    name: &str,
) -> Result<Operator> {
    let mut used = vec![false; soup.n_vertices()];
    soup.polygons()
        .flatten()
        .for_each(|&v| used[v as usize] = true);
    let row = |i: usize| (i, used[i].then_some(i));
    match args.laplacian {
        LaplacianArg::Robust => {
            let r = robust_laplacian_soup(soup, &RobustOptions::default()).map_err(named(name))?;
            Ok(Operator {
                l: r.laplacian,
                m: r.mass,
                row: (0..soup.n_vertices()).map(row).collect(),
                robust: Some(r.report),
            })
        }
        LaplacianArg::Cotan => {
            let tm = TriangleMesh::from_soup(soup).map_err(named(name))?;
            let file = tm.geometry().map_err(named(name))?;
            // The file's vertices by default; the half-edge mesh's (input vertices first,
            // split fans after them) on request.
            let g = if args.split_non_manifold {
                file.split()
            } else {
                &file
            };
            let m = match args.mass {
                MassArg::MixedVoronoi => mass_matrix(g, MassKind::MixedVoronoi),
                MassArg::Barycentric => mass_matrix(g, MassKind::Barycentric),
                MassArg::Full => full_mass_matrix(g),
            };
            let mut rows: Vec<_> = (0..tm.n_input_vertices()).map(row).collect();
            rows.extend(
                (tm.n_input_vertices()..g.n_vertices())
                    .map(|v| (tm.mesh.vertex_origin(VertexId(v as u32)).idx(), Some(v))),
            );
            Ok(Operator {
                l: g.cotan_laplacian().clone(),
                m,
                row: rows,
                robust: None,
            })
        }
    }
}

/// The library error with the file name in front (one line).
fn named(name: &str) -> impl Fn(egregium_geom::Error) -> anyhow::Error + '_ {
    move |e| anyhow!("{name}: {e}")
}

/// The spectrum `spectrum` computes for `args` on a loaded soup, and what its `--json`
/// prints (the one computation `batch --analysis spectrum:K` runs too, with the default
/// options and `--k K`). `name` is the file as messages name it.
pub(crate) fn spectrum_of(
    args: &SpectrumArgs,
    soup: &egregium::core::PolygonSoup,
    name: &str,
) -> Result<SpectrumResult> {
    let mut progress = Progress::new("spectrum");
    progress.step("Laplacian");
    let op = operator(args, soup, name)?;
    progress.step(&format!("{} eigenpairs", args.k));
    let s = spectrum(&op.l, &op.m, args.k, &SpectrumOptions::default()).map_err(|e| {
        let hint = match (&e, args.laplacian) {
            // An indefinite cotan Laplacian (degenerate faces): the robust one is PSD.
            (egregium_geom::Error::Factorization { .. }, LaplacianArg::Cotan) => {
                " (try --laplacian robust)"
            }
            _ => "",
        };
        anyhow!("{name}: {e}{hint}")
    })?;
    progress.done();
    let (laplacian, mass) = match (args.laplacian, args.mass) {
        (LaplacianArg::Robust, _) => ("robust", "barycentric"),
        (LaplacianArg::Cotan, MassArg::MixedVoronoi) => ("cotan", "mixed_voronoi"),
        (LaplacianArg::Cotan, MassArg::Barycentric) => ("cotan", "barycentric"),
        (LaplacianArg::Cotan, MassArg::Full) => ("cotan", "full"),
    };
    let j = SpectrumJson {
        input: name.to_owned(),
        laplacian,
        mass,
        vertices: match (args.laplacian, args.split_non_manifold) {
            (LaplacianArg::Cotan, true) => "split",
            _ => "file",
        },
        n_vertices: op.row.len(),
        n_unreferenced_vertices: op.row.iter().filter(|r| r.1.is_none()).count(),
        n_components: s.n_components,
        k: args.k,
        eigenvalues: s.values,
        restarts: s.restarts,
        robust: op.robust.as_ref().map(RobustJson::from),
    };
    Ok(SpectrumResult {
        json: j,
        vectors: s.vectors,
        rows: op.row,
    })
}

/// What [`spectrum_of`] computes.
pub(crate) struct SpectrumResult {
    /// What `--json` prints.
    pub json: SpectrumJson,
    /// The eigenvectors, one per eigenvalue, indexed by operator row.
    pub vectors: Vec<Vec<f64>>,
    /// Per CSV row: the input vertex and its operator row (`None`: in no face).
    pub rows: Vec<(usize, Option<usize>)>,
}

/// `egregium spectrum`.
pub fn spectrum_cmd(args: &SpectrumArgs, out: &mut dyn Write) -> Result<()> {
    let name = args.file.display().to_string();
    let loaded = load(&args.file, &args.read)?;
    let SpectrumResult {
        json: j,
        vectors,
        rows,
    } = spectrum_of(args, &loaded.soup, &name)?;
    if let Some(o) = &args.output {
        let mut csv = String::from("vertex");
        (0..j.eigenvalues.len()).for_each(|j| {
            let _ = write!(csv, ",phi{j}");
        });
        csv.push('\n');
        for (v, r) in &rows {
            let _ = write!(csv, "{v}");
            for x in &vectors {
                let _ = write!(csv, ",{}", num(r.map_or(f64::NAN, |r| x[r])));
            }
            csv.push('\n');
        }
        std::fs::write(o, csv).with_context(|| o.display().to_string())?;
    }
    if args.json {
        serde_json::to_writer_pretty(&mut *out, &j)?;
        writeln!(out)?;
    } else {
        writeln!(
            out,
            "{name}: {} smallest eigenvalues of L φ = λ M φ ({} Laplacian, {} mass, {} components)",
            j.eigenvalues.len(),
            j.laplacian,
            j.mass,
            j.n_components
        )?;
        for (i, v) in j.eigenvalues.iter().enumerate() {
            writeln!(out, "{i:>4}  {}", num(*v))?;
        }
        if let Some(o) = &args.output {
            writeln!(out, "eigenvectors -> {}", o.display())?;
        }
    }
    Ok(())
}
