//! `egregium sdf`: the signed distance to a mesh at query points (CSV) or on a dense grid
//! (NumPy `.npy`).
//!
//! `--query POINTS.csv -o OUT.csv`: input rows `x,y,z` (an optional first line `x,y,z`,
//! blank lines skipped), output one row per input row, in order, under the header
//! `x,y,z,distance,winding_number,closest_x,closest_y,closest_z,face`: the signed distance
//! (negative inside), the generalized winding number, the closest point of the mesh and the
//! polygon of the file it lies on (0-based, in file order; polygons are fan-triangulated).
//!
//! `--grid N -o OUT.npy`: N³ samples of the signed distance spanning the box (by default the
//! mesh's box grown by 5 % on each side; `--bounds`), corners included, as a NumPy array of
//! shape `(N, N, N)` of little-endian f64 in Fortran order, so that `a[i, j, k]` is the
//! value at `(x0 + i·hx, y0 + j·hy, z0 + k·hz)`, `h = (max − min) / (N − 1)`: x is the first
//! axis. The box is printed on stdout.

use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, anyhow, bail};
use clap::{Args, ValueEnum};
use egregium::implicit::{GridOptions, Implicit, MeshSdf, Sign, Winding};

use crate::input::{ReadArgs, load};

/// Most query points one file may hold.
pub const MAX_QUERIES: usize = 50_000_000;
/// Most bytes a query file may have (checked before it is read).
const MAX_QUERY_BYTES: u64 = 4 << 30;

/// How the sign is decided.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum SignArg {
    /// The generalized winding number: inside where |w| > ½ (meshes with holes, soups).
    Winding,
    /// The angle-weighted pseudonormal at the closest point (closed, oriented meshes).
    Pseudonormal,
}

/// Arguments of `egregium sdf`.
#[derive(Debug, Args)]
pub struct SdfArgs {
    /// The mesh file (OBJ, PLY, STL, OFF).
    pub mesh: PathBuf,
    /// Query points: a CSV file of `x,y,z` rows (at most 50 000 000).
    #[arg(
        long,
        value_name = "POINTS.csv",
        conflicts_with = "grid",
        required_unless_present = "grid"
    )]
    pub query: Option<PathBuf>,
    /// Sample a dense N × N × N grid instead (2 ≤ N; the 8 N³ bytes must stay under 1 GiB,
    /// checked before anything is allocated) and write it as .npy.
    #[arg(long, value_name = "N")]
    pub grid: Option<usize>,
    /// The grid's box `x0,y0,z0,x1,y1,z1` (default: the mesh's box grown by 5 %).
    #[arg(
        long,
        value_name = "x0,y0,z0,x1,y1,z1",
        allow_hyphen_values = true,
        requires = "grid"
    )]
    pub bounds: Option<String>,
    /// The output: CSV for --query, .npy for --grid (replaced if it exists).
    #[arg(short, long, value_name = "OUT")]
    pub output: PathBuf,
    /// The sign: winding (default) or pseudonormal.
    #[arg(long, value_enum, default_value_t = SignArg::Winding)]
    pub sign: SignArg,
    /// Exact winding numbers (the sum of all solid angles, O(faces) per point) instead of
    /// the fast hierarchical approximation (for the sign and the winding_number column).
    #[arg(long, conflicts_with = "beta")]
    pub exact: bool,
    /// The fast winding number's accuracy parameter β ≥ 1 (libigl's default 2; the error
    /// falls like β⁻³, β = 3 keeps it under 1e-3 on the reference meshes).
    #[arg(long, value_name = "BETA", default_value_t = Winding::DEFAULT_BETA)]
    pub beta: f64,
    /// Worker threads (0: all the machine has).
    #[arg(long, value_name = "N", default_value_t = 0)]
    pub threads: usize,
    #[command(flatten)]
    pub read: ReadArgs,
}

/// `egregium sdf`.
pub fn sdf(args: &SdfArgs, out: &mut dyn Write) -> Result<()> {
    let winding = if args.exact {
        Winding::EXACT
    } else {
        Winding::fast(args.beta).map_err(|e| anyhow!("--beta: {e}"))?
    };
    let sign = match args.sign {
        SignArg::Winding => Sign::Winding(winding),
        SignArg::Pseudonormal => Sign::Pseudonormal,
    };
    if let Some(n) = args.grid {
        if !has_extension(&args.output, "npy") {
            bail!(
                "{}: --grid writes NumPy .npy: name the output *.npy",
                args.output.display()
            );
        }
        let bounds = args.bounds.as_deref().map(parse_bounds).transpose()?;
        // the grid's size before reading anything
        let check = bounds.unwrap_or([[0.0; 3], [1.0; 3]]);
        egregium::implicit::Grid::check(check, [n; 3], &GridOptions::default())
            .with_context(|| format!("--grid {n}"))?;
        let name = args.mesh.display().to_string();
        let soup = load(&args.mesh, &args.read)?.soup;
        let sdf = MeshSdf::from_soup(&soup, sign).with_context(|| name.clone())?;
        let bounds = match bounds {
            Some(b) => b,
            None => {
                let [lo, hi] = sdf.bounds().expect("a mesh has a box");
                let mut b = [lo, hi];
                for i in 0..3 {
                    let pad = 0.05 * (hi[i] - lo[i]).max(1e-9 * (1.0 + lo[i].abs()));
                    b[0][i] -= pad;
                    b[1][i] += pad;
                }
                b
            }
        };
        let grid = sdf
            .grid(bounds, [n; 3], &GridOptions::default(), args.threads)
            .with_context(|| format!("--grid {n}"))?;
        write_file(&args.output, |w| {
            egregium::io::npy::write_npy_ordered(
                w,
                &[n; 3],
                egregium::io::npy::Dtype::F64,
                grid.values(),
                true,
            )
        })?;
        let inside = grid.values().iter().filter(|v| **v < 0.0).count();
        writeln!(
            out,
            "{name} -> {}: {n}³ signed distances (x first axis, Fortran order), {inside} inside; \
             box {:?} .. {:?}",
            args.output.display(),
            bounds[0],
            bounds[1]
        )?;
        return Ok(());
    }
    let query = args
        .query
        .as_ref()
        .expect("clap requires --query or --grid");
    let points = read_points(query)?;
    let name = args.mesh.display().to_string();
    let soup = load(&args.mesh, &args.read)?.soup;
    let sdf = MeshSdf::from_soup(&soup, sign)
        .with_context(|| name.clone())?
        .with_winding(winding);
    let rows = sdf.query_batch(&points, args.threads)?;
    write_file(&args.output, |w| {
        writeln!(
            w,
            "x,y,z,distance,winding_number,closest_x,closest_y,closest_z,face"
        )?;
        for (p, q) in points.iter().zip(&rows) {
            writeln!(
                w,
                "{},{},{},{},{},{},{},{},{}",
                p[0],
                p[1],
                p[2],
                q.distance,
                q.winding_number,
                q.closest[0],
                q.closest[1],
                q.closest[2],
                sdf.polygon_of(q.face)
            )?;
        }
        Ok(())
    })?;
    let inside = rows.iter().filter(|q| q.distance < 0.0).count();
    writeln!(
        out,
        "{name} -> {}: {} points, {inside} inside (x,y,z,distance,winding_number,closest_x,\
         closest_y,closest_z,face)",
        args.output.display(),
        rows.len()
    )?;
    Ok(())
}

fn has_extension(p: &Path, ext: &str) -> bool {
    p.extension().is_some_and(|e| e.eq_ignore_ascii_case(ext))
}

fn write_file(path: &Path, body: impl FnOnce(&mut dyn Write) -> std::io::Result<()>) -> Result<()> {
    egregium::io::atomic::write_atomically(path, |e| e, body)
        .with_context(|| format!("{}: cannot write", path.display()))
}

/// `x0,y0,z0,x1,y1,z1`.
fn parse_bounds(s: &str) -> Result<[[f64; 3]; 2]> {
    let v: Vec<f64> = s
        .split(',')
        .map(|x| x.trim().parse::<f64>())
        .collect::<std::result::Result<_, _>>()
        .map_err(|_| anyhow!("--bounds: expected six numbers x0,y0,z0,x1,y1,z1, got {s:?}"))?;
    if v.len() != 6 || v.iter().any(|x| !x.is_finite()) {
        bail!("--bounds: expected six finite numbers x0,y0,z0,x1,y1,z1, got {s:?}");
    }
    Ok([[v[0], v[1], v[2]], [v[3], v[4], v[5]]])
}

/// The points of a CSV file of `x,y,z` rows: an optional header `x,y,z`, blank lines
/// skipped, every other line three finite numbers; errors name the file and line.
pub fn read_points(path: &Path) -> Result<Vec<[f64; 3]>> {
    let name = path.display();
    let len = std::fs::metadata(path)
        .with_context(|| name.to_string())?
        .len();
    if len > MAX_QUERY_BYTES {
        bail!("{name}: {len} bytes, over the cap of {MAX_QUERY_BYTES} bytes for a query file");
    }
    let bytes = std::fs::read(path).with_context(|| name.to_string())?;
    let text = std::str::from_utf8(&bytes)
        .map_err(|e| anyhow!("{name}: not UTF-8 text (byte {})", e.valid_up_to()))?;
    let mut points = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() {
            continue;
        }
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        if i == 0 && fields == ["x", "y", "z"] {
            continue;
        }
        if fields.len() != 3 {
            bail!(
                "{name}: line {}: expected 3 comma-separated numbers x,y,z, got {} fields",
                i + 1,
                fields.len()
            );
        }
        let mut p = [0.0; 3];
        for (k, f) in fields.iter().enumerate() {
            p[k] = match f.parse::<f64>() {
                Ok(v) if v.is_finite() => v,
                _ => bail!(
                    "{name}: line {}: column {} is {f:?}, not a finite number",
                    i + 1,
                    ["x", "y", "z"][k]
                ),
            };
        }
        if points.len() == MAX_QUERIES {
            bail!("{name}: line {}: more than {MAX_QUERIES} points", i + 1);
        }
        points.push(p);
    }
    Ok(points)
}
