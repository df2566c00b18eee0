//! `egregium energy REFERENCE DEFORMED`: bending and stretching energies between two meshes
//! with the same connectivity, thin over `egregium_shape::energies`.
//!
//! JSON keys (stable): `reference`, `deformed` (the file names), `options` (`mu`,
//! `lambda`), `n_faces` (faces of the file), `dropped_faces` (faces the mesh build dropped:
//! no energy), `totals` (`bending_shell`, `bending_mean`, `bending_shape_operator`,
//! `membrane`, `area`, `shape`, `metric`, `reference_area`, `deformed_area`) and `counts`
//! (`faces` (triangles), `degenerate_faces`, `faces_without_normals`, `interior_edges`,
//! `boundary_edges`, `skipped_edges`, `interior_vertices`, `skipped_vertices`). A total
//! that is infinite (a face collapsed to zero area) is written as `null`.
//!
//! The per-face CSV (`-o`) has one row per face of the file, in file order, with the
//! columns [`CSV_HEADER`]: the fields of `egregium_shape::FaceEnergy`. Edge-based bending
//! (`bending_shell`) goes half to each of an edge's two faces, vertex-based bending
//! (`bending_mean`) to a vertex's faces in proportion to their reference areas, so every
//! integrated column sums to its total. Undefined values are `nan`.

use std::fmt::Write as _;
use std::io::{self, Write};
use std::path::PathBuf;

use anyhow::{Context, Result, anyhow};
use clap::Args;
use egregium_shape::{EnergyCounts, EnergyOptions, EnergyTotals, FaceEnergy, energies};
use serde::Serialize;

use crate::input::{ReadArgs, load};
use crate::numbers::num;

/// The per-face CSV columns.
pub const CSV_HEADER: &str = "face,reference_area,deformed_area,trace_g,det_g,log_area_ratio,\
shape_strain,membrane,area,shape,metric,bending_shell,bending_mean,bending_shape_operator";

/// Arguments of `egregium energy`.
#[derive(Debug, Args)]
pub struct EnergyArgs {
    /// The reference (undeformed) mesh.
    pub reference: PathBuf,
    /// The deformed mesh: the same vertices and faces, in the same order, moved.
    pub deformed: PathBuf,
    /// Write per-face energies as CSV here (one row per face of the file).
    #[arg(short, long, value_name = "PER_FACE.csv")]
    pub output: Option<PathBuf>,
    /// Membrane weight μ of the length change (tr G).
    #[arg(long, default_value_t = EnergyOptions::default().mu, allow_negative_numbers = true)]
    pub mu: f64,
    /// Membrane weight λ of the area change (det G).
    #[arg(long, default_value_t = EnergyOptions::default().lambda, allow_negative_numbers = true)]
    pub lambda: f64,
    /// Print the totals and counts as pretty JSON and nothing else on stdout.
    #[arg(long)]
    pub json: bool,
    // `--format` names the format of both REFERENCE and DEFORMED.
    #[command(flatten)]
    pub read: ReadArgs,
}

/// What `energy --json` prints.
#[derive(Serialize)]
struct Report {
    reference: String,
    deformed: String,
    options: EnergyOptions,
    n_faces: usize,
    dropped_faces: usize,
    totals: EnergyTotals,
    counts: EnergyCounts,
}

/// `egregium energy`.
pub fn energy(args: &EnergyArgs, out: &mut dyn Write) -> Result<()> {
    let (rname, dname) = (args.reference.display(), args.deformed.display());
    let reference = load(&args.reference, &args.read)?.soup;
    let deformed = load(&args.deformed, &args.read)?.soup;
    let opts = EnergyOptions {
        mu: args.mu,
        lambda: args.lambda,
    };
    let e =
        energies(&reference, &deformed, &opts).map_err(|e| anyhow!("{rname} → {dname}: {e}"))?;
    notes(&rname.to_string(), &e.counts, e.dropped_faces);
    if let Some(o) = &args.output {
        std::fs::write(o, csv(&e.faces)).with_context(|| o.display().to_string())?;
    }
    if args.json {
        let report = Report {
            reference: rname.to_string(),
            deformed: dname.to_string(),
            options: opts,
            n_faces: e.faces.len(),
            dropped_faces: e.dropped_faces,
            totals: e.totals,
            counts: e.counts,
        };
        serde_json::to_writer_pretty(&mut *out, &report)?;
        writeln!(out)?;
        return Ok(());
    }
    let t = &e.totals;
    writeln!(
        out,
        "{rname} -> {dname}: {} faces ({} triangles)",
        e.faces.len(),
        e.counts.faces
    )?;
    writeln!(
        out,
        "bending:    shell {}  mean {}  shape_operator {}",
        num(t.bending_shell),
        num(t.bending_mean),
        num(t.bending_shape_operator)
    )?;
    writeln!(
        out,
        "stretching: membrane {}  area {}  shape {}  metric {}",
        num(t.membrane),
        num(t.area),
        num(t.shape),
        num(t.metric)
    )?;
    writeln!(
        out,
        "area:       reference {}  deformed {}",
        num(t.reference_area),
        num(t.deformed_area)
    )?;
    if let Some(o) = &args.output {
        writeln!(out, "per-face energies: {}", o.display())?;
    }
    Ok(())
}

/// Says on stderr what was left out of the energies.
fn notes(name: &str, c: &EnergyCounts, dropped: usize) {
    let mut err = io::stderr().lock();
    if c.degenerate_faces + dropped > 0 {
        let _ = writeln!(
            err,
            "egregium: note: {name}: {} degenerate triangles and {dropped} dropped faces have \
             no stretching (nan)",
            c.degenerate_faces
        );
    }
    if c.skipped_edges + c.skipped_vertices + c.faces_without_normals > 0 {
        let _ = writeln!(
            err,
            "egregium: note: {name}: {} edges, {} vertices and {} faces without bending terms \
             (degenerate faces, no curvature or normal)",
            c.skipped_edges, c.skipped_vertices, c.faces_without_normals
        );
    }
}

/// The per-face CSV.
fn csv(faces: &[FaceEnergy]) -> String {
    let mut s = String::with_capacity(200 * (faces.len() + 1));
    s.push_str(CSV_HEADER);
    s.push('\n');
    for (i, f) in faces.iter().enumerate() {
        let cols = [
            f.reference_area,
            f.deformed_area,
            f.trace_g,
            f.det_g,
            f.log_area_ratio,
            f.shape_strain,
            f.membrane,
            f.area,
            f.shape,
            f.metric,
            f.bending_shell,
            f.bending_mean,
            f.bending_shape_operator,
        ];
        let _ = write!(s, "{i}");
        for c in cols {
            let _ = write!(s, ",{}", num(c));
        }
        s.push('\n');
    }
    s
}
