//! The built-in curves and surfaces by name with named parameters, so that a command line
//! (`egregium curve NAME --param K=V …`, `egregium surface NAME …`) is a thin layer: every
//! name and parameter is listed with its default, an unknown name or parameter is an error
//! that lists the valid ones, and the values are checked by the constructors.

use crate::curve::Curve;
use crate::curves::{Ellipse, Helix, Line};
use crate::error::Error;
use crate::surface::Surface;
use crate::surfaces::{Catenoid, Cone, Cylinder, Ellipsoid, Enneper, Helicoid, Plane, Torus};

/// A named parameter of a built-in, with its default value.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParamSpec {
    /// The name (`r`, `R`, `a`, …; case-sensitive).
    pub name: &'static str,
    /// The value used when the parameter is not given.
    pub default: f64,
    /// What it is.
    pub doc: &'static str,
}

/// A built-in curve or surface: its name, parameters and a one-line description.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BuiltinSpec {
    /// The name (lower case).
    pub name: &'static str,
    /// Its parameters, in the order the constructor takes them.
    pub params: &'static [ParamSpec],
    /// The parametrisation in one line.
    pub doc: &'static str,
}

const fn p(name: &'static str, default: f64, doc: &'static str) -> ParamSpec {
    ParamSpec { name, default, doc }
}

/// The built-in curves.
pub const CURVES: &[BuiltinSpec] = &[
    BuiltinSpec {
        name: "line",
        params: &[
            p("a", 1.0, "x velocity"),
            p("b", 0.0, "y velocity"),
            p("c", 0.0, "z velocity"),
        ],
        doc: "r(t) = (a t, b t, c t), t in [0, 1]",
    },
    BuiltinSpec {
        name: "circle",
        params: &[p("r", 1.0, "radius")],
        doc: "r(t) = (r cos t, r sin t, 0), t in [0, 2pi], closed",
    },
    BuiltinSpec {
        name: "ellipse",
        params: &[
            p("a", 2.0, "semi-axis along x"),
            p("b", 1.0, "semi-axis along y"),
        ],
        doc: "r(t) = (a cos t, b sin t, 0), t in [0, 2pi], closed",
    },
    BuiltinSpec {
        name: "helix",
        params: &[p("a", 1.0, "radius"), p("b", 0.2, "rise per radian")],
        doc: "r(t) = (a cos t, a sin t, b t), t in [0, 4pi]",
    },
];

/// The built-in surfaces.
pub const SURFACES: &[BuiltinSpec] = &[
    BuiltinSpec {
        name: "plane",
        params: &[p("a", 1.0, "half-width")],
        doc: "S(u,v) = (u, v, 0), (u,v) in [-a, a]^2",
    },
    BuiltinSpec {
        name: "sphere",
        params: &[p("r", 1.0, "radius")],
        doc: "S(u,v) = r (sin u cos v, sin u sin v, cos u), u in [0, pi], v in [0, 2pi]",
    },
    BuiltinSpec {
        name: "ellipsoid",
        params: &[
            p("a", 1.5, "semi-axis x"),
            p("b", 1.0, "semi-axis y"),
            p("c", 0.75, "semi-axis z"),
        ],
        doc: "S(u,v) = (a sin u cos v, b sin u sin v, c cos u), u in [0, pi], v in [0, 2pi]",
    },
    BuiltinSpec {
        name: "torus",
        params: &[
            p("R", 1.0, "major radius"),
            p("r", 0.4, "minor radius (< R)"),
        ],
        doc: "S(u,v) = ((R + r cos v) cos u, (R + r cos v) sin u, r sin v), u, v in [0, 2pi]",
    },
    BuiltinSpec {
        name: "cylinder",
        params: &[p("r", 1.0, "radius"), p("h", 2.0, "height")],
        doc: "S(u,v) = (r cos u, r sin u, v), u in [0, 2pi], v in [0, h]",
    },
    BuiltinSpec {
        name: "cone",
        params: &[p("r", 1.0, "base radius"), p("h", 1.0, "height")],
        doc: "S(u,v) = (r v cos u, r v sin u, h v), u in [0, 2pi], v in [0, 1], apex at v = 0",
    },
    BuiltinSpec {
        name: "helicoid",
        params: &[p("c", 0.3, "rise per radian"), p("r", 1.0, "half-width")],
        doc: "S(u,v) = (u cos v, u sin v, c v), u in [-r, r], v in [-pi, pi]",
    },
    BuiltinSpec {
        name: "catenoid",
        params: &[p("c", 1.0, "waist radius"), p("h", 2.0, "height")],
        doc: "S(u,v) = (c cosh(v/c) cos u, c cosh(v/c) sin u, v), u in [0, 2pi], v in [-h/2, h/2]",
    },
    BuiltinSpec {
        name: "enneper",
        params: &[p("r", 1.2, "half-width of the (u,v) square")],
        doc: "S(u,v) = (u - u^3/3 + u v^2, v - v^3/3 + v u^2, u^2 - v^2), (u,v) in [-r, r]^2",
    },
];

/// The comma-separated names of a list.
fn names(list: &[BuiltinSpec]) -> String {
    list.iter().map(|s| s.name).collect::<Vec<_>>().join(", ")
}

/// The spec of `name` in `list` and the parameter values: the defaults overridden by
/// `given` (a later duplicate overrides an earlier one).
fn resolve(
    kind: &'static str,
    list: &'static [BuiltinSpec],
    name: &str,
    given: &[(&str, f64)],
) -> Result<(&'static BuiltinSpec, Vec<f64>), Error> {
    let spec = list
        .iter()
        .find(|s| s.name == name)
        .ok_or_else(|| Error::UnknownName {
            kind,
            name: name.to_string(),
            valid: names(list),
        })?;
    let mut values: Vec<f64> = spec.params.iter().map(|p| p.default).collect();
    for (k, v) in given {
        let i = spec
            .params
            .iter()
            .position(|p| p.name == *k)
            .ok_or_else(|| Error::UnknownParameter {
                object: spec.name.to_string(),
                name: (*k).to_string(),
                valid: if spec.params.is_empty() {
                    "none".to_string()
                } else {
                    spec.params
                        .iter()
                        .map(|p| p.name)
                        .collect::<Vec<_>>()
                        .join(", ")
                },
            })?;
        values[i] = *v;
    }
    Ok((spec, values))
}

/// The spec of a built-in curve by name, or `None`.
pub fn curve_spec(name: &str) -> Option<&'static BuiltinSpec> {
    CURVES.iter().find(|s| s.name == name)
}

/// The spec of a built-in surface by name, or `None`.
pub fn surface_spec(name: &str) -> Option<&'static BuiltinSpec> {
    SURFACES.iter().find(|s| s.name == name)
}

/// The built-in curve `name` ([`CURVES`]) with the parameters `given` (others at their
/// defaults).
///
/// # Errors
/// [`Error::UnknownName`] / [`Error::UnknownParameter`] listing the valid ones;
/// [`Error::InvalidParameter`] from the constructor for a value it rejects.
pub fn curve_by_name(
    name: &str,
    given: &[(&str, f64)],
) -> Result<Box<dyn Curve + Send + Sync>, Error> {
    let (spec, v) = resolve("curve", CURVES, name, given)?;
    Ok(match spec.name {
        "line" => Box::new(Line::new([0.0; 3], [v[0], v[1], v[2]])?),
        "circle" => Box::new(Ellipse::circle(v[0])?),
        "ellipse" => Box::new(Ellipse::new(v[0], v[1])?),
        _ => Box::new(Helix::new(v[0], v[1])?),
    })
}

/// The built-in surface `name` ([`SURFACES`]) with the parameters `given` (others at their
/// defaults).
///
/// # Errors
/// As [`curve_by_name`].
pub fn surface_by_name(
    name: &str,
    given: &[(&str, f64)],
) -> Result<Box<dyn Surface + Send + Sync>, Error> {
    let (spec, v) = resolve("surface", SURFACES, name, given)?;
    Ok(match spec.name {
        "plane" => Box::new(Plane::new(v[0])?),
        "sphere" => Box::new(Ellipsoid::sphere(v[0])?),
        "ellipsoid" => Box::new(Ellipsoid::new(v[0], v[1], v[2])?),
        "torus" => Box::new(Torus::new(v[0], v[1])?),
        "cylinder" => Box::new(Cylinder::new(v[0], v[1])?),
        "cone" => Box::new(Cone::new(v[0], v[1])?),
        "helicoid" => Box::new(Helicoid::new(v[0], v[1])?),
        "catenoid" => Box::new(Catenoid::new(v[0], v[1])?),
        _ => Box::new(Enneper::new(v[0])?),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every listed name builds with its defaults, and the errors list the valid names.
    #[test]
    fn every_builtin_builds_and_errors_list_the_valid_ones() {
        for s in SURFACES {
            let surf = surface_by_name(s.name, &[]).unwrap();
            let d = surf.domain();
            let g = surf.geometry(0.37 * d.u[0] + 0.63 * d.u[1], 0.41 * d.v[0] + 0.59 * d.v[1]);
            assert!(g.mean.is_finite() && g.gaussian.is_finite(), "{}", s.name);
        }
        for s in CURVES {
            let c = curve_by_name(s.name, &[]).unwrap();
            assert!(c.length() > 0.0);
        }
        let e = surface_by_name("torus", &[("q", 1.0)])
            .err()
            .unwrap()
            .to_string();
        assert_eq!(e, "torus has no parameter `q`; valid parameters: R, r");
        let e = surface_by_name("tours", &[]).err().unwrap().to_string();
        assert!(
            e.starts_with("unknown surface `tours`; valid names: plane, sphere"),
            "{e}"
        );
        let e = surface_by_name("torus", &[("R", 0.3)])
            .err()
            .unwrap()
            .to_string();
        assert_eq!(
            e,
            "torus: parameter `R` = 0.3 is invalid: must exceed r = 0.4"
        );
        assert!(curve_by_name("helix", &[("a", -1.0)]).is_err());
        assert!(curve_by_name("spiral", &[]).is_err());
    }
}
