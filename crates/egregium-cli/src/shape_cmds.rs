//! The shape-analysis commands (issue 4): `normalize`, `symmetry` and `align`, thin over
//! egregium-shape.
//!
//! JSON keys (stable):
//! - `normalize --json`: `input`, `output`, `center`, `scale_by`, `rotate`, `pca`, then the
//!   members of `egregium_shape::Normalization`: `transform` (the 4×4 matrix applied,
//!   row-major, on column vectors `(x, y, z, 1)`), `centroid`, `scale`, `rotation` (rows:
//!   the principal axes), `eigenvalues` (descending, input units², `null` without PCA),
//!   `skewness`, `sign_rules`, `sphere` (`null` unless `--scale minsphere`), `ambiguities`
//!   (a list of `{"kind": "close_eigenvalues", "axes": [i, j], "relative_gap": g}` and
//!   `{"kind": "sign_undetermined", "axis": i, "skewness": k, "resolved_by": rule}`),
//!   `symmetry` (`null` unless `--rotate symmetry`, else as `symmetry --json`'s `planes`,
//!   `center`, `sigma`).
//! - `symmetry --json`: `input`, `planes` (three, by decreasing score: each
//!   `{"plane": {"normal": [x, y, z], "offset": d}, "score": s}`, the plane `normal·x = d`,
//!   normal unit with its largest-magnitude component positive, score in [0, 1]),
//!   `center` (where the planes meet), `sigma` (the distance scale of the scores, input
//!   units).
//! - `align --json`: `source`, `target`, `output` (or `null`), `n_points`, `scaling`,
//!   `reflection`, `transform` (4×4, source → target), `rotation`, `scale`, `translation`,
//!   `reflected`, `residual` (sum of squared distances), `rms` (the Procrustes distance of
//!   the fit, target units), `kendall_distance`, `full_procrustes_distance`,
//!   `partial_procrustes_distance` (of the shapes, size-free).

use std::io::{self, Write};
use std::path::{Path, PathBuf};

use anyhow::{Result, anyhow};
use clap::{Args, ValueEnum};
use egregium::core::PolygonSoup;
use egregium::io::{Format, WriteOptions};
use egregium_shape::{
    AlignmentSummary, Center, Moments, Normalization, NormalizeOptions, ProcrustesOptions,
    Reflection, Rotate, Scale, Scaling, Symmetry, SymmetryOptions, normalize, symmetry,
};
use serde::Serialize;

use crate::input::{ReadArgs, load};

/// Arguments of `egregium normalize`.
#[derive(Debug, Args)]
pub struct NormalizeArgs {
    /// The mesh file (.obj, .ply, .stl, .off).
    pub file: PathBuf,
    /// Where to write the normalized mesh (format by extension; every attribute kept,
    /// normals rotated with the shape).
    #[arg(short, long, value_name = "OUT")]
    pub output: PathBuf,
    /// The point moved to the origin: the surface (area) centroid, the vertex mean, the
    /// Voronoi-weighted vertex mean, or the centroid of the enclosed solid (closed meshes).
    #[arg(long, value_enum, default_value_t = CenterArg::Area)]
    pub center: CenterArg,
    /// The size made 1: surface area, bounding-sphere radius about the centre, minimal
    /// enclosing sphere radius, or none.
    #[arg(long, value_enum, default_value_t = ScaleArg::Area)]
    pub scale: ScaleArg,
    /// The rotation: principal axes onto x, y, z (largest variance first), the normals of
    /// the principal symmetry planes (most symmetric first), or none.
    #[arg(long, value_enum, default_value_t = RotateArg::Pca)]
    pub rotate: RotateArg,
    /// What the PCA measures: the continuous surface (area-weighted) or the vertices.
    #[arg(long, value_enum, default_value_t = PcaArg::Surface)]
    pub pca: PcaArg,
    /// Print the transform, eigenvalues and ambiguities as pretty JSON and nothing else on
    /// stdout.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub read: ReadArgs,
}

/// Arguments of `egregium symmetry`.
#[derive(Debug, Args)]
pub struct SymmetryArgs {
    /// The mesh file (.obj, .ply, .stl, .off).
    pub file: PathBuf,
    /// Area-uniform surface samples that stand for the surface: more find the planes more
    /// finely and take longer. At most 5000000 (a larger count is an error).
    #[arg(long, value_name = "N", default_value_t = SymmetryOptions::default().samples)]
    pub samples: usize,
    /// Print the planes and the centre as pretty JSON and nothing else on stdout.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub read: ReadArgs,
}

/// Arguments of `egregium align`.
#[derive(Debug, Args)]
pub struct AlignArgs {
    /// The mesh to move.
    pub source: PathBuf,
    /// The mesh to move it onto: same number of vertices, vertex i matching vertex i.
    pub target: PathBuf,
    /// Write the aligned source mesh here (every attribute kept, normals rotated).
    #[arg(short, long, value_name = "OUT")]
    pub output: Option<PathBuf>,
    /// Fit a uniform scale too (default: rotation and translation only).
    #[arg(long)]
    pub scale: bool,
    /// Allow a reflection where it fits better (the written mesh then has its polygons
    /// reversed so that it still faces outward).
    #[arg(long)]
    pub allow_reflection: bool,
    /// Print the fit as pretty JSON and nothing else on stdout.
    #[arg(long)]
    pub json: bool,
    // `--format` names the format of both SOURCE and TARGET.
    #[command(flatten)]
    pub read: ReadArgs,
}

/// `--center`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum CenterArg {
    /// Area-weighted surface centroid.
    Area,
    /// Mean of the referenced vertices.
    Vertex,
    /// Mean of the vertices weighted by their mixed Voronoi areas.
    Voronoi,
    /// Centroid of the enclosed solid.
    Volume,
}

/// `--scale`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ScaleArg {
    /// Unit surface area.
    Area,
    /// Unit bounding-sphere radius about the centre.
    Sphere,
    /// Unit minimal-enclosing-sphere radius.
    Minsphere,
    /// No scaling.
    None,
}

/// `--rotate`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum RotateArg {
    /// Principal component analysis.
    Pca,
    /// The principal symmetry planes' normals.
    Symmetry,
    /// No rotation.
    None,
}

/// `--pca`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PcaArg {
    /// The continuous surface, area-weighted.
    Surface,
    /// The vertices, equally weighted.
    Vertex,
}

/// Writes a mesh, first saying on stderr what the format cannot hold.
fn write(path: &Path, soup: &PolygonSoup) -> Result<()> {
    if let Ok(format) = Format::from_path(path) {
        let mut err = io::stderr().lock();
        for what in egregium::io::dropped_by(format, soup) {
            let _ = writeln!(err, "egregium: warning: {}: {what}", path.display());
        }
    }
    egregium::io::write(path, soup, &WriteOptions::default())?;
    Ok(())
}

/// What `normalize --json` prints.
#[derive(Serialize)]
pub(crate) struct NormalizeReport<'a> {
    input: String,
    /// The mesh written (`null` in a batch record, which writes none).
    output: Option<String>,
    center: CenterArg,
    scale_by: ScaleArg,
    rotate: RotateArg,
    pca: PcaArg,
    #[serde(flatten)]
    normalization: &'a Normalization,
}

/// The normalization `normalize` computes with these choices (the one computation
/// `batch --analysis normalize` runs too, with the defaults of `normalize`).
pub(crate) fn normalization(
    file: &str,
    soup: &PolygonSoup,
    choice: &NormalizeChoice,
) -> Result<Normalization> {
    let opts = NormalizeOptions {
        center: match choice.center {
            CenterArg::Area => Center::Area,
            CenterArg::Vertex => Center::Vertex,
            CenterArg::Voronoi => Center::Voronoi,
            CenterArg::Volume => Center::Volume,
        },
        scale: match choice.scale {
            ScaleArg::Area => Scale::Area,
            ScaleArg::Sphere => Scale::Sphere,
            ScaleArg::Minsphere => Scale::MinSphere,
            ScaleArg::None => Scale::None,
        },
        rotate: match choice.rotate {
            RotateArg::Pca => Rotate::Pca,
            RotateArg::Symmetry => Rotate::Symmetry,
            RotateArg::None => Rotate::None,
        },
        moments: match choice.pca {
            PcaArg::Surface => Moments::Surface,
            PcaArg::Vertex => Moments::Vertex,
        },
        ..Default::default()
    };
    normalize(soup, &opts).map_err(|e| anyhow!("{file}: {e}"))
}

/// The choices of `normalize`: `--center`, `--scale`, `--rotate`, `--pca`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct NormalizeChoice {
    pub center: CenterArg,
    pub scale: ScaleArg,
    pub rotate: RotateArg,
    pub pca: PcaArg,
}

impl Default for NormalizeChoice {
    /// The defaults of `normalize`'s options.
    fn default() -> Self {
        Self {
            center: CenterArg::Area,
            scale: ScaleArg::Area,
            rotate: RotateArg::Pca,
            pca: PcaArg::Surface,
        }
    }
}

impl NormalizeReport<'_> {
    /// What `normalize --json` prints for `n` (`output` is `None` in a batch record).
    pub(crate) fn new<'a>(
        input: String,
        output: Option<String>,
        choice: &NormalizeChoice,
        normalization: &'a Normalization,
    ) -> NormalizeReport<'a> {
        NormalizeReport {
            input,
            output,
            center: choice.center,
            scale_by: choice.scale,
            rotate: choice.rotate,
            pca: choice.pca,
            normalization,
        }
    }
}

/// `egregium normalize`.
pub fn normalize_cmd(args: &NormalizeArgs, out: &mut dyn Write) -> Result<()> {
    let mut soup = load(&args.file, &args.read)?.soup;
    let choice = NormalizeChoice {
        center: args.center,
        scale: args.scale,
        rotate: args.rotate,
        pca: args.pca,
    };
    let n = normalization(&args.file.display().to_string(), &soup, &choice)?;
    n.apply_to_soup(&mut soup);
    write(&args.output, &soup)?;
    if args.json {
        let report = NormalizeReport::new(
            args.file.display().to_string(),
            Some(args.output.display().to_string()),
            &choice,
            &n,
        );
        writeln!(out, "{}", serde_json::to_string_pretty(&report)?)?;
        return Ok(());
    }
    let v3 = |v: [f64; 3]| format!("{:.9e} {:.9e} {:.9e}", v[0], v[1], v[2]);
    writeln!(
        out,
        "{} -> {}: {} vertices, {} faces",
        args.file.display(),
        args.output.display(),
        soup.n_vertices(),
        soup.n_faces()
    )?;
    writeln!(out, "centre ({:?}): {}", args.center, v3(n.centroid))?;
    writeln!(out, "scale ({:?}): {:.9e}", args.scale, n.scale)?;
    if let Some(l) = n.eigenvalues {
        writeln!(out, "eigenvalues: {}", v3(l))?;
        for (i, (e, rule)) in n.rotation.iter().zip(n.sign_rules).enumerate() {
            writeln!(out, "axis {i}: {} (sign: {rule:?})", v3(*e))?;
        }
    }
    if let Some(sym) = &n.symmetry {
        for (i, (p, rule)) in sym.planes.iter().zip(n.sign_rules).enumerate() {
            let e = n.rotation[i];
            writeln!(
                out,
                "axis {i}: {} (symmetry score {:.4}, sign: {rule:?})",
                v3(e),
                p.score
            )?;
        }
    }
    if n.ambiguities.is_empty() {
        writeln!(out, "ambiguities: none")?;
    }
    for a in &n.ambiguities {
        writeln!(out, "ambiguity: {a:?}")?;
    }
    Ok(())
}

/// What `symmetry --json` prints.
#[derive(Serialize)]
pub(crate) struct SymmetryReport<'a> {
    pub input: String,
    #[serde(flatten)]
    pub symmetry: &'a Symmetry,
}

/// The symmetry `symmetry` computes with `samples` surface samples (the one computation
/// `batch --analysis symmetry` runs too, with the default count).
pub(crate) fn symmetry_of(file: &str, soup: &PolygonSoup, samples: usize) -> Result<Symmetry> {
    let opts = SymmetryOptions {
        samples,
        ..Default::default()
    };
    symmetry(soup, &opts).map_err(|e| anyhow!("{file}: {e}"))
}

/// `egregium symmetry`.
pub fn symmetry_cmd(args: &SymmetryArgs, out: &mut dyn Write) -> Result<()> {
    let soup = load(&args.file, &args.read)?.soup;
    let s = symmetry_of(&args.file.display().to_string(), &soup, args.samples)?;
    if args.json {
        let report = SymmetryReport {
            input: args.file.display().to_string(),
            symmetry: &s,
        };
        writeln!(out, "{}", serde_json::to_string_pretty(&report)?)?;
        return Ok(());
    }
    let v3 = |v: [f64; 3]| format!("{:.9e} {:.9e} {:.9e}", v[0], v[1], v[2]);
    writeln!(
        out,
        "{}: {} vertices, {} faces",
        args.file.display(),
        soup.n_vertices(),
        soup.n_faces()
    )?;
    for (i, p) in s.planes.iter().enumerate() {
        writeln!(
            out,
            "plane {i}: normal {}, offset {:.9e}, score {:.4}",
            v3(p.plane.normal),
            p.plane.offset,
            p.score
        )?;
    }
    writeln!(out, "centre of symmetry: {}", v3(s.center))?;
    writeln!(out, "sigma (score distance scale): {:.3e}", s.sigma)?;
    Ok(())
}

/// What `align --json` prints: the files, then the library's summary.
#[derive(Serialize)]
struct AlignReport {
    source: String,
    target: String,
    output: Option<String>,
    #[serde(flatten)]
    summary: AlignmentSummary,
}

/// `egregium align`.
pub fn align_cmd(args: &AlignArgs, out: &mut dyn Write) -> Result<()> {
    let mut source = load(&args.source, &args.read)?.soup;
    let target = load(&args.target, &args.read)?.soup;
    let what = || format!("{} onto {}", args.source.display(), args.target.display());
    let reflection = if args.allow_reflection {
        Reflection::Allow
    } else {
        Reflection::Forbid
    };
    let opts = ProcrustesOptions {
        scaling: if args.scale {
            Scaling::Uniform
        } else {
            Scaling::Fixed
        },
        reflection,
    };
    let (summary, fit) = AlignmentSummary::new(&source.positions, &target.positions, &opts)
        .map_err(|e| anyhow!("{}: {e}", what()))?;
    let sim = fit.similarity;
    if let Some(path) = &args.output {
        sim.apply_to_soup(&mut source);
        write(path, &source)?;
    }
    let report = AlignReport {
        source: args.source.display().to_string(),
        target: args.target.display().to_string(),
        output: args.output.as_ref().map(|p| p.display().to_string()),
        summary,
    };
    if args.json {
        writeln!(out, "{}", serde_json::to_string_pretty(&report)?)?;
        return Ok(());
    }
    let v3 = |v: [f64; 3]| format!("{:.9e} {:.9e} {:.9e}", v[0], v[1], v[2]);
    let r = &report.summary;
    writeln!(out, "{}: {} points", what(), r.n_points)?;
    for (i, row) in sim.rotation.iter().enumerate() {
        writeln!(out, "rotation row {i}: {}", v3(*row))?;
    }
    writeln!(out, "scale: {:.9e}", sim.scale)?;
    writeln!(out, "translation: {}", v3(sim.translation))?;
    writeln!(out, "reflected: {}", r.reflected)?;
    writeln!(out, "rms distance: {:.9e}", fit.rms)?;
    writeln!(out, "kendall distance: {:.9e}", r.kendall_distance)?;
    writeln!(
        out,
        "full procrustes distance: {:.9e}",
        r.full_procrustes_distance
    )?;
    if let Some(path) = &args.output {
        writeln!(out, "written: {}", path.display())?;
    }
    Ok(())
}
