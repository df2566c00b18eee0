//! Tessellation: welded seams and poles (sphere and torus watertight and manifold), the
//! exact attributes, and the convergence of egregium-geom's discrete curvature estimators
//! against them, with the observed orders recorded.

use std::f64::consts::PI;

use egregium_core::diagnose;
use egregium_parametric::{
    Cone, Ellipsoid, Error, MAX_GRID_VERTICES, Regularity, Surface, Tessellation, Torus, tessellate,
};

use crate::curves::observed_order;

/// The sphere and the torus come out watertight, manifold, consistently (outward) wound,
/// with the Euler characteristics 2 and 0 and no degenerate face; the counts follow from the
/// welding (poles of valence nv).
#[test]
fn closed_surfaces_come_out_watertight_and_manifold() {
    let (nu, nv) = (12, 20);
    let s = tessellate(&Ellipsoid::sphere(1.0).unwrap(), nu, nv).unwrap();
    let t = tessellate(&Torus::new(2.0, 0.5).unwrap(), nu, nv).unwrap();
    for (x, chi, nvert, ntri) in [
        (&s, 2, (nu - 1) * nv + 2, 2 * nu * nv - 2 * nv),
        (&t, 0, nu * nv, 2 * nu * nv),
    ] {
        let d = diagnose(&x.soup);
        assert!(
            d.is_watertight && d.is_edge_manifold && d.is_vertex_manifold,
            "{d:?}"
        );
        assert!(d.is_winding_consistent);
        assert_eq!(
            (
                d.euler_characteristic,
                d.n_faces_zero_area,
                d.n_duplicate_vertex_positions
            ),
            (chi, 0, 0)
        );
        assert_eq!((x.soup.n_vertices(), x.soup.n_faces()), (nvert, ntri));
        // Outward: the signed volume is positive.
        assert!(d.volume > 0.0, "{}", d.volume);
    }
    // The poles are exact limits, listed as such; nothing is NaN.
    assert_eq!(
        s.irregular,
        vec![
            (0, Regularity::ExactLimit),
            ((nu - 1) as u32 * nv as u32 + 1, Regularity::ExactLimit)
        ]
    );
    // r = 1: every curvature is 1, at the poles too.
    for name in ["k1", "k2", "mean", "gaussian"] {
        assert!(
            s.scalar(name)
                .unwrap()
                .iter()
                .all(|&k| (k - 1.0).abs() < 1e-12),
            "{name}"
        );
    }
    assert!(s.scalar("k3").is_none());
}

/// The attributes are the surface's own geometry at each vertex's parameters, and the
/// cone's apex is one singular vertex (NaN curvatures, a unit normal) with no degenerate
/// triangle around it.
#[test]
fn attributes_are_the_exact_geometry() {
    let t = Torus::new(1.0, 0.3).unwrap();
    let x = tessellate(&t, 8, 6).unwrap();
    for (i, &[u, v]) in x.params.iter().enumerate() {
        let g = t.geometry(u, v);
        assert_eq!(x.soup.positions[i], g.point);
        assert_eq!(x.normals()[i], g.normal);
        assert_eq!(x.scalar("gaussian").unwrap()[i], g.gaussian);
        assert_eq!(x.scalar("k1").unwrap()[i], g.k1);
    }
    let c = tessellate(&Cone::new(1.0, 1.0).unwrap(), 16, 4).unwrap();
    assert_eq!(c.irregular, vec![(0, Regularity::Singular)]);
    assert!(
        c.scalar("mean").unwrap()[0].is_nan()
            && c.scalar("mean").unwrap()[1..].iter().all(|k| k.is_finite())
    );
    let d = diagnose(&c.soup);
    assert_eq!(
        (
            d.n_faces_zero_area,
            d.n_faces_repeated_index,
            d.n_boundary_loops
        ),
        (0, 0, 1)
    );
    assert_eq!(c.soup.n_faces(), 2 * 16 * 4 - 16);
}

/// Grid counts out of range are errors, not allocations.
#[test]
fn bad_grid_counts_are_errors() {
    let t = Torus::new(1.0, 0.3).unwrap();
    assert!(matches!(
        tessellate(&t, 2, 8),
        Err(Error::InvalidCount { .. })
    ));
    assert!(matches!(
        tessellate(&t, 8, 0),
        Err(Error::InvalidCount { .. })
    ));
    assert!(tessellate(&t, usize::MAX, usize::MAX).is_err());
    assert!(tessellate(&t, MAX_GRID_VERTICES, 1).is_err());
}

/// Max |estimate − exact| over the vertices whose polar angle is in `band` (all of them for
/// `None`).
fn max_error(t: &Tessellation, est: &[f64], exact: &str, band: Option<(f64, f64)>) -> f64 {
    let exact = t.scalar(exact).unwrap();
    (0..est.len())
        .filter(|&i| band.is_none_or(|(lo, hi)| (lo..=hi).contains(&t.params[i][0])))
        .map(|i| (est[i] - exact[i]).abs())
        .fold(0.0, f64::max)
}

/// The discrete estimators of egregium-geom (cotangent mean curvature, angle-defect Gaussian
/// curvature, Rusinkiewicz principal curvatures) against the exact values on nu × 2nu grids,
/// nu = 64, 128, 256: the observed order of the max error (least-squares slope in h).
///
/// | surface | mean (cotan) | Gaussian (angle defect) | k1 / k2 (Rusinkiewicz) |
/// |---|---|---|---|
/// | sphere r = 1 | 1.95 | 1.99 | exact (≤ 1e-12, rounding) |
/// | torus R = 1, r = 0.4 | 2.00 | 2.00 | 2.00 / 2.00 |
/// | ellipsoid 1.5, 1, 0.75 | 0.01 (no convergence: the poles) | 0.02 (the poles) | 1.89 / 1.66 |
/// | ellipsoid, polar angle in [0.2, π − 0.2] | 0.93 | 1.05 | |
///
/// On the ellipsoid the pole vertices (valence 2nu, with a fan of slivers) keep an O(1)
/// error in H (0.067) and K (0.031) at every resolution, and away from them the UV grid's
/// anisotropic triangles give first order: the mean curvature and angle-defect estimators
/// converge at second order only on the symmetric grids of the sphere and torus.
#[test]
fn discrete_estimators_converge_at_the_recorded_orders() {
    let sphere = Ellipsoid::sphere(1.0).unwrap();
    let torus = Torus::new(1.0, 0.4).unwrap();
    let ell = Ellipsoid::new(1.5, 1.0, 0.75).unwrap();
    let band = Some((0.2, PI - 0.2));
    let surfaces: [(&str, &dyn Surface); 3] =
        [("sphere", &sphere), ("torus", &torus), ("ellipsoid", &ell)];
    let ns = [64usize, 128, 256];
    let h: Vec<f64> = ns.iter().map(|&n| 1.0 / n as f64).collect();
    for (name, s) in surfaces {
        // err[k]: mean, gaussian, k1, k2, mean in band, gaussian in band.
        let mut err = vec![vec![]; 6];
        for &n in &ns {
            let t = tessellate(s, n, 2 * n).unwrap();
            let c = egregium_geom::soup_curvatures(&t.soup).unwrap();
            err[0].push(max_error(&t, &c.curvatures.mean, "mean", None));
            err[1].push(max_error(&t, &c.curvatures.gaussian, "gaussian", None));
            err[2].push(max_error(&t, &c.principal.k1, "k1", None));
            err[3].push(max_error(&t, &c.principal.k2, "k2", None));
            err[4].push(max_error(&t, &c.curvatures.mean, "mean", band));
            err[5].push(max_error(&t, &c.curvatures.gaussian, "gaussian", band));
        }
        let o: Vec<f64> = err.iter().map(|e| observed_order(&h, e)).collect();
        eprintln!(
            "{name}: orders {o:.2?}, errors at nu = 256 {:?}",
            err.iter().map(|e| e[2]).collect::<Vec<_>>()
        );
        let near = |got: f64, want: f64, what: &str| {
            assert!(
                (got - want).abs() <= 0.1,
                "{name} {what}: order {got:.3}, recorded {want} ({err:?})"
            );
        };
        match name {
            "sphere" => {
                near(o[0], 1.95, "mean");
                near(o[1], 1.99, "gaussian");
                assert!(err[2].iter().chain(&err[3]).all(|&e| e < 1e-12), "{err:?}");
            }
            "torus" => {
                for (k, what) in [(0, "mean"), (1, "gaussian"), (2, "k1"), (3, "k2")] {
                    near(o[k], 2.0, what);
                }
            }
            _ => {
                near(o[0], 0.01, "mean");
                near(o[1], 0.02, "gaussian");
                near(o[2], 1.89, "k1");
                near(o[3], 1.66, "k2");
                near(o[4], 0.93, "mean in band");
                near(o[5], 1.05, "gaussian in band");
                assert!(
                    err[0][2] > 0.05 && err[1][2] > 0.02,
                    "the poles' errors: {err:?}"
                );
            }
        }
    }
}
