//! `egregium depth to-points` and `egregium depth from-mesh`: thin layers over
//! egregium-points' depth maps (pinhole camera in OpenCV's axes by default).

use std::io::Write;
use std::path::PathBuf;

use anyhow::{Context, Result, bail};
use clap::{Args, Subcommand, ValueEnum};
use egregium::io::WriteOptions;
use egregium::points::depth::DEFAULT_PNG_SCALE;
use egregium::points::{
    BackProjectOptions, CloudWriteOptions, Convention, Intrinsics, back_project, depth_from_mesh,
    read_depth, write_cloud, write_depth,
};
use serde::Serialize;

use crate::input::{Input, ReadArgs, non_finite};

/// Arguments of `egregium depth`.
#[derive(Debug, Args)]
pub struct DepthArgs {
    /// What to do.
    #[command(subcommand)]
    pub command: DepthCommand,
}

/// The depth-map commands.
#[derive(Debug, Subcommand)]
pub enum DepthCommand {
    /// Back-project a depth image into camera coordinates: a cloud (or with --mesh the
    /// triangulated pixel grid).
    ///
    /// DEPTH is a 16-bit grayscale .png (z = value / --scale, 0: no depth), a float .npy
    /// (height, width) of z itself, or a grayscale .pfm. Pixel (u, v) at depth z becomes
    /// ((u − cx) z / fx, (v − cy) z / fy, z) in OpenCV's axes (x right, y down, z
    /// forward), as Open3D's create_from_depth_image. The cloud keeps the pixels with depth
    /// row by row, with their pixel as the fields u and v.
    ToPoints(ToPointsArgs),
    /// The depth map a pinhole camera sees of a mesh, exact at each pixel's centre.
    ///
    /// Each pixel's ray through its centre is intersected with the mesh (watertight, no
    /// clipping needed); the depth is z along the optical axis, 0 where nothing is hit.
    FromMesh(FromMeshArgs),
}

/// Camera axes named on the command line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum ConventionArg {
    /// x right, y down, z forward (OpenCV, Open3D).
    Opencv,
    /// x right, y up, looking down −z (OpenGL).
    Opengl,
}

impl From<ConventionArg> for Convention {
    fn from(c: ConventionArg) -> Self {
        match c {
            ConventionArg::Opencv => Convention::OpenCv,
            ConventionArg::Opengl => Convention::OpenGl,
        }
    }
}

/// Arguments of `egregium depth to-points`.
#[derive(Debug, Args)]
pub struct ToPointsArgs {
    /// The depth image (.png, .npy, .pfm).
    pub depth: PathBuf,
    /// The camera: focal lengths and principal point in pixels.
    #[arg(long, value_name = "FX,FY,CX,CY", allow_hyphen_values = true)]
    pub intrinsics: String,
    /// Stored units per scene unit of a 16-bit depth (PNG or u2 .npy).
    #[arg(long, value_name = "S", default_value_t = DEFAULT_PNG_SCALE)]
    pub scale: f64,
    /// Drop depths beyond Z (scene units).
    #[arg(long, value_name = "Z")]
    pub truncate: Option<f64>,
    /// Camera axes of the output.
    #[arg(long, value_enum, default_value_t = ConventionArg::Opencv)]
    pub convention: ConventionArg,
    /// Add normals from the neighbouring pixels (turned toward the camera).
    #[arg(long)]
    pub normals: bool,
    /// Write the pixel grid triangulated as a mesh instead of a cloud (triangles whose
    /// depths differ by more than --max-jump of the nearest are left out).
    #[arg(long)]
    pub mesh: bool,
    /// Largest relative depth difference within a triangle or a normal's stencil.
    #[arg(long, value_name = "J", default_value_t = 0.05)]
    pub max_jump: f64,
    /// The cloud (.ply, .xyz, .csv, ...) or, with --mesh, the mesh (.ply, .obj, ...) to
    /// write.
    #[arg(short, long, value_name = "OUT")]
    pub output: PathBuf,
    /// Print `input`, `output`, `width`, `height`, `n_valid_pixels`, `n_points`,
    /// `n_faces` (null without --mesh) as pretty JSON.
    #[arg(long)]
    pub json: bool,
}

/// Arguments of `egregium depth from-mesh`.
#[derive(Debug, Args)]
pub struct FromMeshArgs {
    /// The mesh file (.obj, .ply, .stl, .off).
    pub mesh: PathBuf,
    #[command(flatten)]
    pub read: ReadArgs,
    /// The camera: focal lengths and principal point in pixels.
    #[arg(long, value_name = "FX,FY,CX,CY", allow_hyphen_values = true)]
    pub intrinsics: String,
    /// The image size in pixels.
    #[arg(long, value_name = "W,H")]
    pub size: String,
    /// The world-to-camera transform, 16 numbers row by row (last row 0,0,0,1); default
    /// the identity.
    #[arg(long, value_name = "M11,M12,..,M44", allow_hyphen_values = true)]
    pub pose: Option<String>,
    /// Stored units per scene unit in a 16-bit PNG.
    #[arg(long, value_name = "S", default_value_t = DEFAULT_PNG_SCALE)]
    pub scale: f64,
    /// Camera axes of the pose.
    #[arg(long, value_enum, default_value_t = ConventionArg::Opencv)]
    pub convention: ConventionArg,
    /// The depth image to write: .png (16-bit, z · scale) or .npy (float32 z).
    #[arg(short, long, value_name = "DEPTH")]
    pub output: PathBuf,
    /// Print `input`, `output`, `width`, `height`, `n_valid_pixels`, `depth_min`,
    /// `depth_max` as pretty JSON.
    #[arg(long)]
    pub json: bool,
}

/// `egregium depth`.
pub fn depth(args: &DepthArgs, out: &mut dyn Write) -> Result<()> {
    match &args.command {
        DepthCommand::ToPoints(a) => to_points(a, out),
        DepthCommand::FromMesh(a) => from_mesh(a, out),
    }
}

/// `N` comma-separated finite numbers.
fn numbers<const N: usize>(s: &str, what: &str) -> Result<[f64; N]> {
    let v: Vec<f64> = s
        .split(',')
        .map(|t| t.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .with_context(|| format!("{what} {s:?}: not {N} comma-separated numbers"))?;
    match <[f64; N]>::try_from(v) {
        Ok(a) if a.iter().all(|x| x.is_finite()) => Ok(a),
        _ => bail!("{what} {s:?}: expected {N} finite comma-separated numbers"),
    }
}

fn intrinsics(s: &str) -> Result<Intrinsics> {
    let [fx, fy, cx, cy] = numbers::<4>(s, "--intrinsics")?;
    Intrinsics::new(fx, fy, cx, cy).context("--intrinsics")
}

#[derive(Serialize)]
struct ToPointsReport {
    input: String,
    output: String,
    width: usize,
    height: usize,
    n_valid_pixels: usize,
    n_points: usize,
    n_faces: Option<usize>,
}

fn to_points(args: &ToPointsArgs, out: &mut dyn Write) -> Result<()> {
    let cam = intrinsics(&args.intrinsics)?;
    if !(args.max_jump.is_finite() && args.max_jump >= 0.0) {
        bail!("--max-jump {}: must be finite and ≥ 0", args.max_jump);
    }
    let map = read_depth(&args.depth, args.scale)?;
    let opts = BackProjectOptions {
        truncate: args.truncate,
        convention: args.convention.into(),
    };
    let grid = back_project(&map, &cam, &opts);
    let normals = args.normals.then(|| grid.normals(args.max_jump));
    let (n_points, n_faces) = if args.mesh {
        let mut soup = grid.triangulate(args.max_jump);
        if let Some(n) = &normals {
            let keep = grid.points.iter().zip(n).filter(|(p, _)| !p[0].is_nan());
            soup.attributes.vertex_normals = Some(keep.map(|(_, n)| *n).collect());
        }
        egregium::io::write(&args.output, &soup, &WriteOptions::default())?;
        (soup.n_vertices(), Some(soup.n_faces()))
    } else {
        let cloud = grid.to_cloud(normals.as_deref());
        write_cloud(&args.output, &cloud, &CloudWriteOptions::default())?;
        (cloud.len(), None)
    };
    let report = ToPointsReport {
        input: args.depth.display().to_string(),
        output: args.output.display().to_string(),
        width: map.width,
        height: map.height,
        n_valid_pixels: map.n_valid(),
        n_points,
        n_faces,
    };
    if args.json {
        writeln!(out, "{}", serde_json::to_string_pretty(&report)?)?;
    } else {
        let faces = n_faces.map_or(String::new(), |f| format!(", {f} triangles"));
        writeln!(
            out,
            "{} -> {}: {} × {} pixels, {} points{faces}",
            report.input, report.output, map.width, map.height, n_points
        )?;
    }
    Ok(())
}

#[derive(Serialize)]
struct FromMeshReport {
    input: String,
    output: String,
    width: usize,
    height: usize,
    n_valid_pixels: usize,
    depth_min: Option<f64>,
    depth_max: Option<f64>,
}

fn from_mesh(args: &FromMeshArgs, out: &mut dyn Write) -> Result<()> {
    let cam = intrinsics(&args.intrinsics)?;
    let [w, h] = numbers::<2>(&args.size, "--size")?;
    if w.fract() != 0.0 || h.fract() != 0.0 || w < 1.0 || h < 1.0 {
        bail!(
            "--size {}: expected two positive whole numbers W,H",
            args.size
        );
    }
    let pose = args
        .pose
        .as_deref()
        .map(|p| -> Result<[[f64; 4]; 4]> {
            let m = numbers::<16>(p, "--pose")?;
            Ok(std::array::from_fn(|r| {
                std::array::from_fn(|c| m[4 * r + c])
            }))
        })
        .transpose()?;
    let input = Input::read(&args.mesh, &args.read, non_finite(false))?;
    let map = depth_from_mesh(
        &input.loaded.soup,
        &cam,
        w as usize,
        h as usize,
        pose.as_ref(),
        args.convention.into(),
    )
    .with_context(|| input.name.clone())?;
    write_depth(&args.output, &map, args.scale)?;
    let valid = map.depth.iter().copied().filter(|z| *z > 0.0);
    let report = FromMeshReport {
        input: input.name.clone(),
        output: args.output.display().to_string(),
        width: map.width,
        height: map.height,
        n_valid_pixels: map.n_valid(),
        depth_min: valid.clone().reduce(f64::min),
        depth_max: valid.reduce(f64::max),
    };
    if args.json {
        writeln!(out, "{}", serde_json::to_string_pretty(&report)?)?;
    } else {
        writeln!(
            out,
            "{} -> {}: {} × {} pixels, {} with depth",
            report.input, report.output, map.width, map.height, report.n_valid_pixels
        )?;
    }
    Ok(())
}
