//! The analyses a batch can run on each mesh, by name, and the one place that runs them:
//! each calls the function its single-file command calls, so that a record's member holds
//! the keys of that command's `--json`.

use std::fmt;
use std::path::PathBuf;

use anyhow::{Result, bail};
use egregium::core::PolygonSoup;
use egregium::core::diagnosis::diagnose;
use egregium_geom::{BoundaryOperator, PrincipalOptions, soup_curvatures_with};
use egregium_shape::SymmetryOptions;

use crate::curvature_summary::CurvatureSummary;
use crate::input::ReadArgs;
use crate::shape_cmds::{
    NormalizeChoice, NormalizeReport, SymmetryReport, normalization, symmetry_of,
};
use crate::spectrum_cmd::{LaplacianArg, MassArg, SpectrumArgs, spectrum_of};

/// Most eigenvalues `spectrum:K` may ask for (the single-file command takes any `--k`, but
/// a batch asking for more is almost surely a typo, and every mesh would pay for it).
const MAX_SPECTRUM_K: usize = 1000;

/// One analysis of `--analysis`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Analysis {
    /// `info --json`: the diagnosis.
    Info,
    /// `curvature --json`: the curvature summary (default `--boundary-operator`).
    CurvatureSummary,
    /// `normalize --json` with the defaults of `normalize` (`output` is `null`: a batch
    /// writes no mesh).
    Normalize,
    /// `symmetry --json` with the default `--samples`.
    Symmetry,
    /// `spectrum --json --k K` with the default Laplacian and mass.
    Spectrum(usize),
    /// Test-only, hidden from `--help` and adding no member to the records: on a mesh
    /// whose path contains the text, the worker misbehaves as named (`sleep`: sleeps
    /// forever; `slow`: sleeps 20 ms, to make a run last long enough to be killed; `alloc`: allocates and touches memory without bound; `panic`: panics;
    /// `exit`: exits with status 3), so that the tests can reach the timeout, memory and
    /// crash paths, which no real input reaches: the readers never hang or over-allocate.
    Debug(DebugKind, String),
}

/// What a [`Analysis::Debug`] does.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DebugKind {
    /// Sleeps forever.
    Sleep,
    /// Sleeps 20 ms.
    Slow,
    /// Allocates and touches memory until the allocator fails.
    Alloc,
    /// Panics.
    Panic,
    /// Exits the worker with status 3.
    Exit,
}

impl Analysis {
    /// Parses one name of `--analysis`.
    pub fn parse(s: &str) -> Result<Self> {
        let s = s.trim();
        Ok(match s {
            "info" => Self::Info,
            "curvature-summary" | "curvature_summary" => Self::CurvatureSummary,
            "normalize" => Self::Normalize,
            "symmetry" => Self::Symmetry,
            "spectrum" => Self::Spectrum(10),
            _ => {
                if let Some(k) = s.strip_prefix("spectrum:") {
                    match k.parse::<usize>() {
                        Ok(k) if (1..=MAX_SPECTRUM_K).contains(&k) => Self::Spectrum(k),
                        _ => bail!(
                            "--analysis {s}: K must be a whole number from 1 to {MAX_SPECTRUM_K}"
                        ),
                    }
                } else if let Some(rest) = s.strip_prefix("debug-") {
                    let (kind, text) = rest.split_once(':').unwrap_or((rest, ""));
                    let kind = match kind {
                        "sleep" => DebugKind::Sleep,
                        "slow" => DebugKind::Slow,
                        "alloc" => DebugKind::Alloc,
                        "panic" => DebugKind::Panic,
                        "exit" => DebugKind::Exit,
                        _ => bail!("unknown analysis `{s}`"),
                    };
                    if text.is_empty() {
                        bail!("--analysis {s}: needs :TEXT (the paths it applies to)");
                    }
                    Self::Debug(kind, text.to_owned())
                } else {
                    bail!(
                        "unknown analysis `{s}` (known: info, curvature-summary, normalize, \
                         symmetry, spectrum, spectrum:K)"
                    )
                }
            }
        })
    }

    /// Parses a comma-separated `--analysis` list (each name once).
    pub fn parse_list(s: &str) -> Result<Vec<Self>> {
        let mut out: Vec<Self> = Vec::new();
        for name in s.split(',').filter(|n| !n.trim().is_empty()) {
            let a = Self::parse(name)?;
            if out.iter().any(|b| b.key() == a.key() && a.key().is_some()) {
                bail!("--analysis names `{}` twice", name.trim());
            }
            out.push(a);
        }
        if out.iter().all(|a| a.key().is_none()) {
            bail!("--analysis names no analysis");
        }
        Ok(out)
    }

    /// The record member this analysis fills (`None` for the test-only ones).
    pub fn key(&self) -> Option<&'static str> {
        match self {
            Self::Info => Some("info"),
            Self::CurvatureSummary => Some("curvature_summary"),
            Self::Normalize => Some("normalize"),
            Self::Symmetry => Some("symmetry"),
            Self::Spectrum(_) => Some("spectrum"),
            Self::Debug(..) => None,
        }
    }

    /// Runs the analysis on a loaded mesh: the member's JSON text (one line), or the
    /// error naming the file.
    pub fn run(&self, name: &str, soup: &PolygonSoup) -> Result<Option<String>> {
        Ok(Some(match self {
            Self::Info => serde_json::to_string(&diagnose(soup))?,
            Self::CurvatureSummary => {
                let opts = PrincipalOptions {
                    boundary: BoundaryOperator::FaceAverage,
                };
                let sc = soup_curvatures_with(soup, &opts)
                    .map_err(|e| anyhow::anyhow!("{name}: {e}"))?;
                serde_json::to_string(&CurvatureSummary::new(name.to_owned(), &sc))?
            }
            Self::Normalize => {
                let choice = NormalizeChoice::default();
                let n = normalization(name, soup, &choice)?;
                serde_json::to_string(&NormalizeReport::new(name.to_owned(), None, &choice, &n))?
            }
            Self::Symmetry => {
                let s = symmetry_of(name, soup, SymmetryOptions::default().samples)?;
                serde_json::to_string(&SymmetryReport {
                    input: name.to_owned(),
                    symmetry: &s,
                })?
            }
            Self::Spectrum(k) => {
                let args = SpectrumArgs {
                    file: PathBuf::from(name),
                    k: *k,
                    laplacian: LaplacianArg::Cotan,
                    mass: MassArg::MixedVoronoi,
                    output: None,
                    split_non_manifold: false,
                    json: true,
                    read: ReadArgs::default(),
                };
                serde_json::to_string(&spectrum_of(&args, soup, name)?.json)?
            }
            Self::Debug(kind, text) => {
                if name.contains(text.as_str()) {
                    misbehave(*kind);
                }
                return Ok(None);
            }
        }))
    }
}

impl fmt::Display for Analysis {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Info => f.write_str("info"),
            Self::CurvatureSummary => f.write_str("curvature-summary"),
            Self::Normalize => f.write_str("normalize"),
            Self::Symmetry => f.write_str("symmetry"),
            Self::Spectrum(k) => write!(f, "spectrum:{k}"),
            Self::Debug(kind, text) => {
                let k = match kind {
                    DebugKind::Sleep => "sleep",
                    DebugKind::Slow => "slow",
                    DebugKind::Alloc => "alloc",
                    DebugKind::Panic => "panic",
                    DebugKind::Exit => "exit",
                };
                write!(f, "debug-{k}:{text}")
            }
        }
    }
}

/// The test-only misbehaviours of [`Analysis::Debug`].
fn misbehave(kind: DebugKind) {
    match kind {
        DebugKind::Sleep => loop {
            std::thread::sleep(std::time::Duration::from_secs(3600));
        },
        DebugKind::Slow => std::thread::sleep(std::time::Duration::from_millis(20)),
        DebugKind::Alloc => {
            // 64 MiB blocks, each touched so that it is really used, kept until the
            // allocator fails (under the worker's address-space limit) or 1 TiB is reached.
            let mut blocks: Vec<Vec<u8>> = Vec::new();
            for _ in 0..16384 {
                let mut b = vec![0u8; 64 << 20];
                b.iter_mut().step_by(4096).for_each(|x| *x = 1);
                blocks.push(b);
            }
            std::hint::black_box(&blocks);
        }
        DebugKind::Panic => panic!("debug-panic analysis"),
        DebugKind::Exit => std::process::exit(3),
    }
}
