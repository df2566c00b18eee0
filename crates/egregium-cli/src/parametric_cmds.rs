//! `egregium curve`, `egregium surface` and `egregium patches`: thin layers over
//! egregium-parametric (the built-in catalogue, `tessellate`, `.bpt` patch networks).

use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use clap::Args;
use egregium::core::PolygonSoup;
use egregium::io::{Format, WriteOptions};
use egregium_parametric::report::{
    CURVE_SAMPLE_COLUMNS, CurvePoint, PATCH_SAMPLE_COLUMNS, PatchesReport, SurfacePoint,
    curve_samples, label, named_curve, named_surface, patch_samples,
};
use egregium_parametric::{SCALAR_NAMES, VertexAttributes, tessellate};
use serde::Serialize;
use serde_json::Value;

use crate::numbers::num;
use crate::parametric_input::{
    BasisArg, Param, as_pairs, curve_help, parse_param, read_network, surface_help,
};
use crate::report::{Section, format_value, write_sections};

// Options that belong to one of two exclusive modes conflict with the other mode instead of
// `requires`-ing their own: clap drops a requirement on an argument that conflicts with one
// present, so `requires = "t"` would let `--samples 3 --json` through.

/// Arguments of `egregium curve`.
#[derive(Debug, Args)]
#[command(after_help = curve_help())]
pub struct CurveArgs {
    /// The built-in curve (listed below).
    pub name: String,
    /// A parameter of the curve as NAME=VALUE (repeat the option, or separate by commas:
    /// `a=2,b=0.5`); the others keep their defaults.
    #[arg(long = "param", value_name = "K=V", value_parser = parse_param,
          value_delimiter = ',', allow_hyphen_values = true)]
    pub params: Vec<Param>,
    /// The values at the parameter T, which must lie in the curve's domain.
    #[arg(
        long,
        value_name = "T",
        allow_negative_numbers = true,
        required_unless_present = "samples"
    )]
    pub t: Option<f64>,
    /// With --t: print the values as JSON (stable keys, `null` where undefined).
    #[arg(long, conflicts_with = "samples")]
    pub json: bool,
    /// N samples equally spaced in arc length over the whole domain (an open curve's both
    /// ends included; a closed one's end, its start again, left out), as CSV
    /// `t,s,x,y,z,curvature,torsion`. 2 ≤ N ≤ 10 000 000 (1 ≤ N for a closed curve).
    #[arg(long, value_name = "N", conflicts_with = "t")]
    pub samples: Option<usize>,
    /// Write the --samples CSV here (replaced if it exists) instead of to stdout.
    #[arg(short, long, value_name = "OUT.csv", conflicts_with = "t")]
    pub output: Option<PathBuf>,
}

/// Arguments of `egregium surface`.
#[derive(Debug, Args)]
#[command(after_help = surface_help())]
pub struct SurfaceArgs {
    /// The built-in surface (listed below).
    pub name: String,
    /// A parameter of the surface as NAME=VALUE (repeat the option, or separate by commas:
    /// `R=2,r=0.5`); the others keep their defaults.
    #[arg(long = "param", value_name = "K=V", value_parser = parse_param,
          value_delimiter = ',', allow_hyphen_values = true)]
    pub params: Vec<Param>,
    /// The values at the parameters (U, V), which must lie in the surface's domain.
    #[arg(long, value_name = "U,V", value_parser = parse_uv, allow_hyphen_values = true,
          required_unless_present = "grid")]
    pub uv: Option<(f64, f64)>,
    /// With --uv: print the values as JSON (stable keys, `null` where undefined).
    #[arg(long, conflicts_with = "grid")]
    pub json: bool,
    /// Tessellate the domain into NU × NV cells (each ≥ 1, ≥ 3 along a periodic direction,
    /// (NU + 1)(NV + 1) ≤ 16 777 216) and write the mesh to -o: PLY with the exact normals
    /// (`nx ny nz`) and `k1 k2 mean gaussian` as vertex properties; OBJ or OFF with the
    /// positions and triangles (with --normals also the exact normals); STL.
    #[arg(long, value_name = "NU,NV", value_parser = parse_grid, requires = "output",
          conflicts_with = "uv")]
    pub grid: Option<(usize, usize)>,
    /// The mesh file of --grid (.ply, .obj, .off, .stl; replaced if it exists).
    #[arg(short, long, value_name = "OUT", conflicts_with = "uv")]
    pub output: Option<PathBuf>,
    /// Also write the exact unit normals to an OBJ (`vn`) or OFF (NOFF) file (PLY always has
    /// them).
    #[arg(long, conflicts_with = "uv")]
    pub normals: bool,
}

/// Arguments of `egregium patches`.
#[derive(Debug, Args)]
pub struct PatchesArgs {
    /// The `.bpt` patch file: a patch count, then per patch its degrees `m n` and
    /// (m+1)(n+1) control points `x y z`, one per line.
    pub file: PathBuf,
    /// How the control nets are read.
    #[arg(long, value_enum, default_value_t = BasisArg::Bezier)]
    pub basis: BasisArg,
    /// Reverse every patch's orientation (exchange u and v): the normals S_u × S_v and the
    /// sign of the mean curvature turn over. The teapot's patches face inwards (`volume` is
    /// negative); flipped, its convex body has H > 0 as a sphere has.
    #[arg(long)]
    pub flip: bool,
    /// Cells along every patch edge (≥ 1, with (N + 1)² · patches ≤ 16 777 216).
    #[arg(long, value_name = "N", default_value_t = 16)]
    pub steps: usize,
    /// Write the welded tessellation here, or with --samples the CSV (replaced if it
    /// exists). PLY holds the exact normals (`nx ny nz`) and `k1 k2 mean gaussian` as vertex
    /// properties; OBJ and OFF the positions and triangles (with --normals also the exact
    /// normals); STL the triangles.
    #[arg(short, long, value_name = "OUT.obj|OUT.ply|OUT.csv")]
    pub output: Option<PathBuf>,
    /// Also write the exact unit normals to an OBJ (`vn`) or OFF (NOFF) file (PLY always has
    /// them).
    #[arg(long, requires = "output", conflicts_with = "samples")]
    pub normals: bool,
    /// Write an N × N grid of samples per patch (u, v = 0, 1/(N−1), …, 1) to -o as CSV
    /// `patch,u,v,x,y,z,nx,ny,nz,mean,gaussian` instead of the mesh. 2 ≤ N, N² · patches ≤
    /// 16 777 216.
    #[arg(long, value_name = "N", requires = "output")]
    pub samples: Option<usize>,
    /// Print the report as JSON (stable keys) on stdout, also with -o.
    #[arg(long)]
    pub json: bool,
}

fn parse_pair<T: std::str::FromStr>(s: &str, what: &str, example: &str) -> Result<(T, T), String> {
    let bad = || format!("expected {what}, e.g. {example}, got {s:?}");
    let (a, b) = s.split_once(',').ok_or_else(bad)?;
    Ok((
        a.trim().parse().map_err(|_| bad())?,
        b.trim().parse().map_err(|_| bad())?,
    ))
}

fn parse_uv(s: &str) -> Result<(f64, f64), String> {
    parse_pair(s, "U,V", "0.5,1.2")
}

fn parse_grid(s: &str) -> Result<(usize, usize), String> {
    parse_pair(s, "NU,NV", "64,32")
}

/// Prints a report as JSON (the struct's own key order) or, for humans, as one section
/// with the keys as labels in that order (`keys`: the struct's fields, checked by a test).
fn print_report<T: Serialize>(
    out: &mut dyn Write,
    report: &T,
    keys: &[&str],
    json: bool,
    heading: String,
) -> Result<()> {
    if json {
        serde_json::to_writer_pretty(&mut *out, report)?;
        writeln!(out)?;
        return Ok(());
    }
    let value = serde_json::to_value(report)?;
    let mut section = Section::new(heading);
    for k in keys {
        section.lines.push((k.replace('_', " "), human(&value[*k])));
    }
    write_sections(out, &[section])?;
    Ok(())
}

/// A value for humans as [`format_value`] writes it, matrices as `[[a, b], [c, d]]`.
fn human(v: &Value) -> String {
    match v {
        Value::Array(rows) if rows.iter().all(Value::is_array) && !rows.is_empty() => {
            let rows: Vec<String> = rows.iter().map(format_value).collect();
            format!("[{}]", rows.join(", "))
        }
        _ => format_value(v),
    }
}

/// Writes `path` through `body` under a temporary name, moved into place when complete
/// (`egregium_io::atomic`); the error names the file.
fn write_file(path: &Path, body: impl FnOnce(&mut dyn Write) -> std::io::Result<()>) -> Result<()> {
    egregium::io::atomic::write_atomically(path, |e| e, body)
        .with_context(|| format!("{}: cannot write", path.display()))
}

// ---------------------------------------------------------------------------------------
// curve

/// The keys of [`CurvePoint`] that the human report shows, in order.
const CURVE_KEYS: &[&str] = &[
    "point",
    "tangent",
    "normal",
    "binormal",
    "curvature",
    "torsion",
    "arc_length",
];

/// `egregium curve`.
pub fn curve(args: &CurveArgs, out: &mut dyn Write) -> Result<()> {
    let given = as_pairs(&args.params);
    let (c, spec, values) = named_curve(&args.name, &given)?;
    let label = label(spec, &values);
    if let Some(t) = args.t {
        let report = CurvePoint::new(&args.name, &given, t)?;
        let heading = format!("{label} at t = {t}");
        return print_report(out, &report, CURVE_KEYS, args.json, heading);
    }
    let n = args.samples.unwrap_or(0);
    let samples = curve_samples(c.as_ref(), n).with_context(|| label.clone())?;
    let body = |w: &mut dyn Write| -> std::io::Result<()> {
        writeln!(w, "{}", CURVE_SAMPLE_COLUMNS.join(","))?;
        for [t, s, x, y, z, k, tau] in &samples {
            writeln!(
                w,
                "{},{},{},{},{},{},{}",
                num(*t),
                num(*s),
                num(*x),
                num(*y),
                num(*z),
                num(*k),
                num(*tau)
            )?;
        }
        Ok(())
    };
    match &args.output {
        Some(path) => {
            write_file(path, body)?;
            writeln!(
                out,
                "{label}: {} samples equally spaced in arc length -> {} \
                 (t,s,x,y,z,curvature,torsion)",
                samples.len(),
                path.display()
            )?;
        }
        None => body(out)?,
    }
    Ok(())
}

// ---------------------------------------------------------------------------------------
// surface

/// The keys of [`SurfacePoint`] that the human report shows, in order.
const SURFACE_KEYS: &[&str] = &[
    "regularity",
    "point",
    "normal",
    "first_fundamental_form",
    "second_fundamental_form",
    "shape_operator",
    "k1",
    "k2",
    "d1",
    "d2",
    "mean",
    "gaussian",
    "area_element",
];

/// `egregium surface`.
pub fn surface(args: &SurfaceArgs, out: &mut dyn Write) -> Result<()> {
    let given = as_pairs(&args.params);
    let (s, spec, values) = named_surface(&args.name, &given)?;
    let label = label(spec, &values);
    if let Some((u, v)) = args.uv {
        let report = SurfacePoint::new(&args.name, &given, u, v)?;
        let heading = format!("{label} at (u, v) = ({u}, {v})");
        return print_report(out, &report, SURFACE_KEYS, args.json, heading);
    }
    let ((nu, nv), Some(path)) = (args.grid.unwrap_or((0, 0)), &args.output) else {
        bail!("--grid needs -o OUT");
    };
    let format = Format::from_path(path)?;
    let t = tessellate(s.as_ref(), nu, nv).with_context(|| label.clone())?;
    let (n_vertices, n_faces) = (t.soup.n_vertices(), t.soup.n_faces());
    let attrs = attributes_for(format, args.normals);
    write_mesh(path, format, t.soup, attrs)?;
    writeln!(
        out,
        "{label}: {nu}x{nv} grid -> {}: {n_vertices} vertices, {n_faces} triangles{}",
        path.display(),
        holds(attrs)
    )?;
    Ok(())
}

/// The vertex attributes a mesh file of `format` gets: PLY all of them, OBJ and OFF the
/// normals when asked for, STL none.
fn attributes_for(format: Format, normals: bool) -> VertexAttributes {
    match format {
        Format::Ply => VertexAttributes::Exact,
        Format::Obj | Format::Off if normals => VertexAttributes::Normals,
        _ => VertexAttributes::None,
    }
}

/// What the mesh file holds beyond positions and triangles.
fn holds(attrs: VertexAttributes) -> &'static str {
    match attrs {
        VertexAttributes::Exact => {
            " (exact normals and k1, k2, mean, gaussian as vertex properties)"
        }
        VertexAttributes::Normals => " (exact normals)",
        _ => "",
    }
}

/// Writes a tessellation with the attributes `attrs` (those it has beyond them are left
/// out: the command's help says what each format gets).
fn write_mesh(
    path: &Path,
    format: Format,
    mut soup: PolygonSoup,
    attrs: VertexAttributes,
) -> Result<()> {
    if attrs != VertexAttributes::Exact {
        soup.attributes
            .extra_vertex
            .retain(|p| !SCALAR_NAMES.contains(&p.name.as_str()));
    }
    if attrs == VertexAttributes::None {
        soup.attributes.vertex_normals = None;
    }
    let opts = WriteOptions {
        format: Some(format),
        ..WriteOptions::default()
    };
    egregium::io::write(path, &soup, &opts)?;
    Ok(())
}

// ---------------------------------------------------------------------------------------
// patches

/// `egregium patches`.
pub fn patches(args: &PatchesArgs, out: &mut dyn Write) -> Result<()> {
    let name = args.file.display().to_string();
    let mut net = read_network(&args.file, args.basis)?;
    if args.flip {
        net = net.flipped();
    }
    let n_patches = net.patches().len();
    if n_patches == 0 {
        bail!("{name}: the file has no patches");
    }
    // Only what is written is computed: the exact geometry for PLY (or OBJ normals), none
    // for a plain mesh, the samples or the report.
    let mesh_format = match (&args.output, args.samples) {
        (Some(path), None) => Some(Format::from_path(path)?),
        _ => None,
    };
    let attrs = mesh_format.map_or(VertexAttributes::None, |f| attributes_for(f, args.normals));
    let mesh = net
        .tessellate_with(args.steps, attrs)
        .with_context(|| name.clone())?;
    let (n_vertices, n_faces) = (mesh.soup.n_vertices(), mesh.soup.n_faces());
    let report = || PatchesReport::new(name.clone(), &net, args.steps, &mesh.soup);
    // Without -o, or with --json, the report; it is computed only then (the diagnosis of
    // the mesh is most of the command's time after the tessellation).
    let print_full = args.json || args.output.is_none();
    let full = print_full.then(report);
    let mut line = None;
    if let Some(path) = &args.output {
        if let Some(n) = args.samples {
            write_samples(path, &net, n).with_context(|| name.clone())?;
            line = Some(format!(
                "{name} -> {}: {n}x{n} samples per patch, {} rows \
                 (patch,u,v,x,y,z,nx,ny,nz,mean,gaussian)",
                path.display(),
                n * n * n_patches
            ));
        } else if let Some(format) = mesh_format {
            write_mesh(path, format, mesh.soup, attrs)?;
            line = Some(format!(
                "{name} -> {}: {n_patches} patches, {} steps per patch edge, {n_vertices} \
                 vertices, {n_faces} triangles{}",
                path.display(),
                args.steps,
                holds(attrs)
            ));
        }
    }
    match (full, line) {
        (Some(r), _) if args.json => {
            serde_json::to_writer_pretty(&mut *out, &r)?;
            writeln!(out)?;
        }
        (Some(r), _) => write_patches_report(out, &r)?,
        (None, Some(line)) => writeln!(out, "{line}")?,
        (None, None) => {}
    }
    Ok(())
}

/// The human report of `patches`: heading, then (key, label) in order; `continuity.` keys
/// are those of the nested object.
const PATCHES_SECTIONS: &[(&str, &[(&str, &str)])] = &[
    (
        "Patches",
        &[
            ("file", "file"),
            ("basis", "basis"),
            ("n_patches", "patches"),
            ("steps", "steps per patch edge"),
        ],
    ),
    (
        "Tessellation",
        &[
            ("n_vertices", "vertices"),
            ("n_triangles", "triangles"),
            ("is_watertight", "watertight"),
            ("n_boundary_loops", "boundary loops"),
            ("surface_area", "surface area"),
            ("volume", "volume (signed)"),
            ("bbox_min", "bounding box min"),
            ("bbox_max", "bounding box max"),
        ],
    ),
    (
        "Continuity",
        &[
            ("continuity.n_shared_edges", "shared edges"),
            ("continuity.n_open_edges", "open edges"),
            ("continuity.n_collapsed_edges", "collapsed edges"),
            ("continuity.n_ambiguous_edges", "ambiguous edges"),
            ("continuity.c0_max_gap", "C0 max gap"),
            ("continuity.g1_max_angle_deg", "G1 max angle (degrees)"),
            ("continuity.c1_max_jump", "C1 max jump"),
        ],
    ),
];

/// The human report of `patches`: the network, the tessellation, the continuity.
fn write_patches_report(out: &mut dyn Write, r: &PatchesReport) -> Result<()> {
    let v = serde_json::to_value(r)?;
    let get = |key: &str| match key.split_once('.') {
        Some((outer, inner)) => format_value(&v[outer][inner]),
        None => format_value(&v[key]),
    };
    let sections: Vec<Section> = PATCHES_SECTIONS
        .iter()
        .map(|(heading, keys)| {
            keys.iter().fold(Section::new(*heading), |s, (k, label)| {
                s.line(*label, get(k))
            })
        })
        .collect();
    write_sections(out, &sections)?;
    Ok(())
}

/// `--samples N`: an N × N grid per patch as CSV, one row per sample, streamed.
fn write_samples(path: &Path, net: &egregium_parametric::PatchNetwork, n: usize) -> Result<()> {
    let rows = patch_samples(net, n).map_err(|e| match e {
        egregium_parametric::Error::InvalidParameter { reason, .. } => {
            anyhow::anyhow!("--samples {n}: {reason}")
        }
        e => e.into(),
    })?;
    write_file(path, |w| {
        writeln!(w, "{}", PATCH_SAMPLE_COLUMNS.join(","))?;
        for [p, rest @ ..] in rows {
            write!(w, "{p}")?;
            for x in rest {
                write!(w, ",{}", num(x))?;
            }
            writeln!(w)?;
        }
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The human reports show every key of the JSON but the ones their heading names.
    #[test]
    fn human_reports_show_every_key() {
        let p = CurvePoint::new("helix", &[], 1.0).unwrap();
        let keys = |v: Value| -> Vec<String> {
            let mut k: Vec<String> = v.as_object().unwrap().keys().cloned().collect();
            k.retain(|k| !["curve", "surface", "parameters", "t", "u", "v"].contains(&k.as_str()));
            k.sort();
            k
        };
        let sorted = |list: &[&str]| {
            let mut l: Vec<String> = list.iter().map(|s| (*s).to_owned()).collect();
            l.sort();
            l
        };
        assert_eq!(keys(serde_json::to_value(&p).unwrap()), sorted(CURVE_KEYS));
        let g = SurfacePoint::new("torus", &[], 0.1, 0.2).unwrap();
        assert_eq!(
            keys(serde_json::to_value(&g).unwrap()),
            sorted(SURFACE_KEYS)
        );
        assert_eq!(
            human(&serde_json::json!([[1.0, 0.5], [0.5, 2.0]])),
            "[[1, 0.5], [0.5, 2]]"
        );
    }
}
