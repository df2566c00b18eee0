//! The reports of the CLI's `egregium curve`, `surface` and `patches` and of the Python
//! package's `curve`, `surface` and `patches`, built once here so that both give the same
//! values under the same keys (with the `serde` feature, `Serialize` in field order: the
//! `--json` keys).
//!
//! Undefined values are `None` (JSON `null`): see each struct.

use egregium_core::PolygonSoup;
use egregium_core::diagnosis::diagnose;

use crate::catalog::{BuiltinSpec, curve_by_name, curve_spec, surface_by_name, surface_spec};
use crate::{Curve, Error, LocalGeometry, PatchNetwork, Regularity};

/// The resolved parameters of a built-in, in its spec's order (a JSON object of numbers).
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Parameters(pub Vec<(&'static str, f64)>);

#[cfg(feature = "serde")]
impl serde::Serialize for Parameters {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut m = s.serialize_map(Some(self.0.len()))?;
        for (k, v) in &self.0 {
            m.serialize_entry(k, v)?;
        }
        m.end()
    }
}

impl Parameters {
    /// The values of every parameter of `spec`: its defaults overridden by `given` (a
    /// later duplicate winning, as the catalogue resolves them).
    pub fn resolve(spec: &BuiltinSpec, given: &[(&str, f64)]) -> Self {
        Self(
            spec.params
                .iter()
                .map(|p| {
                    let v = given
                        .iter()
                        .rev()
                        .find(|(k, _)| *k == p.name)
                        .map_or(p.default, |(_, v)| *v);
                    (p.name, v)
                })
                .collect(),
        )
    }

    /// `a = 1, b = 0.2`, for messages.
    pub fn describe(&self) -> String {
        self.0
            .iter()
            .map(|(k, v)| format!("{k} = {v}"))
            .collect::<Vec<_>>()
            .join(", ")
    }
}

/// `helix (a = 1, b = 0.2)`: a built-in with its parameters, as messages name it.
pub fn label(spec: &BuiltinSpec, values: &Parameters) -> String {
    format!("{} ({})", spec.name, values.describe())
}

/// Checks that `x` lies in `[lo, hi]` (and is finite).
///
/// # Errors
/// [`Error::OutOfDomain`] naming `what` and `object`.
pub fn check_in(x: f64, what: &'static str, [lo, hi]: [f64; 2], object: &str) -> Result<(), Error> {
    if !(lo..=hi).contains(&x) {
        return Err(Error::OutOfDomain {
            what,
            value: x,
            lo,
            hi,
            object: object.to_owned(),
        });
    }
    Ok(())
}

/// A built-in curve by name with its resolved parameters and its label.
///
/// # Errors
/// As [`curve_by_name`].
pub fn named_curve(
    name: &str,
    given: &[(&str, f64)],
) -> Result<
    (
        Box<dyn Curve + Send + Sync>,
        &'static BuiltinSpec,
        Parameters,
    ),
    Error,
> {
    let c = curve_by_name(name, given)?;
    let spec = curve_spec(name).expect("curve_by_name found it");
    Ok((c, spec, Parameters::resolve(spec, given)))
}

/// A built-in surface by name with its resolved parameters.
///
/// # Errors
/// As [`surface_by_name`].
pub fn named_surface(
    name: &str,
    given: &[(&str, f64)],
) -> Result<
    (
        Box<dyn crate::Surface + Send + Sync>,
        &'static BuiltinSpec,
        Parameters,
    ),
    Error,
> {
    let s = surface_by_name(name, given)?;
    let spec = surface_spec(name).expect("surface_by_name found it");
    Ok((s, spec, Parameters::resolve(spec, given)))
}

/// What `curve --t T` reports. `normal`, `binormal` and `torsion` are `None` where the
/// curvature is 0 (to rounding: a line, an inflection); everything but `point` and
/// `arc_length` is `None` at a stationary point (`r′ = 0`).
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct CurvePoint {
    /// The built-in's name.
    pub curve: &'static str,
    /// Every parameter's value.
    pub parameters: Parameters,
    /// The parameter.
    pub t: f64,
    /// r(t).
    pub point: [f64; 3],
    /// The unit tangent T.
    pub tangent: Option<[f64; 3]>,
    /// The principal normal N.
    pub normal: Option<[f64; 3]>,
    /// The binormal B = T × N.
    pub binormal: Option<[f64; 3]>,
    /// κ (1/units).
    pub curvature: Option<f64>,
    /// τ (1/units).
    pub torsion: Option<f64>,
    /// The arc length from the start of the domain to `t` (units).
    pub arc_length: f64,
}

impl CurvePoint {
    /// The built-in curve `name` with the parameters `given` at `t`.
    ///
    /// # Errors
    /// An unknown name or parameter, a rejected value, `t` outside the domain.
    pub fn new(name: &str, given: &[(&str, f64)], t: f64) -> Result<Self, Error> {
        let (c, spec, parameters) = named_curve(name, given)?;
        let [t0, t1] = c.domain();
        check_in(t, "t", [t0, t1], &label(spec, &parameters))?;
        let f = c.frenet(t);
        Ok(Self {
            curve: spec.name,
            parameters,
            t,
            point: f.point,
            tangent: f.tangent,
            normal: f.normal,
            binormal: f.binormal,
            curvature: f.curvature,
            torsion: f.torsion,
            arc_length: c.arc_length(t0, t),
        })
    }
}

/// The columns of [`patch_samples`] (the CLI's CSV header).
pub const PATCH_SAMPLE_COLUMNS: [&str; 11] = [
    "patch", "u", "v", "x", "y", "z", "nx", "ny", "nz", "mean", "gaussian",
];

/// An `n × n` grid of samples per patch, each `[patch, u, v, x, y, z, nx, ny, nz, mean,
/// gaussian]` with the exact geometry ([`PatchNetwork::geometry`]), as `patches --samples N`
/// writes them: the patches in order, within each `u` and then `v` running over
/// `0, 1/(n−1), …, 1` (`1` exactly). Rows are computed as the iterator is drawn, so a
/// caller can stream them.
///
/// # Errors
/// [`Error::InvalidParameter`] when `n < 2` or `n² · patches` exceeds
/// [`MAX_GRID_VERTICES`](crate::tessellate::MAX_GRID_VERTICES).
pub fn patch_samples(
    net: &PatchNetwork,
    n: usize,
) -> Result<impl ExactSizeIterator<Item = [f64; 11]> + '_, Error> {
    let k = net.patches().len();
    let cap = crate::tessellate::MAX_GRID_VERTICES;
    let total = n.checked_mul(n).and_then(|m| m.checked_mul(k));
    if n < 2 || total.is_none_or(|t| t > cap) {
        return Err(Error::InvalidParameter {
            object: "patch samples".into(),
            name: "n".into(),
            value: n as f64,
            reason: format!("must be at least 2 with n² · patches ≤ {cap}"),
        });
    }
    let at = move |i: usize| {
        if i + 1 == n {
            1.0
        } else {
            i as f64 / (n - 1) as f64
        }
    };
    Ok((0..n * n * k).map(move |r| {
        let (p, i, j) = (r / (n * n), r / n % n, r % n);
        let (u, v) = (at(i), at(j));
        let g = net.geometry(p, u, v);
        let ([x, y, z], [a, b, c]) = (g.point, g.normal);
        [p as f64, u, v, x, y, z, a, b, c, g.mean, g.gaussian]
    }))
}

/// The columns of [`curve_samples`] (the CLI's CSV header).
pub const CURVE_SAMPLE_COLUMNS: [&str; 7] = ["t", "s", "x", "y", "z", "curvature", "torsion"];

/// `n` samples equally spaced in arc length, each `[t, s, x, y, z, curvature, torsion]`
/// (NaN where curvature or torsion is undefined), as `curve --samples N` writes them.
///
/// # Errors
/// As [`Curve::resample_by_arc_length`].
pub fn curve_samples(c: &(dyn Curve + Send + Sync), n: usize) -> Result<Vec<[f64; 7]>, Error> {
    Ok(c.resample_by_arc_length(n)?
        .iter()
        .map(|s| {
            let f = c.frenet(s.t);
            let [x, y, z] = s.point;
            [
                s.t,
                s.s,
                x,
                y,
                z,
                f.curvature.unwrap_or(f64::NAN),
                f.torsion.unwrap_or(f64::NAN),
            ]
        })
        .collect())
}

/// The JSON name of a regularity.
pub fn regularity_key(r: Regularity) -> &'static str {
    match r {
        Regularity::Regular => "regular",
        Regularity::ExactLimit => "exact_limit",
        Regularity::ApproachLimit => "approach_limit",
        _ => "singular",
    }
}

fn opt(x: f64) -> Option<f64> {
    x.is_finite().then_some(x)
}

fn opt3(a: [f64; 3]) -> Option<[f64; 3]> {
    a.iter().all(|x| x.is_finite()).then_some(a)
}

fn opt22(m: [[f64; 2]; 2]) -> Option<[[f64; 2]; 2]> {
    m.iter().flatten().all(|x| x.is_finite()).then_some(m)
}

/// What `surface --uv U,V` reports. Where the parametrisation is singular (`regularity`
/// is not `regular`: sphere poles, a collapsed edge) `shape_operator` is `None` (I is
/// singular) and the rest is the documented limit; at a point without a tangent plane
/// (`singular`: the cone apex) the curvatures, directions and second form are `None` too.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[allow(missing_docs)] // the fields are those of [`LocalGeometry`]
pub struct SurfacePoint {
    pub surface: String,
    pub parameters: Parameters,
    pub u: f64,
    pub v: f64,
    pub regularity: &'static str,
    pub point: [f64; 3],
    pub normal: Option<[f64; 3]>,
    pub first_fundamental_form: [[f64; 2]; 2],
    pub second_fundamental_form: Option<[[f64; 2]; 2]>,
    pub shape_operator: Option<[[f64; 2]; 2]>,
    pub k1: Option<f64>,
    pub k2: Option<f64>,
    pub d1: Option<[f64; 3]>,
    pub d2: Option<[f64; 3]>,
    pub mean: Option<f64>,
    pub gaussian: Option<f64>,
    pub area_element: f64,
}

impl SurfacePoint {
    /// The report of `g`, the geometry of `name` (with `parameters`) at (u, v).
    pub fn from_geometry(
        name: &str,
        parameters: Parameters,
        (u, v): (f64, f64),
        g: &LocalGeometry,
    ) -> Self {
        Self {
            surface: name.to_owned(),
            parameters,
            u,
            v,
            regularity: regularity_key(g.regularity),
            point: g.point,
            normal: opt3(g.normal),
            first_fundamental_form: g.first_form,
            second_fundamental_form: opt22(g.second_form),
            shape_operator: opt22(g.shape_operator),
            k1: opt(g.k1),
            k2: opt(g.k2),
            d1: opt3(g.d1),
            d2: opt3(g.d2),
            mean: opt(g.mean),
            gaussian: opt(g.gaussian),
            area_element: g.area_element,
        }
    }

    /// The built-in surface `name` with the parameters `given` at (u, v).
    ///
    /// # Errors
    /// An unknown name or parameter, a rejected value, (u, v) outside the domain.
    pub fn new(name: &str, given: &[(&str, f64)], u: f64, v: f64) -> Result<Self, Error> {
        let (s, spec, parameters) = named_surface(name, given)?;
        let d = s.domain();
        let l = label(spec, &parameters);
        check_in(u, "u", d.u, &l)?;
        check_in(v, "v", d.v, &l)?;
        Ok(Self::from_geometry(
            spec.name,
            parameters,
            (u, v),
            &s.geometry(u, v),
        ))
    }
}

/// The edge structure and continuity of a network, as `patches --json` reports it.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct ContinuityReport {
    /// Largest distance between the two sides of a shared edge.
    pub c0_max_gap: f64,
    /// Largest angle between the tangent planes across a shared edge, in degrees.
    pub g1_max_angle_deg: f64,
    /// Largest jump of the cross-boundary derivatives (0 where the patches join C¹).
    pub c1_max_jump: f64,
    /// Shared edge pairs.
    pub n_shared_edges: usize,
    /// Edges shared with nothing.
    pub n_open_edges: usize,
    /// Edges collapsed to a point.
    pub n_collapsed_edges: usize,
    /// Edges matching more than one other.
    pub n_ambiguous_edges: usize,
}

/// What `egregium patches` reports on a network and its tessellation.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[allow(missing_docs)] // the diagnosis' fields
pub struct PatchesReport {
    /// The file as given.
    pub file: String,
    pub basis: &'static str,
    pub steps: usize,
    pub n_patches: usize,
    pub n_vertices: usize,
    pub n_triangles: usize,
    pub is_watertight: bool,
    pub n_boundary_loops: usize,
    pub surface_area: f64,
    /// Signed: positive where the normals point outwards (of a closed surface).
    pub volume: f64,
    pub bbox_min: Option<[f64; 3]>,
    pub bbox_max: Option<[f64; 3]>,
    pub continuity: ContinuityReport,
}

impl PatchesReport {
    /// The report of `net` (read from `file`) and its tessellation `soup` at `steps`.
    pub fn new(file: String, net: &PatchNetwork, steps: usize, soup: &PolygonSoup) -> Self {
        let d = diagnose(soup);
        let c = net.continuity();
        Self {
            file,
            basis: net.basis().name(),
            steps,
            n_patches: net.patches().len(),
            n_vertices: d.n_vertices,
            n_triangles: d.n_triangles,
            is_watertight: d.is_watertight,
            n_boundary_loops: d.n_boundary_loops,
            surface_area: d.surface_area,
            volume: d.volume,
            bbox_min: d.bbox_min,
            bbox_max: d.bbox_max,
            continuity: ContinuityReport {
                c0_max_gap: c.c0_max_gap,
                g1_max_angle_deg: c.g1_max_angle_deg,
                c1_max_jump: c.c1_max_jump,
                n_shared_edges: c.shared.len(),
                n_open_edges: c.open.len(),
                n_collapsed_edges: c.collapsed.len(),
                n_ambiguous_edges: c.ambiguous.len(),
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reports_and_errors() {
        let p = CurvePoint::new("helix", &[("a", 1.0), ("b", 0.5)], 1.0).unwrap();
        assert!((p.curvature.unwrap() - 0.8).abs() < 1e-12);
        assert_eq!(p.parameters.describe(), "a = 1, b = 0.5");
        let e = SurfacePoint::new("torus", &[], 9.0, 1.0).unwrap_err();
        assert_eq!(
            e.to_string(),
            "u = 9 is outside the domain [0, 6.283185307179586] of torus (R = 1, r = 0.4)"
        );
        let line = CurvePoint::new("line", &[], 0.5).unwrap();
        assert!(line.normal.is_none() && line.torsion.is_none());
        let c = crate::catalog::curve_by_name("circle", &[]).unwrap();
        assert_eq!(curve_samples(c.as_ref(), 4).unwrap().len(), 4);
    }
}
