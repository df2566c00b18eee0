//! The parametric inputs every command that takes them reads the same way (`curve`,
//! `surface`, `patches`, `render`): `--param K=V`, the built-in catalogues' help text,
//! `--basis`, and `.bpt` patch files read into a [`PatchNetwork`].

use std::fmt::Write as _;
use std::path::Path;

use anyhow::Result;
use clap::ValueEnum;
use egregium_parametric::catalog::{BuiltinSpec, CURVES, SURFACES};
use egregium_parametric::{CubicBasis, NetworkOptions, PatchNetwork, read_bpt_file};

/// One `--param K=V`: the name and the value as given.
pub type Param = (String, f64);

/// Parses `K=V` (`V` a number; the object's constructor says which values it accepts).
pub fn parse_param(s: &str) -> Result<Param, String> {
    let (k, v) = s
        .split_once('=')
        .ok_or_else(|| format!("expected NAME=VALUE, e.g. r=0.5, got {s:?}"))?;
    let (k, v) = (k.trim(), v.trim());
    if k.is_empty() {
        return Err(format!("expected NAME=VALUE, e.g. r=0.5, got {s:?}"));
    }
    let x = v
        .parse::<f64>()
        .map_err(|_| format!("{k}={v}: {v:?} is not a number"))?;
    Ok((k.to_owned(), x))
}

/// The parameters as the catalogue takes them.
pub fn as_pairs(params: &[Param]) -> Vec<(&str, f64)> {
    params.iter().map(|(k, v)| (k.as_str(), *v)).collect()
}

/// The values of every parameter of `spec` (its defaults overridden by `given`, a later
/// duplicate winning, as the catalogue resolves them), in the spec's order.
pub fn resolved(spec: &BuiltinSpec, given: &[Param]) -> Vec<(&'static str, f64)> {
    egregium_parametric::report::Parameters::resolve(spec, &as_pairs(given)).0
}

/// `a = 1, b = 0.2`: resolved parameters for messages.
pub fn describe(values: &[(&str, f64)]) -> String {
    values
        .iter()
        .map(|(k, v)| format!("{k} = {v}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The `--help` list of a catalogue: each name, its parametrisation and its parameters with
/// their defaults (from the library's specs, so it cannot go stale).
fn catalogue_help(what: &str, list: &[BuiltinSpec]) -> String {
    let mut s = format!("Built-in {what}s (NAME, --param K=V with the defaults):\n");
    for spec in list {
        let _ = writeln!(s, "  {:<10} {}", spec.name, spec.doc);
        for p in spec.params {
            let _ = writeln!(s, "  {:<10}   {} = {} ({})", "", p.name, p.default, p.doc);
        }
    }
    s
}

/// `egregium curve --help`'s list of curves.
pub fn curve_help() -> String {
    catalogue_help("curve", CURVES)
}

/// `egregium surface --help`'s list of surfaces.
pub fn surface_help() -> String {
    catalogue_help("surface", SURFACES)
}

/// How the 4×4 nets of a `.bpt` file are read.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, ValueEnum)]
pub enum BasisArg {
    /// Bézier patches of any degree (the teapot's basis).
    #[default]
    Bezier,
    /// Uniform bicubic B-spline patches (Smith eq. 4.7; bicubic nets only).
    Bspline,
}

impl From<BasisArg> for CubicBasis {
    fn from(b: BasisArg) -> Self {
        match b {
            BasisArg::Bezier => CubicBasis::Bezier,
            BasisArg::Bspline => CubicBasis::BSpline,
        }
    }
}

/// Whether `path` names a `.bpt` patch file (by its extension, any case).
pub fn is_bpt(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("bpt"))
}

/// Reads a `.bpt` file into a network in `basis`; errors name the file and the line.
pub fn read_network(path: &Path, basis: BasisArg) -> Result<PatchNetwork> {
    let name = path.display().to_string();
    let patches = read_bpt_file(path).map_err(|e| match e {
        // The I/O error already names the path.
        egregium_parametric::Error::Io { .. } => anyhow::anyhow!("{e}"),
        _ => anyhow::anyhow!("{name}: {e}"),
    })?;
    let opts = NetworkOptions {
        basis: basis.into(),
        ..NetworkOptions::default()
    };
    PatchNetwork::new(patches, opts).map_err(|e| anyhow::anyhow!("{name}: {e}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn params_parse_and_resolve() {
        assert_eq!(parse_param("R=2"), Ok(("R".into(), 2.0)));
        assert_eq!(parse_param(" r = -0.5 "), Ok(("r".into(), -0.5)));
        assert!(parse_param("r").is_err());
        assert!(parse_param("=1").is_err());
        assert!(parse_param("r=x").unwrap_err().contains("not a number"));
        let torus = egregium_parametric::catalog::surface_spec("torus").unwrap();
        let given = [("r".to_owned(), 0.3), ("r".to_owned(), 0.25)];
        assert_eq!(resolved(torus, &given), vec![("R", 1.0), ("r", 0.25)]);
        assert_eq!(describe(&resolved(torus, &[])), "R = 1, r = 0.4");
        assert!(surface_help().contains("  torus "));
        assert!(curve_help().contains("b = 0.2 (rise per radian)"));
    }
}
