//! Analytic values: spheres of several radii at several resolutions (error falling with the
//! expected rate), invariance under rotation and uniform scaling.

use egregium_core::PolygonSoup;
use egregium_geom::{TriangleMesh, curvatures};
use egregium_testkit::icosphere;

use crate::data_mesh;

/// Max |H − 1/r| · r and max |K − 1/r²| · r² over the vertices of an icosphere, and its mean
/// edge length / r.
fn sphere_errors(level: u32, r: f64) -> (f64, f64, f64) {
    let m = TriangleMesh::from_soup(&icosphere(level, r)).unwrap();
    let g = m.geometry().unwrap();
    let c = curvatures(&g);
    assert!(c.undefined.is_empty());
    let eh = c
        .mean
        .iter()
        .map(|h| (h * r - 1.0).abs())
        .fold(0.0, f64::max);
    let ek = c
        .gaussian
        .iter()
        .map(|k| (k * r * r - 1.0).abs())
        .fold(0.0, f64::max);
    let h = g.edge_lengths().iter().sum::<f64>() / g.edge_lengths().len() as f64 / r;
    (eh, ek, h)
}

#[test]
fn sphere_curvatures_converge() {
    for r in [0.5, 1.0, 7.0] {
        let e: Vec<_> = (1..=5).map(|l| sphere_errors(l, r)).collect();
        // The finest mesh is close: H and K within 1 % of 1/r, 1/r².
        let (eh, ek, _) = e[4];
        assert!(eh < 1e-2 && ek < 1e-2, "r = {r}: {eh} {ek}");
        // Level 1 is special for H: its error is at rounding level (observed 1.6e-15), so
        // the rate is measured from level 2 on, where the errors must fall at every
        // refinement (observed: by a factor ≈ 4 per halving of h, for H and K).
        for w in e[1..].windows(2) {
            assert!(w[1].0 < w[0].0 && w[1].1 < w[0].1, "errors fall: {e:?}");
        }
        assert!(e[1].1 < e[0].1, "K error falls from level 1: {e:?}");
        // Least-squares slope of log(error) against log(h) over levels 2..5: the
        // cotangent/Voronoi estimators are second order on these nearly regular meshes
        // (slope ≈ 2); require > 1.8 so that a first-order bug (slope 1) fails.
        let slope = |sel: &dyn Fn(&(f64, f64, f64)) -> f64| {
            let pts: Vec<(f64, f64)> = e[1..].iter().map(|x| (x.2.ln(), sel(x).ln())).collect();
            let n = pts.len() as f64;
            let (sx, sy) = pts.iter().fold((0.0, 0.0), |a, p| (a.0 + p.0, a.1 + p.1));
            let (mx, my) = (sx / n, sy / n);
            let num: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
            let den: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
            num / den
        };
        let (sh, sk) = (slope(&|x| x.0), slope(&|x| x.1));
        assert!(
            sh > 1.8 && sk > 1.8,
            "r = {r}: slopes H {sh}, K {sk}; {e:?}"
        );
    }
}

/// A rotation matrix (unit quaternion, not axis-aligned) applied to every position and a
/// uniform scale.
pub fn transform(soup: &PolygonSoup, s: f64) -> PolygonSoup {
    let r = egregium_testkit::rotation_from_quaternion([0.8, 0.2, -0.5, 0.26]);
    let mut t = soup.clone();
    for p in t.positions.iter_mut() {
        let q = *p;
        for (k, row) in r.iter().enumerate() {
            p[k] = s * (row[0] * q[0] + row[1] * q[1] + row[2] * q[2]);
        }
    }
    t
}

#[test]
fn invariant_under_rotation_and_scaling() {
    let soup = crate::read(&egregium_testkit::data("spot.obj"));
    let base = data_mesh("spot.obj");
    let g0 = base.geometry().unwrap();
    let c0 = curvatures(&g0);
    let a0 = g0.surface_area();
    for s in [1e-8, 1.0, 1e8] {
        let m = TriangleMesh::from_soup(&transform(&soup, s)).unwrap();
        let g = m.geometry().unwrap();
        let c = curvatures(&g);
        assert!(c.undefined.is_empty());
        // Rotating the positions perturbs them by ~ε of the mesh size; the curvatures are
        // differences of nearby positions divided by small areas, so the perturbation is
        // amplified by (mesh size / smallest edge) ≈ 600 on spot and again by ill-conditioned
        // cotangents of small angles. 1e-9 of the largest |value| is ~1e5 ulps of headroom
        // and still catches any real scaling error (powers of s are 1e±8 off).
        let cmp = |a: &[f64], b: &[f64], p: i32, what: &str| {
            let scale = a.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            for (x, y) in a.iter().zip(b) {
                let y = y * s.powi(p);
                assert!((x - y).abs() <= 1e-9 * scale, "{what} s={s}: {x} vs {y}");
            }
        };
        cmp(&c0.mean, &c.mean, 1, "H");
        cmp(&c0.gaussian, &c.gaussian, 2, "K");
        cmp(&c0.angle_defect, &c.angle_defect, 0, "defect");
        cmp(&c0.area, &c.area, -2, "area");
        assert!((g.surface_area() / (s * s) - a0).abs() <= 1e-12 * a0);
    }
}

#[test]
fn outward_icosphere_has_positive_mean_curvature_and_outward_normals() {
    let m = TriangleMesh::from_soup(&icosphere(2, 3.0)).unwrap();
    let g = m.geometry().unwrap();
    let n = g.vertex_normals(egregium_geom::NormalWeighting::Area);
    for (nv, p) in n.normals.iter().zip(g.positions()) {
        let d = (nv[0] * p[0] + nv[1] * p[1] + nv[2] * p[2]) / 3.0;
        assert!(d > 0.99, "normal not outward: {d}");
    }
    let c = curvatures(&g);
    assert!(c.mean.iter().all(|&h| h > 0.0));
    // Flipping the winding flips the normals and the sign of H, not K.
    let mut s = icosphere(2, 3.0);
    for w in s.offsets.windows(2) {
        s.indices[w[0] as usize..w[1] as usize].reverse();
    }
    let mf = TriangleMesh::from_soup(&s).unwrap();
    let cf = curvatures(&mf.geometry().unwrap());
    for (a, b) in c.mean.iter().zip(&cf.mean) {
        assert!((a + b).abs() < 1e-12);
    }
    for (a, b) in c.gaussian.iter().zip(&cf.gaussian) {
        assert!((a - b).abs() < 1e-12);
    }
}
