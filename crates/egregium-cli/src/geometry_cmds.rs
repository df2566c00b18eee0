//! `egregium curvature` and `egregium normals`: thin layers over egregium-geom.

use std::collections::HashMap;
use std::fmt::Write as _;
use std::io::{self, Write};
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use clap::{Args, ValueEnum};
use egregium::core::{CornerAttribute, Property, PropertyData, ScalarType};
use egregium::io::{Format, WriteOptions};
use egregium_geom::{
    BoundaryOperator, NormalWeighting, PointClass, PrincipalOptions, SoupCurvatures, TriangleMesh,
    Undefined, corner_normals, soup_curvatures_with,
};

use crate::curvature_summary::CurvatureSummary;
use crate::input::{ReadArgs, load};
use crate::numbers::num;
use crate::progress::Progress;

/// Arguments of `egregium curvature`.
#[derive(Debug, Args)]
pub struct CurvatureArgs {
    /// The mesh file (.obj, .ply, .stl, .off).
    pub file: PathBuf,
    /// Write the per-vertex values here (replaced if it exists) instead of to stdout: a
    /// CSV, or with a `.ply` name the mesh with the values as PLY vertex properties.
    #[arg(short = 'o', long = "output", value_name = "OUT.csv|OUT.ply")]
    pub output: Option<PathBuf>,
    /// Print a JSON summary on stdout (min, max, percentiles, the Gauss–Bonnet check, the
    /// point-class counts) instead of the CSV; with -o the values still go to OUT.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub read: ReadArgs,
    /// The principal curvatures' operator at boundary vertices: the average of their faces'
    /// tensors (robust on scans) or the second fundamental form of their cubic jet (second
    /// order on smooth surfaces, noisier on scans).
    #[arg(long, value_enum, default_value_t = BoundaryOperatorArg::FaceAverage)]
    pub boundary_operator: BoundaryOperatorArg,
}

/// A boundary operator named on the command line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum BoundaryOperatorArg {
    /// The one-sided average of the faces' tensors.
    FaceAverage,
    /// The cubic jet's second fundamental form.
    Jet,
}

/// Arguments of `egregium normals`.
#[derive(Debug, Args)]
pub struct NormalsArgs {
    /// The mesh file (.obj, .ply, .stl, .off).
    pub file: PathBuf,
    /// The mesh file to write, with the vertex normals (format by extension; PLY holds them
    /// as `nx ny nz`). Replaced if it exists.
    #[arg(short = 'o', long = "output", value_name = "OUT")]
    pub output: PathBuf,
    /// How face normals are weighted.
    #[arg(long, value_enum, default_value_t = WeightingArg::Area)]
    pub weighting: WeightingArg,
    /// Per-corner normals instead (OBJ output only, as `vn` and `f v//vn`): each polygon
    /// corner averages the faces around its vertex whose normals deviate from its own
    /// face's by at most DEG degrees (0–180; libigl's `per_corner_normals` uses 20), so
    /// edges sharper than DEG stay sharp.
    #[arg(long, value_name = "DEG")]
    pub crease: Option<f64>,
    #[command(flatten)]
    pub read: ReadArgs,
}

/// A normal weighting named on the command line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum WeightingArg {
    /// Every incident face the same.
    Uniform,
    /// By face area (libigl's AREA).
    Area,
    /// By the face's angle at the vertex (libigl's ANGLE, trimesh).
    Angle,
}

impl From<WeightingArg> for NormalWeighting {
    fn from(w: WeightingArg) -> Self {
        match w {
            WeightingArg::Uniform => NormalWeighting::Uniform,
            WeightingArg::Area => NormalWeighting::Area,
            WeightingArg::Angle => NormalWeighting::Angle,
        }
    }
}

/// `egregium curvature`.
pub fn curvature(args: &CurvatureArgs, out: &mut dyn Write) -> Result<()> {
    let name = args.file.display().to_string();
    let loaded = load(&args.file, &args.read)?;
    let boundary = match args.boundary_operator {
        BoundaryOperatorArg::FaceAverage => BoundaryOperator::FaceAverage,
        BoundaryOperatorArg::Jet => BoundaryOperator::Jet,
    };
    let mut progress = Progress::new("curvature");
    progress.step("curvatures");
    let sc = soup_curvatures_with(&loaded.soup, &PrincipalOptions { boundary })
        .with_context(|| name.clone())?;
    progress.done();
    let c = &sc.curvatures;
    // Rows per input vertex in loading order; unreferenced ones are all `nan`.
    let n = loaded.soup.n_vertices();
    let n_zero = c
        .undefined
        .iter()
        .filter(|(_, x)| *x == Undefined::ZeroArea)
        .count();
    let n_split = sc.n_split_vertices;
    {
        let mut err = io::stderr().lock();
        if n_zero > 0 {
            let _ = writeln!(
                err,
                "egregium: note: {name}: {n_zero} vertices with zero area (no pointwise \
                 curvature): written as nan"
            );
        }
        if let Some((v, why)) = c.normal_fallbacks.first() {
            let _ = writeln!(
                err,
                "egregium: note: {name}: {} vertices have no area-weighted normal (it \
                 cancels, or no face has one); their mean curvature uses a fallback (first: \
                 vertex {}, {})",
                c.normal_fallbacks.len(),
                v.0,
                why.name()
            );
        }
        if n_split > 0 {
            let _ = writeln!(
                err,
                "egregium: note: {name}: {n_split} fans split off non-manifold vertices; each \
                 such vertex's row combines its fans (areas and integrated curvatures summed)"
            );
        }
    }
    if let Some(o) = &args.output {
        if is_ply(o) {
            write_curvature_ply(o, loaded.soup.clone(), &sc)?;
        } else {
            std::fs::write(o, curvature_csv(&sc)).with_context(|| o.display().to_string())?;
        }
    }
    if args.json {
        let summary = CurvatureSummary::new(name, &sc);
        serde_json::to_writer_pretty(&mut *out, &summary)?;
        writeln!(out)?;
    } else if let Some(o) = &args.output {
        writeln!(
            out,
            "{name} -> {}: {n} vertices ({})",
            o.display(),
            COLUMNS[1..].join(", ")
        )?;
    } else {
        out.write_all(curvature_csv(&sc).as_bytes())?;
    }
    Ok(())
}

/// The per-vertex columns of `egregium curvature`, in order (PLY: the same names, `vertex`
/// implied by the row).
const COLUMNS: [&str; 14] = [
    "vertex",
    "gaussian",
    "mean",
    "k1",
    "k2",
    "angle_defect",
    "area",
    "d1x",
    "d1y",
    "d1z",
    "d2x",
    "d2y",
    "d2z",
    "class",
];

/// The numeric columns `gaussian` … `d2z` of every input vertex.
fn numeric_columns(sc: &SoupCurvatures) -> [Vec<f64>; 12] {
    let (c, p) = (&sc.curvatures, &sc.principal);
    let comp = |d: &[[f64; 3]], k: usize| d.iter().map(|x| x[k]).collect::<Vec<f64>>();
    [
        c.gaussian.clone(),
        c.mean.clone(),
        p.k1.clone(),
        p.k2.clone(),
        c.angle_defect.clone(),
        c.area.clone(),
        comp(&p.d1, 0),
        comp(&p.d1, 1),
        comp(&p.d1, 2),
        comp(&p.d2, 0),
        comp(&p.d2, 1),
        comp(&p.d2, 2),
    ]
}

/// The CSV of `egregium curvature`: one row per input vertex, `nan` where undefined.
fn curvature_csv(sc: &SoupCurvatures) -> String {
    let cols = numeric_columns(sc);
    let n = sc.class.len();
    let mut s = String::with_capacity(200 * (n + 1));
    s.push_str(&COLUMNS.join(","));
    s.push('\n');
    for v in 0..n {
        let _ = write!(s, "{v}");
        for col in &cols {
            let _ = write!(s, ",{}", num(col[v]));
        }
        let class = sc.class[v].map_or("nan", PointClass::name);
        let _ = writeln!(s, ",{class}");
    }
    s
}

/// Whether `path` names a PLY file (by its extension, any case).
fn is_ply(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("ply"))
}

/// The code of a point class in the PLY `class` property (documented in a header comment).
fn class_code(c: Option<PointClass>) -> f64 {
    match c {
        None => 0.0,
        Some(PointClass::Elliptic) => 1.0,
        Some(PointClass::Hyperbolic) => 2.0,
        Some(PointClass::Parabolic) => 3.0,
        Some(PointClass::Planar) => 4.0,
        Some(PointClass::Umbilic) => 5.0,
    }
}

/// Writes the mesh with the curvature columns as `double` vertex properties (NaN where
/// undefined) and `class` as a `uchar` code; properties of the input with the same names
/// are replaced.
fn write_curvature_ply(
    path: &Path,
    mut soup: egregium::core::PolygonSoup,
    sc: &SoupCurvatures,
) -> Result<()> {
    let names = &COLUMNS[1..];
    soup.attributes
        .extra_vertex
        .retain(|p| !names.contains(&p.name.as_str()));
    for (name, values) in names.iter().zip(numeric_columns(sc)) {
        soup.attributes.extra_vertex.push(Property {
            name: (*name).to_owned(),
            data: PropertyData::Scalar {
                ty: ScalarType::F64,
                values,
            },
        });
    }
    soup.attributes.extra_vertex.push(Property {
        name: "class".to_owned(),
        data: PropertyData::Scalar {
            ty: ScalarType::U8,
            values: sc.class.iter().map(|&c| class_code(c)).collect(),
        },
    });
    soup.attributes.comments.push(
        "class: 0 undefined, 1 elliptic, 2 hyperbolic, 3 parabolic, 4 planar, 5 umbilic".to_owned(),
    );
    egregium::io::write(path, &soup, &WriteOptions::default())?;
    Ok(())
}

/// `egregium normals`.
pub fn normals(args: &NormalsArgs, out: &mut dyn Write) -> Result<()> {
    if let Some(deg) = args.crease {
        return crease_normals(args, deg, out);
    }
    let name = args.file.display().to_string();
    let loaded = load(&args.file, &args.read)?;
    let tm = TriangleMesh::from_soup(&loaded.soup).with_context(|| name.clone())?;
    let geom = tm.geometry().with_context(|| name.clone())?;
    let vn = geom.vertex_normals(args.weighting.into());
    let mut normals = vn.normals.clone();
    let mut missing = 0usize;
    for n in normals.iter_mut() {
        if !n.iter().all(|x| x.is_finite()) {
            *n = [0.0; 3];
            missing += 1;
        }
    }
    if missing > 0 {
        let _ = writeln!(
            io::stderr().lock(),
            "egregium: note: {name}: {missing} vertices have no normal (unreferenced, only \
             zero-area faces, or face normals that cancel): written as 0 0 0"
        );
    }
    let mut soup = loaded.soup;
    soup.attributes.vertex_normals = Some(normals);
    // The computed normals replace any the file had per corner.
    soup.attributes.corner_normals = None;
    let opts = WriteOptions::default();
    if let Ok(format) = Format::from_path(&args.output) {
        let mut err = io::stderr().lock();
        for what in egregium::io::dropped_by(format, &soup) {
            let _ = writeln!(err, "egregium: warning: {}: {what}", args.output.display());
        }
    }
    egregium::io::write(&args.output, &soup, &opts)?;
    writeln!(
        out,
        "{name} -> {}: {} vertex normals ({:?} weighting)",
        args.output.display(),
        soup.n_vertices(),
        args.weighting
    )?;
    Ok(())
}

/// `egregium normals --crease DEG`: per-corner normals, written as OBJ corners (identical
/// normals at a vertex share one `vn` line).
fn crease_normals(args: &NormalsArgs, deg: f64, out: &mut dyn Write) -> Result<()> {
    let format = Format::from_path(&args.output).ok();
    if format != Some(Format::Obj) {
        bail!(
            "{}: --crease writes per-corner normals, which only OBJ holds (name an .obj output)",
            args.output.display()
        );
    }
    if !(0.0..=180.0).contains(&deg) {
        bail!("--crease {deg}: the crease angle must lie in 0..=180 degrees");
    }
    let name = args.file.display().to_string();
    let loaded = load(&args.file, &args.read)?;
    let mut soup = loaded.soup;
    let cn = corner_normals(&soup, args.weighting.into(), deg.to_radians())
        .with_context(|| name.clone())?;
    if !cn.undefined.is_empty() {
        let _ = writeln!(
            io::stderr().lock(),
            "egregium: note: {name}: {} corners have no normal (only degenerate faces at \
             their vertex, or normals cancelling): written without one",
            cn.undefined.len()
        );
    }
    let normals = shared_corner_values(&soup.indices, &cn.normals);
    let n_values = normals.values.len();
    soup.attributes.corner_normals = Some(normals);
    // The computed normals replace any the file had per vertex.
    soup.attributes.vertex_normals = None;
    egregium::io::write(&args.output, &soup, &WriteOptions::default())?;
    writeln!(
        out,
        "{name} -> {}: {} corner normals, {n_values} distinct ({:?} weighting, crease {deg}°)",
        args.output.display(),
        soup.indices.len(),
        args.weighting
    )?;
    Ok(())
}

/// Per-corner values as an indexed corner attribute: the corners at one vertex with
/// bit-identical values share an entry (in order of first appearance); NaN values are left
/// without one.
fn shared_corner_values(indices: &[u32], normals: &[[f64; 3]]) -> CornerAttribute<[f64; 3]> {
    const NONE: u32 = CornerAttribute::<[f64; 3]>::NONE;
    let mut values: Vec<[f64; 3]> = Vec::new();
    // (vertex, normal bits) → entry: constant time per corner whatever the vertex's
    // valence (a list per vertex would be quadratic at a cone's apex).
    let mut made: HashMap<(u32, [u64; 3]), u32> = HashMap::new();
    let corners = indices
        .iter()
        .zip(normals)
        .map(|(&v, n)| {
            if n[0].is_nan() {
                return NONE;
            }
            *made.entry((v, n.map(f64::to_bits))).or_insert_with(|| {
                values.push(*n);
                values.len() as u32 - 1
            })
        })
        .collect();
    CornerAttribute { values, corners }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shared_corner_values_share_per_vertex_and_skip_nan() {
        const NONE: u32 = CornerAttribute::<[f64; 3]>::NONE;
        let (a, b) = ([0.0, 0.0, 1.0], [1.0, 0.0, 0.0]);
        let nan = [f64::NAN; 3];
        // Corners at vertices 0, 1, 0, 1, 0, 2: vertex 0 has the normals a, b, a; vertex 1
        // a twice; vertex 2 none. Equal normals at different vertices stay apart, -0 and +0
        // differ in bits.
        let indices = [0, 1, 0, 1, 0, 2, 2];
        let normals = [a, a, b, a, a, nan, [-0.0, 0.0, 1.0]];
        let s = shared_corner_values(&indices, &normals);
        assert_eq!(s.values, vec![a, a, b, [-0.0, 0.0, 1.0]]);
        assert_eq!(s.corners, vec![0, 1, 2, 1, 0, NONE, 3]);
        assert_eq!(s.values[3][0].to_bits(), (-0.0f64).to_bits());
        // A vertex with many distinct normals (a cone's apex): one entry each, in order.
        let k = 50_000u32;
        let idx = vec![7; 2 * k as usize];
        let ns: Vec<[f64; 3]> = (0..2 * k).map(|i| [(i % k) as f64, 1.0, 0.0]).collect();
        let s = shared_corner_values(&idx, &ns);
        assert_eq!(s.values.len(), k as usize);
        assert!(
            s.corners
                .iter()
                .enumerate()
                .all(|(c, &e)| e == c as u32 % k)
        );
    }
}
