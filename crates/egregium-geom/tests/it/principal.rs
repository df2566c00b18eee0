//! Principal curvatures and directions: spheres and tori against the analytic values with
//! the error's convergence slope, directions on the torus, invariance under rotation and
//! scaling, small and bad meshes, and the agreement with libigl's quadric fit.

use egregium_core::vec3::{cross, dot, norm};
use egregium_core::{PolygonSoup, VertexId};
use egregium_geom::principal::length_scale;
use egregium_geom::{
    ClassifyOptions, PointClass, PrincipalCurvatures, TriangleMesh, Undefined, point_classes,
    principal_curvatures, soup_curvatures,
};
use egregium_testkit::{icosphere, torus_with_radii};

use crate::analytic::transform;
use crate::{data_mesh, shared_mesh};

/// Least-squares slope of `ln y` against `ln x`.
fn log_slope(pts: &[(f64, f64)]) -> f64 {
    let l: Vec<(f64, f64)> = pts.iter().map(|p| (p.0.ln(), p.1.ln())).collect();
    let n = l.len() as f64;
    let (mx, my) = l
        .iter()
        .fold((0.0, 0.0), |a, p| (a.0 + p.0 / n, a.1 + p.1 / n));
    let num: f64 = l.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let den: f64 = l.iter().map(|p| (p.0 - mx).powi(2)).sum();
    num / den
}

/// The principal curvatures of a soup's mesh (mesh vertices = soup vertices here).
fn principal_of(soup: &PolygonSoup) -> (TriangleMesh, PrincipalCurvatures) {
    let m = TriangleMesh::from_soup(soup).unwrap();
    let pc = principal_curvatures(&m.geometry().unwrap());
    (m, pc)
}

/// Mean edge length of a mesh.
fn mean_edge(m: &TriangleMesh) -> f64 {
    let g = m.geometry().unwrap();
    g.edge_lengths().iter().sum::<f64>() / g.edge_lengths().len() as f64
}

/// Max relative error of k1 and k2 on an icosphere, and its mean edge length / r.
fn sphere_error(level: u32, r: f64) -> (f64, f64) {
    let (m, pc) = principal_of(&icosphere(level, r));
    assert!(pc.undefined.is_empty());
    let e = pc
        .k1
        .iter()
        .chain(&pc.k2)
        .map(|k| (k * r - 1.0).abs())
        .fold(0.0, f64::max);
    (mean_edge(&m) / r, e)
}

#[test]
fn spheres_are_exact_at_every_resolution() {
    // Max's normals are exact for vertices on a sphere and the per-face fit of exact normals
    // is exact (Δn = e / r along every edge), so k1 = k2 = 1/r to rounding at every level:
    // nothing is left to converge (with area-weighted normals the error was a constant
    // 6.7 %). 1e-12 relative: a few hundred ulps of the per-face solve and the averaging.
    for r in [0.5, 1.0, 7.0] {
        for level in 1..=5 {
            let (_, e) = sphere_error(level, r);
            assert!(e < 1e-12, "r = {r}, level {level}: {e}");
        }
    }
    // Irregular too: vertices moved along the sphere by up to a third of an edge.
    let mut s = icosphere(3, 2.0);
    let mut rng = crate::Rng(7);
    for p in s.positions.iter_mut() {
        let q = [
            p[0] + 0.05 * rng.next_f64(),
            p[1] + 0.05 * rng.next_f64(),
            p[2] + 0.05 * rng.next_f64(),
        ];
        let l = dot(q, q).sqrt();
        *p = [2.0 * q[0] / l, 2.0 * q[1] / l, 2.0 * q[2] / l];
    }
    let (_, pc) = principal_of(&s);
    for k in pc.k1.iter().chain(&pc.k2) {
        assert!((k * 2.0 - 1.0).abs() < 1e-12, "{k}");
    }
}

/// Max |k − k_true| · small over the torus and max |sin| of the angle between d1 and the
/// meridian, with the mean edge length / small.
fn torus_error(m: u32, big: f64, small: f64) -> (f64, f64, f64) {
    // Quads about square: as many around the axis as the ratio of the radii asks.
    let n = ((big / small) * m as f64).round() as u32;
    let soup = torus_with_radii(n, m, big, small);
    let (mesh, pc) = principal_of(&soup);
    assert!(pc.undefined.is_empty());
    let (mut ek, mut ed) = (0.0f64, 0.0f64);
    for j in 0..m {
        for i in 0..n {
            let vtx = (j * n + i) as usize;
            let u = i as f64 / n as f64 * std::f64::consts::TAU;
            let v = j as f64 / m as f64 * std::f64::consts::TAU;
            // k1 = 1/small along the meridian, k2 = cos v / (big + small cos v) along the
            // parallel (always smaller).
            let (t1, t2) = (1.0 / small, v.cos() / (big + small * v.cos()));
            ek = ek.max((pc.k1[vtx] - t1).abs() * small);
            ek = ek.max((pc.k2[vtx] - t2).abs() * small);
            let meridian = [-v.sin() * u.cos(), -v.sin() * u.sin(), v.cos()];
            let parallel = [-u.sin(), u.cos(), 0.0];
            // Up to sign: the sine of the angle to the expected direction.
            ed = ed.max(norm(cross(pc.d1[vtx], meridian)));
            ed = ed.max(norm(cross(pc.d2[vtx], parallel)));
        }
    }
    (mean_edge(&mesh) / small, ek, ed)
}

#[test]
fn torus_principal_curvatures_and_directions_converge() {
    for (big, small) in [(2.0, 1.0), (3.0, 0.5), (5.0, 2.0)] {
        let e: Vec<_> = [12u32, 24, 48, 96]
            .iter()
            .map(|&m| torus_error(m, big, small))
            .collect();
        println!("torus R={big} r={small}: {e:?}");
        let s_k = log_slope(&e.iter().map(|x| (x.0, x.1)).collect::<Vec<_>>());
        let s_d = log_slope(&e.iter().map(|x| (x.0, x.2)).collect::<Vec<_>>());
        println!("slopes k {s_k} d {s_d}");
        for w in e.windows(2) {
            assert!(w[1].1 < w[0].1 && w[1].2 < w[0].2, "errors fall: {e:?}");
        }
        assert!(s_k > SLOPE_TORUS_K, "R={big} r={small}: slope {s_k}; {e:?}");
        assert!(s_d > SLOPE_TORUS_D, "R={big} r={small}: slope {s_d}; {e:?}");
        let finest = e[e.len() - 1];
        assert!(finest.1 < 2e-3 && finest.2 < 1e-3, "{finest:?}");
    }
}

/// Lower bound of the torus curvature convergence slope: second order on these regular
/// grids (observed 1.99–2.00 for the three tori); 1.8 fails a first-order bug.
const SLOPE_TORUS_K: f64 = 1.8;
/// Lower bound of the slope of the direction error (sine of the angle), also second order
/// (observed 2.00).
const SLOPE_TORUS_D: f64 = 1.8;

#[test]
fn invariant_under_rotation_and_scaling() {
    let soup = crate::read(&egregium_testkit::data("spot.obj"));
    let (_, p0) = principal_of(&soup);
    assert!(p0.undefined.is_empty());
    let scale = p0
        .k1
        .iter()
        .chain(&p0.k2)
        .fold(0.0f64, |m, x| m.max(x.abs()));
    for s in [1e-8, 1.0, 1e8] {
        let t = transform(&soup, s);
        let (_, p) = principal_of(&t);
        assert!(p.undefined.is_empty());
        // As for H in `analytic`: differences of nearby normals over short edges amplify
        // the rounding of the rotated positions; 1e-8 of the largest |k| is far below any
        // real scaling error (powers of s are 1e±8 off).
        for (a, b) in p0.k1.iter().chain(&p0.k2).zip(p.k1.iter().chain(&p.k2)) {
            assert!((a - b * s).abs() <= 1e-8 * scale, "s={s}: {a} vs {}", b * s);
        }
    }
    // The directions rotate with the mesh (up to sign) where k1 and k2 are well apart.
    let rot = transform(&soup, 1.0);
    let (_, pr) = principal_of(&rot);
    let rotated = |d: [f64; 3]| {
        let s = PolygonSoup::from_triangles(vec![d], &[]);
        transform(&s, 1.0).positions[0]
    };
    let mut checked = 0;
    for v in 0..p0.k1.len() {
        if p0.k1[v] - p0.k2[v] > 1e-3 * scale {
            let c = dot(rotated(p0.d1[v]), pr.d1[v]).abs();
            assert!(c > 1.0 - 1e-6, "v{v}: |cos| {c}");
            checked += 1;
        }
    }
    assert!(checked > p0.k1.len() / 2, "{checked}");
}

#[test]
fn classes_on_sphere_cylinder_plane_and_saddle() {
    let o = ClassifyOptions::default();
    let (m, pc) = principal_of(&icosphere(3, 2.0));
    let cls = point_classes(&pc, length_scale(&m.geometry().unwrap()), &o);
    assert!(
        cls.iter().all(|c| *c == Some(PointClass::Umbilic)),
        "{cls:?}"
    );
    // The torus: elliptic outside (cos v > 0), hyperbolic inside, parabolic on the top and
    // bottom circles (cos v = 0).
    let (n, mm) = (64u32, 32u32);
    let (m, pc) = principal_of(&torus_with_radii(n, mm, 2.0, 1.0));
    let cls = point_classes(&pc, length_scale(&m.geometry().unwrap()), &o);
    for j in 0..mm {
        let cv = (j as f64 / mm as f64 * std::f64::consts::TAU).cos();
        let want = if cv.abs() < 1e-9 {
            PointClass::Parabolic
        } else if cv > 0.0 {
            PointClass::Elliptic
        } else {
            PointClass::Hyperbolic
        };
        for i in 0..n {
            assert_eq!(cls[(j * n + i) as usize], Some(want), "j={j}");
        }
    }
    // A flat grid is planar everywhere, boundary included.
    let (m, pc) = principal_of(&egregium_testkit::grid(6, 5));
    let cls = point_classes(&pc, length_scale(&m.geometry().unwrap()), &o);
    assert!(pc.undefined.is_empty());
    assert!(
        cls.iter().all(|c| *c == Some(PointClass::Planar)),
        "{cls:?}"
    );
}

#[test]
fn small_meshes_have_finite_values() {
    // A lone triangle: normals equal, the shape operator is 0.
    let (_, pc) = principal_of(&PolygonSoup::from_triangles(
        vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
        &[[0, 1, 2]],
    ));
    assert!(pc.undefined.is_empty());
    assert!(pc.k1.iter().chain(&pc.k2).all(|&k| k == 0.0));
    // A regular tetrahedron: every vertex has valence 3; all equal, positive.
    let a = 1.0 / 3f64.sqrt();
    let tet = PolygonSoup::from_triangles(
        vec![[a, a, a], [a, -a, -a], [-a, a, -a], [-a, -a, a]],
        &[[0, 1, 2], [0, 3, 1], [0, 2, 3], [1, 3, 2]],
    );
    let (_, pc) = principal_of(&tet);
    assert!(pc.undefined.is_empty());
    for v in 0..4 {
        assert!(pc.k2[v] > 0.0, "convex: {:?}", pc.k2);
        assert!((pc.k1[v] - pc.k1[0]).abs() < 1e-12 && (pc.k2[v] - pc.k2[0]).abs() < 1e-12);
        assert!((dot(pc.d1[v], pc.d2[v])).abs() < 1e-12);
    }
}

#[test]
fn boundary_error_stays_within_one_ring_of_the_boundary() {
    // A sphere cap (z > −0.2) at three resolutions. Max's normals are exact only for closed
    // fans, so the boundary vertices' normals are tilted and the faces touching them fit a
    // wrong tensor: the error there is O(1) and does not fall with h (observed: 0.50–0.51
    // at boundary vertices, 0.25–0.28 one ring inside, levels 3–5). Every other vertex sees
    // only exact normals and is exact to rounding. What must hold at the boundary: finite
    // values of the right sign (the cap is convex) and the right order of magnitude.
    for level in 3..=5 {
        let cap = icosphere(level, 1.0);
        let keep: Vec<[u32; 3]> = (0..cap.n_faces())
            .map(|f| {
                let c = cap.polygon(f);
                [c[0], c[1], c[2]]
            })
            .filter(|t| t.iter().all(|&v| cap.positions[v as usize][2] > -0.2))
            .collect();
        let cap = PolygonSoup::from_triangles(cap.positions.clone(), &keep);
        let sc = soup_curvatures(&cap).unwrap();
        let pc = &sc.principal;
        let m = TriangleMesh::from_soup(&cap).unwrap();
        check_principal("cap", pc);
        let mesh = &m.mesh;
        let near_boundary = |v: VertexId| {
            mesh.is_boundary_vertex(v)
                || mesh
                    .outgoing_halfedges(v)
                    .any(|h| mesh.is_boundary_vertex(mesh.head(h)))
        };
        let (mut n_near, mut n_far) = (0, 0);
        for v in mesh.vertices() {
            let (k1, k2) = (pc.k1[v.idx()], pc.k2[v.idx()]);
            if mesh.is_isolated(v) {
                assert!(k1.is_nan() && k2.is_nan());
            } else if near_boundary(v) {
                n_near += 1;
                assert!(k2 > 0.3 && k1 < 1.7, "level {level} v{}: {k1} {k2}", v.0);
            } else {
                n_far += 1;
                assert!(
                    (k1 - 1.0).abs() < 1e-12 && (k2 - 1.0).abs() < 1e-12,
                    "{k1} {k2}"
                );
            }
        }
        assert!(n_near > 20 && n_far > n_near, "{n_near} {n_far}");
        assert!(
            pc.undefined
                .iter()
                .all(|(v, w)| *w == Undefined::Isolated && mesh.is_isolated(*v))
        );
    }
}

#[test]
fn zero_area_faces_give_reasons_not_silent_nans() {
    let soup = crate::bad::square_with_slivers();
    let (_, pc) = principal_of(&soup);
    check_principal("slivers", &pc);
    assert_eq!(
        pc.undefined,
        vec![
            (VertexId(4), Undefined::ZeroArea),
            (VertexId(5), Undefined::ZeroArea),
            (VertexId(6), Undefined::ZeroArea),
            (VertexId(7), Undefined::ZeroArea),
        ]
    );
    for v in 0..4 {
        assert_eq!((pc.k1[v], pc.k2[v]), (0.0, 0.0));
    }
}

/// Every NaN is at a listed vertex, every listed vertex is all NaN, and the directions are
/// unit, orthogonal, with k1 ≥ k2.
fn check_principal(name: &str, pc: &PrincipalCurvatures) {
    let listed: std::collections::HashSet<u32> = pc.undefined.iter().map(|(v, _)| v.0).collect();
    for v in 0..pc.k1.len() {
        let vals = [
            pc.k1[v],
            pc.k2[v],
            pc.d1[v][0],
            pc.d1[v][1],
            pc.d1[v][2],
            pc.d2[v][0],
        ];
        if listed.contains(&(v as u32)) {
            assert!(vals.iter().all(|x| x.is_nan()), "{name} v{v}");
            continue;
        }
        assert!(vals.iter().all(|x| x.is_finite()), "{name} v{v}: {vals:?}");
        assert!(pc.k1[v] >= pc.k2[v]);
        let (d1, d2) = (pc.d1[v], pc.d2[v]);
        assert!((dot(d1, d1) - 1.0).abs() < 1e-12 && (dot(d2, d2) - 1.0).abs() < 1e-12);
        assert!(dot(d1, d2).abs() < 1e-12, "{name} v{v}");
    }
}

#[test]
fn dirty_meshes_never_panic_and_explain_every_nan() {
    let mut meshes: Vec<(String, TriangleMesh)> = ["truck.obj", "suzanne.obj", "cow.obj"]
        .iter()
        .map(|n| (n.to_string(), data_mesh(n)))
        .collect();
    for n in ["adis16480_ascii.stl", "bunny_ascii.ply"] {
        if let Some(m) = shared_mesh(n) {
            meshes.push((n.to_string(), m));
        }
    }
    for (name, m) in &meshes {
        let g = m.geometry().unwrap();
        let pc = principal_curvatures(&g);
        check_principal(name, &pc);
        // Where the mean curvature is defined, so are k1 and k2 (same normal, same area).
        let c = egregium_geom::curvatures(&g);
        let listed: std::collections::HashSet<u32> = c.undefined.iter().map(|(v, _)| v.0).collect();
        for (v, _) in &pc.undefined {
            assert!(listed.contains(&v.0), "{name} v{}", v.0);
        }
        println!("{name}: {} undefined", pc.undefined.len());
    }
}

/// libigl's `principal_curvature` (quadric fit on a 5-ring-ish neighbourhood) on a sample of
/// vertices: `tests/data/reference/geom/principal_<mesh>.json`, made from
/// `oracle.py --dump` (keys `principal_curvature_max/min`).
fn libigl_agreement(name: &str) -> (f64, f64, f64) {
    let stem = name.split('.').next().unwrap();
    let path = egregium_testkit::repo_root()
        .join("tests/data/reference/geom")
        .join(format!("principal_{stem}.json"));
    let r: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    let m = data_mesh(name);
    let pc = principal_curvatures(&m.geometry().unwrap());
    let rows = r["rows"].as_array().unwrap();
    let get = |k: &str, i: usize| r[k][i].as_f64().unwrap();
    let mut rel = Vec::new();
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (i, v) in rows.iter().enumerate() {
        let v = v.as_u64().unwrap() as usize;
        for (ours, theirs) in [(pc.k1[v], get("k_max", i)), (pc.k2[v], get("k_min", i))] {
            // Relative to the vertex's curvature magnitude (the pair's larger |k|), so
            // that near-zero curvatures on parabolic lines do not dominate.
            let mag = get("k_max", i).abs().max(get("k_min", i).abs());
            rel.push((ours - theirs).abs() / mag);
            sxy += ours * theirs;
            sxx += ours * ours;
            syy += theirs * theirs;
        }
    }
    rel.sort_by(f64::total_cmp);
    // Directions: |cos| between our d1 and libigl's direction of k_max, where libigl's two
    // curvatures are well apart (elsewhere the direction is ill-defined for both).
    let mut cos: Vec<f64> = rows
        .iter()
        .enumerate()
        .filter(|&(i, _)| {
            let (a, b) = (get("k_max", i), get("k_min", i));
            a - b > 0.5 * a.abs().max(b.abs())
        })
        .map(|(i, v)| {
            let d = &r["d_max"][i];
            let d = [0, 1, 2].map(|k| d[k].as_f64().unwrap());
            dot(pc.d1[v.as_u64().unwrap() as usize], d).abs()
        })
        .collect();
    cos.sort_by(f64::total_cmp);
    (
        rel[rel.len() / 2],
        sxy / (sxx * syy).sqrt(),
        cos[cos.len() / 2],
    )
}

/// Lower bound of the median |cos| between our d1 and libigl's at clearly anisotropic
/// vertices (`k_max − k_min > ½ max |k|`): observed 0.992 on spot, 0.996 on fertility
/// (the directions agree far better than the magnitudes, which the 5-ring fit smooths);
/// 0.95 is about 18°, and a swapped d1/d2 gives ≈ 0.
const COS_D1: f64 = 0.95;

#[test]
fn agrees_with_libigl_quadric_fit() {
    // Two different estimators (a tensor from the normal differences of one ring vs. a
    // quadric fitted to libigl's default 5-ring neighbourhood, which smooths): they agree
    // in the mean, not to rounding. Observed median relative difference / uncentred
    // correlation: spot 0.208 / 0.761, fertility 0.156 / 0.892 (the coarser spot, 2930
    // vertices, differs more: its 5-rings span a larger part of the surface). The bounds leave ~0.1 of headroom and fail
    // for a sign, ordering or scale bug (median ≥ 1, correlation ≤ 0).
    let r: Vec<_> = ["spot.obj", "fertility.off"]
        .iter()
        .map(|n| libigl_agreement(n))
        .collect();
    println!("libigl agreement (median rel diff, correlation, median |cos d1|): {r:?}");
    for (med, corr, cos) in r {
        assert!(
            med < 0.3 && corr > 0.65 && cos > COS_D1,
            "{med} {corr} {cos}"
        );
    }
}
