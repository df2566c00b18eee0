//! `egregium morph build | sample | fit | evaluate`: thin layers over egregium-morph
//! (morphable models of meshes in dense correspondence, stored as `.npz`).

use std::io::{self, Write};
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use clap::{Args, Subcommand, ValueEnum};
use egregium::io::{Format, WriteOptions};
use egregium::morph::{
    Align, BuildOptions, Components, FitOptions, MorphableModel, QualityOptions, TrainingSet,
    evaluate,
};
use serde::Serialize;

use crate::input::{ReadArgs, load, print_warnings};

/// Arguments of `egregium morph`.
#[derive(Debug, Args)]
pub struct MorphArgs {
    /// What to do.
    #[command(subcommand)]
    pub command: MorphCommand,
}

/// The morphable-model commands.
#[derive(Debug, Subcommand)]
pub enum MorphCommand {
    /// Build a model from meshes in dense correspondence and write it as .npz.
    ///
    /// FILES_OR_DIR are mesh files (.obj, .ply, .stl, .off) or folders, whose mesh files
    /// are taken in name order; every mesh must have the first one's vertex count and
    /// faces (same corners, same order). The shapes are aligned (generalized Procrustes
    /// to a tolerance of 1e-14 of the mean's size), then PCA gives the mean, the modes and
    /// the σ's (standard deviations along the modes, divisor n − 1). The .npz opens with
    /// numpy.load alone: `mean` (3N), `basis` (3N × k, rows x1 y1 z1 x2 …), `sigma`,
    /// `faces`, ….
    Build(BuildArgs),
    /// Synthesize a shape (`--b`, coefficients in units of σ) or random shapes
    /// (`--random N`, b ~ N(0, I) from --seed) from a model.
    Sample(SampleArgs),
    /// Fit a model to a mesh: align it as the training shapes were aligned, solve for the
    /// coefficients (least squares, optionally with a Gaussian prior), report them.
    Fit(FitArgs),
    /// Model quality (ShapeWorks): compactness, generalization (leave-one-out) and
    /// specificity, each over k = 1 … K components.
    Evaluate(EvaluateArgs),
    /// An HTML page with PNGs in the style of Smith's Fig. 4.1: the mean and the mean ±3σ
    /// along the first modes, rendered by egregium's renderer, and the compactness curve.
    ///
    /// DIR gets `index.html`, `mean.png`, `mode1_minus3.png`, `mode1_plus3.png`, …,
    /// `modes.png` (all of them in one picture: a row per mode, −3σ, mean, +3σ) and
    /// `compactness.png` (created if needed; files of the same names are replaced).
    Report(ReportArgs),
}

/// The alignment named on the command line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum AlignArg {
    /// The coordinates as given.
    None,
    /// Rotation + translation per shape.
    Rigid,
    /// Rotation + translation + uniform scale per shape (the mean then has unit RMS
    /// radius).
    Similarity,
}

impl From<AlignArg> for Align {
    fn from(a: AlignArg) -> Self {
        match a {
            AlignArg::None => Align::None,
            AlignArg::Rigid => Align::Rigid,
            AlignArg::Similarity => Align::Similarity,
        }
    }
}

/// Arguments of `egregium morph build`.
#[derive(Debug, Args)]
pub struct BuildArgs {
    /// The training meshes: files, or folders of mesh files.
    #[arg(value_name = "FILES_OR_DIR", required = true)]
    pub inputs: Vec<PathBuf>,
    #[command(flatten)]
    pub read: ReadArgs,
    /// The model file to write (.npz; replaced if it exists).
    #[arg(short, long, value_name = "MODEL.npz")]
    pub output: PathBuf,
    /// How the shapes are aligned before the PCA.
    #[arg(long, value_enum, default_value_t = AlignArg::None)]
    pub align: AlignArg,
    /// Keep the first K components (default: all with non-zero variance, at most n − 1).
    #[arg(long, value_name = "K", conflicts_with = "variance")]
    pub components: Option<usize>,
    /// Keep the fewest components whose cumulative explained-variance ratio exceeds F
    /// (0 < F ≤ 1).
    #[arg(long, value_name = "F")]
    pub variance: Option<f64>,
    /// Per-vertex weights (≥ 0, e.g. 0 on a boundary band to ignore it in the alignment
    /// and the PCA): a text file of one number per vertex (separated by white space or
    /// commas; `#` starts a comment), or a float `.npy` of shape (N,).
    #[arg(long, value_name = "FILE")]
    pub weights: Option<PathBuf>,
    /// Print pretty JSON: `n_samples`, `n_vertices`, `n_components`, `sigma`,
    /// `explained_variance_ratio`, `compactness`, `alignment` (`method`, `iterations`,
    /// `residual`).
    #[arg(long)]
    pub json: bool,
}

/// Arguments of `egregium morph sample`.
#[derive(Debug, Args)]
pub struct SampleArgs {
    /// The model file.
    #[arg(value_name = "MODEL.npz")]
    pub model: PathBuf,
    /// Coefficients in units of σ, comma-separated (fewer than k: the rest are 0).
    #[arg(
        long,
        value_name = "B1,B2,..",
        allow_hyphen_values = true,
        required_unless_present = "random",
        conflicts_with = "random"
    )]
    pub b: Option<String>,
    /// Draw N random shapes instead; OUT is then a folder (created if needed) that gets
    /// `sample_0001.obj` … and `coefficients.csv` (`file,b1,…,bk`).
    #[arg(long, value_name = "N")]
    pub random: Option<usize>,
    /// The seed of --random.
    #[arg(long, value_name = "S", default_value_t = 0)]
    pub seed: u64,
    /// The mesh file to write (format by extension), or the folder with --random.
    #[arg(short, long, value_name = "OUT")]
    pub output: PathBuf,
}

/// Arguments of `egregium morph fit`.
#[derive(Debug, Args)]
pub struct FitArgs {
    /// The model file.
    #[arg(value_name = "MODEL.npz")]
    pub model: PathBuf,
    /// The mesh to fit (the model's vertex count, in its vertex order).
    #[arg(value_name = "MESH")]
    pub mesh: PathBuf,
    #[command(flatten)]
    pub read: ReadArgs,
    /// Use the first K components (default: all).
    #[arg(long, value_name = "K")]
    pub components: Option<usize>,
    /// The Gaussian prior's weight W ≥ 0: b minimises ‖x − s̄ − P diag(σ) b‖² + W ‖b‖²
    /// (W is a noise variance in the model's squared units; 0: least squares).
    #[arg(
        long,
        value_name = "W",
        default_value_t = 0.0,
        allow_negative_numbers = true
    )]
    pub prior: f64,
    /// Write the fitted mesh (in MESH's coordinates) to OUT.
    #[arg(short, long, value_name = "OUT")]
    pub output: Option<PathBuf>,
    /// Print pretty JSON: `b` (in units of σ), `rms_error` (root mean square of the
    /// per-vertex distances between MESH and the fit, in MESH's units), `mahalanobis`
    /// (‖b‖).
    #[arg(long)]
    pub json: bool,
}

/// Arguments of `egregium morph evaluate`.
#[derive(Debug, Args)]
pub struct EvaluateArgs {
    /// The training meshes: files, or folders of mesh files.
    #[arg(value_name = "FILES_OR_DIR", required = true)]
    pub inputs: Vec<PathBuf>,
    #[command(flatten)]
    pub read: ReadArgs,
    /// How the shapes are aligned (for every leave-one-out model too).
    #[arg(long, value_enum, default_value_t = AlignArg::None)]
    pub align: AlignArg,
    /// The largest k (default and at most: n − 2).
    #[arg(long, value_name = "K")]
    pub max_components: Option<usize>,
    /// Random shapes drawn per k for the specificity.
    #[arg(long, value_name = "N", default_value_t = 100)]
    pub samples: usize,
    /// Their seed.
    #[arg(long, value_name = "S", default_value_t = 0)]
    pub seed: u64,
    /// Print pretty JSON: `compactness`, `generalization`, `specificity` (arrays over
    /// k = 1 … K; the distances are mean vertex distances in the model's coordinates).
    #[arg(long)]
    pub json: bool,
}

/// Arguments of `egregium morph report`.
#[derive(Debug, Args)]
pub struct ReportArgs {
    /// The model file.
    #[arg(value_name = "MODEL.npz")]
    pub model: PathBuf,
    /// The folder to write.
    #[arg(short, long, value_name = "DIR")]
    pub output: PathBuf,
    /// How many modes to show (at most the model's).
    #[arg(long, value_name = "M", default_value_t = 3)]
    pub modes: usize,
    /// The camera: degrees about the up axis (y) from the front (+z).
    #[arg(
        long,
        value_name = "DEG",
        default_value_t = 25.0,
        allow_negative_numbers = true
    )]
    pub azimuth: f64,
    /// The camera: degrees above the horizon.
    #[arg(
        long,
        value_name = "DEG",
        default_value_t = 10.0,
        allow_negative_numbers = true
    )]
    pub elevation: f64,
}

/// `egregium morph …`.
pub fn morph(args: &MorphArgs, out: &mut dyn Write) -> Result<()> {
    match &args.command {
        MorphCommand::Build(a) => build(a, out),
        MorphCommand::Sample(a) => sample(a, out),
        MorphCommand::Fit(a) => fit(a, out),
        MorphCommand::Evaluate(a) => evaluate_cmd(a, out),
        MorphCommand::Report(a) => report(a, out),
    }
}

/// The mesh files the arguments name: files as given, folders' mesh files in name order.
fn expand(inputs: &[PathBuf]) -> Result<Vec<PathBuf>> {
    let mut files = Vec::new();
    for p in inputs {
        if p.is_dir() {
            let mut v: Vec<PathBuf> = std::fs::read_dir(p)
                .with_context(|| p.display().to_string())?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|f| f.is_file() && Format::from_path(f).is_ok())
                .collect();
            if v.is_empty() {
                bail!(
                    "{}: no mesh file (.obj, .ply, .stl, .off) in the folder",
                    p.display()
                );
            }
            v.sort();
            files.extend(v);
        } else {
            files.push(p.clone());
        }
    }
    Ok(files)
}

fn training_set(inputs: &[PathBuf], read: &ReadArgs) -> Result<TrainingSet> {
    let files = expand(inputs)?;
    if files.len() < 2 {
        bail!(
            "a morphable model needs at least 2 training meshes, got {}",
            files.len()
        );
    }
    let mut set = TrainingSet::with_capacity(files.len(), 0);
    // a training set's files usually share their quirks: each warning text is shown for
    // the first file that has it, and the files with nothing new are counted
    let mut seen = std::collections::HashSet::new();
    let mut quiet = 0;
    let opts = read.options(egregium::io::NonFinite::Reject);
    for f in &files {
        let loaded = egregium::io::read_with(f, &opts)?;
        let name = f.display().to_string();
        let new: Vec<_> = loaded
            .warnings
            .iter()
            .filter(|w| w.kind != egregium::io::WarningKind::Welded && seen.insert(w.to_string()))
            .collect();
        if new.is_empty() && !loaded.warnings.is_empty() {
            quiet += 1;
        }
        print_warnings(&name, new);
        set.push(&name, &loaded.soup)?;
        if set.len() == 1 {
            set.reserve(files.len() - 1);
        }
    }
    if quiet > 0 {
        let _ = writeln!(
            io::stderr(),
            "egregium: warning: {quiet} more file(s) had the same reader warnings"
        );
    }
    Ok(set)
}

#[derive(Serialize)]
struct AlignmentJson {
    method: &'static str,
    iterations: usize,
    residual: f64,
}

#[derive(Serialize)]
struct BuildReport {
    n_samples: usize,
    n_vertices: usize,
    n_components: usize,
    sigma: Vec<f64>,
    explained_variance_ratio: Vec<f64>,
    compactness: Vec<f64>,
    alignment: AlignmentJson,
}

fn warn_convergence(model: &MorphableModel) {
    let a = model.alignment();
    if !a.converged {
        let _ = writeln!(
            io::stderr(),
            "egregium: warning: the Procrustes alignment stopped after {} iterations before meeting its tolerance",
            a.iterations
        );
    }
}

fn build(args: &BuildArgs, out: &mut dyn Write) -> Result<()> {
    let components = match (args.components, args.variance) {
        (Some(k), _) => Components::Count(k),
        (None, Some(f)) => Components::Variance(f),
        (None, None) => Components::All,
    };
    let weights = args.weights.as_deref().map(read_weights).transpose()?;
    let set = training_set(&args.inputs, &args.read)?;
    let (n, nv) = (set.len(), set.n_vertices());
    let model = MorphableModel::build(
        set,
        &BuildOptions {
            align: args.align.into(),
            components,
            weights,
            ..Default::default()
        },
    )
    .map_err(|e| match (&e, &args.weights) {
        (egregium::morph::Error::Weights { .. }, Some(w)) => {
            anyhow::anyhow!("{}: {e}", w.display())
        }
        _ => e.into(),
    })?;
    warn_convergence(&model);
    model.save(&args.output)?;
    let a = model.alignment();
    if args.json {
        let r = BuildReport {
            n_samples: n,
            n_vertices: nv,
            n_components: model.n_components(),
            sigma: model.sigma().to_vec(),
            explained_variance_ratio: model.explained_variance_ratio().to_vec(),
            compactness: model.compactness(),
            alignment: AlignmentJson {
                method: a.method.name(),
                iterations: a.iterations,
                residual: a.residual,
            },
        };
        writeln!(out, "{}", serde_json::to_string_pretty(&r)?)?;
    } else {
        let c = model.compactness();
        writeln!(
            out,
            "{}: {n} shapes of {nv} vertices, {} components ({:.2} % of the variance), aligned: {} ({} iterations, residual {:.6})",
            args.output.display(),
            model.n_components(),
            100.0 * c.last().copied().unwrap_or(0.0),
            a.method.name(),
            a.iterations,
            a.residual
        )?;
        for (j, (s, r)) in model
            .sigma()
            .iter()
            .zip(model.explained_variance_ratio())
            .enumerate()
            .take(10)
        {
            writeln!(out, "  mode {:>2}: sigma {s:.6}, {:.3} %", j + 1, 100.0 * r)?;
        }
        if model.n_components() > 10 {
            writeln!(
                out,
                "  … {} more (--json lists them all)",
                model.n_components() - 10
            )?;
        }
    }
    Ok(())
}

/// The `--weights` file: `.npy` (float, 1-D) or text.
fn read_weights(path: &Path) -> Result<Vec<f64>> {
    let name = path.display().to_string();
    let bytes = std::fs::read(path).with_context(|| name.clone())?;
    if path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("npy"))
    {
        let a =
            egregium::morph::npz::read_npy(&bytes).map_err(|r| anyhow::anyhow!("{name}: {r}"))?;
        return match (a.shape.len(), a.data) {
            (1, egregium::morph::npz::NpyData::F64(v)) => Ok(v),
            _ => bail!("{name}: weights must be a 1-D float array"),
        };
    }
    let text = String::from_utf8(bytes).map_err(|_| anyhow::anyhow!("{name}: not text"))?;
    let mut w = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let line = line.split('#').next().unwrap_or("");
        for t in line
            .split(|c: char| c.is_whitespace() || c == ',')
            .filter(|t| !t.is_empty())
        {
            let v: f64 = t
                .parse()
                .map_err(|_| anyhow::anyhow!("{name}: {t:?} is not a number (line {})", i + 1))?;
            w.push(v);
        }
    }
    Ok(w)
}

fn parse_b(s: &str) -> Result<Vec<f64>> {
    s.split(',')
        .map(str::trim)
        .enumerate()
        .map(|(i, t)| {
            t.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .with_context(|| {
                    format!("--b: coefficient {} ({t:?}) is not a finite number", i + 1)
                })
        })
        .collect()
}

fn write_mesh(model: &MorphableModel, coords: &[f64], path: &Path) -> Result<()> {
    egregium::io::write(path, &model.soup(coords), &WriteOptions::default())?;
    Ok(())
}

fn sample(args: &SampleArgs, out: &mut dyn Write) -> Result<()> {
    let model = MorphableModel::load(&args.model)?;
    if let Some(b) = &args.b {
        Format::from_path(&args.output)?;
        let b = parse_b(b)?;
        let s = model.synthesize(&b)?;
        write_mesh(&model, &s, &args.output)?;
        writeln!(
            out,
            "{}: b = {:?} (Mahalanobis distance {:.6})",
            args.output.display(),
            b,
            MorphableModel::mahalanobis(&b)
        )?;
        return Ok(());
    }
    let n = args.random.unwrap_or(0);
    if n == 0 {
        bail!("--random: the number of samples must be at least 1");
    }
    let dir = &args.output;
    std::fs::create_dir_all(dir)
        .with_context(|| format!("{}: cannot create the folder", dir.display()))?;
    let mut csv = String::from("file");
    for j in 0..model.n_components() {
        csv.push_str(&format!(",b{}", j + 1));
    }
    csv.push('\n');
    // one at a time: a large N holds one shape in memory, not N
    for (i, b) in model
        .random_coefficients_iter(args.seed)
        .take(n)
        .enumerate()
    {
        let s = model.synthesize(&b)?;
        let name = format!("sample_{:04}.obj", i + 1);
        write_mesh(&model, &s, &dir.join(&name))?;
        csv.push_str(&name);
        for v in &b {
            csv.push(',');
            // shortest round-trip text
            csv.push_str(&v.to_string());
        }
        csv.push('\n');
    }
    let csv_path = dir.join("coefficients.csv");
    std::fs::write(&csv_path, csv)
        .with_context(|| format!("{}: cannot write", csv_path.display()))?;
    writeln!(
        out,
        "{}: {n} random shapes (seed {}) and coefficients.csv",
        dir.display(),
        args.seed
    )?;
    Ok(())
}

#[derive(Serialize)]
struct FitReport {
    b: Vec<f64>,
    rms_error: f64,
    mahalanobis: f64,
}

fn fit(args: &FitArgs, out: &mut dyn Write) -> Result<()> {
    if let Some(o) = &args.output {
        Format::from_path(o)?;
    }
    let model = MorphableModel::load(&args.model)?;
    let mesh = load(&args.mesh, &args.read)?;
    let name = args.mesh.display().to_string();
    let (offsets, indices) = model.connectivity();
    if mesh.soup.positions.len() != model.n_vertices() {
        bail!(
            "{name}: {} vertices, the model has {}",
            mesh.soup.positions.len(),
            model.n_vertices()
        );
    }
    if mesh.soup.offsets != offsets || mesh.soup.indices != indices {
        let _ = writeln!(
            io::stderr(),
            "egregium: warning: {name}: its faces differ from the model's (the fit uses the vertices alone)"
        );
    }
    let f = model
        .fit(
            &mesh.soup.positions,
            &FitOptions {
                components: args.components,
                prior: args.prior,
            },
        )
        .with_context(|| name.clone())?;
    if let Some(o) = &args.output {
        write_mesh(&model, &f.fitted, o)?;
    }
    if args.json {
        let r = FitReport {
            b: f.b.clone(),
            rms_error: f.rms_error,
            mahalanobis: f.mahalanobis,
        };
        writeln!(out, "{}", serde_json::to_string_pretty(&r)?)?;
    } else {
        writeln!(
            out,
            "{name}: {} components, rms error {:.6}, Mahalanobis distance {:.6}",
            f.b.len(),
            f.rms_error,
            f.mahalanobis
        )?;
        let b: Vec<String> = f.b.iter().map(|v| format!("{v:.4}")).collect();
        writeln!(out, "  b = {}", b.join(", "))?;
    }
    Ok(())
}

#[derive(Serialize)]
struct EvaluateReport {
    compactness: Vec<f64>,
    generalization: Vec<f64>,
    specificity: Vec<f64>,
}

fn evaluate_cmd(args: &EvaluateArgs, out: &mut dyn Write) -> Result<()> {
    let set = training_set(&args.inputs, &args.read)?;
    let q = evaluate(
        &set,
        &QualityOptions {
            build: BuildOptions {
                align: args.align.into(),
                ..Default::default()
            },
            max_components: args.max_components,
            specificity_samples: args.samples,
            seed: args.seed,
        },
    )?;
    if args.json {
        let r = EvaluateReport {
            compactness: q.compactness,
            generalization: q.generalization,
            specificity: q.specificity,
        };
        writeln!(out, "{}", serde_json::to_string_pretty(&r)?)?;
    } else {
        writeln!(
            out,
            "{} shapes; per k: compactness, generalization, specificity (mean vertex distances)",
            set.len()
        )?;
        for k in 0..q.compactness.len() {
            writeln!(
                out,
                "  k {:>2}: {:.6}  {:.6}  {:.6}",
                k + 1,
                q.compactness[k],
                q.generalization[k],
                q.specificity[k]
            )?;
        }
    }
    Ok(())
}

/// Size of the shape pictures.
const SHAPE_SIZE: (u32, u32) = (320, 360);
/// Size of the compactness plot.
const PLOT_SIZE: (u32, u32) = (640, 360);

fn write_file(path: &Path, bytes: &[u8]) -> Result<()> {
    std::fs::write(path, bytes).with_context(|| format!("{}: cannot write", path.display()))
}

fn report(args: &ReportArgs, out: &mut dyn Write) -> Result<()> {
    let model = MorphableModel::load(&args.model)?;
    if args.modes == 0 {
        bail!("--modes must be at least 1");
    }
    if !(args.azimuth.is_finite() && args.elevation.is_finite()) {
        bail!("--azimuth and --elevation must be finite");
    }
    let dir = &args.output;
    std::fs::create_dir_all(dir)
        .with_context(|| format!("{}: cannot create the folder", dir.display()))?;
    let opts = egregium_render::RenderOptions {
        size: SHAPE_SIZE,
        view: egregium_render::View::Orbit {
            azimuth: args.azimuth,
            elevation: args.elevation,
        },
        ..Default::default()
    };
    let picture = |coords: &[f64], name: &str| -> Result<egregium_render::Image> {
        let img = egregium_render::render(&model.soup(coords), &opts);
        write_file(&dir.join(name), &img.to_png_bytes()?)?;
        Ok(img)
    };
    let mean = picture(model.mean(), "mean.png")?;
    let m = args.modes.min(model.n_components());
    // modes.png: one row per mode, −3σ, mean, +3σ (Smith's Fig. 4.1)
    let (w, h) = SHAPE_SIZE;
    let mut grid = egregium_render::Image::filled(3 * w, m as u32 * h, opts.background);
    let mut paste = |img: &egregium_render::Image, col: u32, row: u32| {
        for y in 0..h.min(img.height()) {
            for x in 0..w.min(img.width()) {
                grid.set_pixel(col * w + x, row * h + y, img.pixel(x, y));
            }
        }
    };
    let mut rows = String::new();
    for j in 0..m {
        let mut b = vec![0.0; j + 1];
        for (c, tag, col) in [(-3.0, "minus3", 0), (3.0, "plus3", 2)] {
            b[j] = c;
            let img = picture(&model.synthesize(&b)?, &format!("mode{}_{tag}.png", j + 1))?;
            paste(&img, col, j as u32);
        }
        paste(&mean, 1, j as u32);
        rows.push_str(&format!(
            "<tr><th>mode {n}<br>σ = {s:.6}<br>{r:.2} % of the variance</th>\
             <td><img src=\"mode{n}_minus3.png\" alt=\"mean − 3σ{n} e{n}\"><br>−3σ</td>\
             <td><img src=\"mean.png\" alt=\"mean\"><br>mean</td>\
             <td><img src=\"mode{n}_plus3.png\" alt=\"mean + 3σ{n} e{n}\"><br>+3σ</td></tr>\n",
            n = j + 1,
            s = model.sigma()[j],
            r = 100.0 * model.explained_variance_ratio()[j],
        ));
    }
    write_file(&dir.join("modes.png"), &grid.to_png_bytes()?)?;
    let c = model.compactness();
    write_file(
        &dir.join("compactness.png"),
        &compactness_plot(&c).to_png_bytes()?,
    )?;
    let a = model.alignment();
    let values: String = c
        .iter()
        .enumerate()
        .map(|(k, v)| format!("<tr><td>{}</td><td>{v:.6}</td></tr>", k + 1))
        .collect();
    let name = html_escape(&args.model.display().to_string());
    let html = format!(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\
         <title>Morphable model {name}</title><style>\
         body{{font-family:sans-serif;margin:2em;color:#222}} td,th{{text-align:center;padding:4px}}\
         th{{font-weight:normal}} table.v td{{text-align:right;font-family:monospace}}</style></head><body>\n\
         <h1>Morphable model</h1>\n<p>{name}: {ns} training shapes of {nv} vertices, {k} components \
         ({pct:.2} % of the variance), aligned: {am} ({ai} iterations, residual {ar:.6}).</p>\n\
         <h2>Modes</h2>\n<p>The mean and the mean ± 3σ along each mode (s = s̄ + 3σⱼ eⱼ).</p>\n\
         <table>\n{rows}</table>\n<h2>Compactness</h2>\n<p>Cumulative explained-variance \
         ratio against the number of components k (1 … {k}), from 0 to 1.</p>\n\
         <img src=\"compactness.png\" alt=\"compactness curve\">\n<table class=\"v\">\
         <tr><th>k</th><th>compactness</th></tr>{values}</table>\n</body></html>\n",
        ns = model.n_samples(),
        nv = model.n_vertices(),
        k = model.n_components(),
        pct = 100.0 * c.last().copied().unwrap_or(0.0),
        am = a.method.name(),
        ai = a.iterations,
        ar = a.residual,
    );
    write_file(&dir.join("index.html"), html.as_bytes())?;
    writeln!(
        out,
        "{}: index.html, mean.png, {} mode pictures, modes.png, compactness.png",
        dir.display(),
        2 * m
    )?;
    Ok(())
}

fn html_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// The compactness curve: k on x (1 … K), the ratio on y (0 … 1), grid lines at every
/// 0.1, a dot per k joined by segments.
fn compactness_plot(c: &[f64]) -> egregium_render::Image {
    let (w, h) = PLOT_SIZE;
    let mut img = egregium_render::Image::filled(w, h, [255, 255, 255]);
    let (x0, x1, y0, y1) = (40.0, f64::from(w) - 20.0, f64::from(h) - 30.0, 20.0);
    let k = c.len().max(2) as f64;
    let px = |i: usize| x0 + (x1 - x0) * i as f64 / (k - 1.0);
    let py = |v: f64| y0 + (y1 - y0) * v.clamp(0.0, 1.0);
    let line = |img: &mut egregium_render::Image, a: (f64, f64), b: (f64, f64), col: [u8; 3]| {
        let n = ((b.0 - a.0).abs().max((b.1 - a.1).abs()).ceil() as usize).max(1);
        for s in 0..=n {
            let t = s as f64 / n as f64;
            let (x, y) = (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1));
            if x >= 0.0 && y >= 0.0 && x < f64::from(w) && y < f64::from(h) {
                img.set_pixel(x as u32, y as u32, col);
            }
        }
    };
    for g in 0..=10 {
        let y = py(f64::from(g) / 10.0);
        line(&mut img, (x0, y), (x1, y), [225, 225, 225]);
    }
    line(&mut img, (x0, y0), (x1, y0), [0, 0, 0]);
    line(&mut img, (x0, y0), (x0, y1), [0, 0, 0]);
    for i in 0..c.len() {
        line(&mut img, (px(i), y0), (px(i), y0 + 5.0), [0, 0, 0]);
    }
    let blue = [31, 119, 180];
    for i in 1..c.len() {
        for d in [-0.5, 0.0, 0.5] {
            line(
                &mut img,
                (px(i - 1), py(c[i - 1]) + d),
                (px(i), py(c[i]) + d),
                blue,
            );
        }
    }
    for (i, &v) in c.iter().enumerate() {
        let (cx, cy) = (px(i), py(v));
        for dx in -3i32..=3 {
            for dy in -3i32..=3 {
                if dx * dx + dy * dy <= 9 {
                    let (x, y) = (cx + f64::from(dx), cy + f64::from(dy));
                    if x >= 0.0 && y >= 0.0 && x < f64::from(w) && y < f64::from(h) {
                        img.set_pixel(x as u32, y as u32, blue);
                    }
                }
            }
        }
    }
    img
}
