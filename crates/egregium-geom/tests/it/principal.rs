//! Principal curvatures and directions: spheres and tori against the analytic values with
//! the error's convergence slope, directions on the torus, invariance under rotation and
//! scaling, small and bad meshes, and the agreement with libigl's quadric fit.

use egregium_core::vec3::{cross, dot, norm};
use egregium_core::{PolygonSoup, VertexId};
use egregium_geom::principal::length_scale;
use egregium_geom::{
    BoundaryOperator, ClassifyOptions, PointClass, PrincipalCurvatures, PrincipalOptions,
    TriangleMesh, Undefined, point_classes, principal_curvatures, principal_curvatures_with,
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
            p[0] + 0.05 * rng.range(-1.0, 1.0),
            p[1] + 0.05 * rng.range(-1.0, 1.0),
            p[2] + 0.05 * rng.range(-1.0, 1.0),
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
fn invariant_under_rotation_and_scaling_with_boundary() {
    // The sphere cap exercises the jets (their frames, scaled coordinates and conditioning
    // test): the same bound as above, relative to the largest |k|.
    let soup = sphere_cap(4);
    for boundary in [BoundaryOperator::FaceAverage, BoundaryOperator::Jet] {
        let opts = PrincipalOptions { boundary };
        let of = |soup: &PolygonSoup| {
            let m = TriangleMesh::from_soup(soup).unwrap();
            principal_curvatures_with(&m.geometry().unwrap(), &opts)
        };
        let p0 = of(&soup);
        let scale = p0
            .k1
            .iter()
            .filter(|k| k.is_finite())
            .fold(0.0f64, |m, x| m.max(x.abs()));
        for s in [1e-8, 1.0, 1e8] {
            let p = of(&transform(&soup, s));
            assert_eq!(p.undefined, p0.undefined);
            for (a, b) in p0.k1.iter().chain(&p0.k2).zip(p.k1.iter().chain(&p.k2)) {
                if a.is_nan() {
                    assert!(b.is_nan());
                    continue;
                }
                assert!(
                    (a - b * s).abs() <= 1e-8 * scale,
                    "{boundary:?} s={s}: {a} vs {}",
                    b * s
                );
            }
        }
    }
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
fn huge_open_fans_stay_finite_and_local() {
    // Half a cone's open fan, 20 000 triangles: the apex has 20 001 edges, more than the jets'
    // neighbourhood cap, so it keeps Max's normal (its whole fan). Every rim vertex sees only
    // its two rim neighbours and the apex (the apex is not expanded), too few points for a
    // jet: no jet is fitted here, so this checks that a huge boundary fan stays finite and
    // mirror symmetric about its middle, as the mesh is, in linear time (without the
    // valence guards each rim vertex would scan the apex's 20 001 edges; that cost is not
    // asserted).
    let m = 20_000u32;
    let mut p = vec![[0.0, 0.0, 1.0]];
    for i in 0..=m {
        let a = i as f64 / m as f64 * std::f64::consts::PI;
        p.push([a.cos(), a.sin(), 0.0]);
    }
    let f: Vec<[u32; 3]> = (0..m).map(|i| [0, i + 1, i + 2]).collect();
    let (_, pc) = principal_of(&PolygonSoup::from_triangles(p, &f));
    check_principal("fan", &pc);
    assert!(pc.undefined.is_empty());
    let big = pc.k1.iter().fold(0.0f64, |a, k| a.max(k.abs()));
    for v in [2usize, 10, 100, 5000] {
        let w = m as usize + 2 - v;
        // The mirror images of the positions differ by rounding of sin and cos.
        assert!(
            (pc.k1[v] - pc.k1[w]).abs() <= 1e-6 * big,
            "v{v}: {} {}",
            pc.k1[v],
            pc.k1[w]
        );
        assert!(
            (pc.k2[v] - pc.k2[w]).abs() <= 1e-6 * big,
            "v{v}: {} {}",
            pc.k2[v],
            pc.k2[w]
        );
    }
}

#[test]
fn jets_fit_next_to_a_high_valence_boundary_vertex() {
    // A half-disc polar grid on the paraboloid z = r²/2: an apex of valence 81 (above the
    // jets' cap of 64 edges, so it keeps Max's normal and is never expanded) on the
    // straight boundary, rings at r = 0.02 i. The straight-edge boundary vertices near the
    // apex still fit jets from their other neighbours: their principal curvatures match
    // the paraboloid's (|k| = 1/(1 + r²)^{3/2} along the meridian and 1/(1 + r²)^{1/2}
    // along the parallel; with Max's one-sided normals they were O(1) off). Checked from
    // ring 5 out (measured ≤ 1.4 %); rings 3–4 have triangles of aspect ratio 10 and more
    // and are off by up to 5.7 %.
    let (n, rings) = (80u32, 20u32);
    let id = |i: u32, j: u32| 1 + (i - 1) * (n + 1) + j;
    let mut p = vec![[0.0, 0.0, 0.0]];
    for i in 1..=rings {
        let r = 0.02 * f64::from(i);
        for j in 0..=n {
            let a = f64::from(j) / f64::from(n) * std::f64::consts::PI;
            p.push([r * a.cos(), r * a.sin(), 0.5 * r * r]);
        }
    }
    let mut f: Vec<[u32; 3]> = (0..n).map(|j| [0, id(1, j), id(1, j + 1)]).collect();
    for i in 1..rings {
        for j in 0..n {
            f.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            f.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    let (_, pc) = principal_of(&PolygonSoup::from_triangles(p, &f));
    check_principal("half disc", &pc);
    assert!(pc.undefined.is_empty());
    let mut worst = 0.0f64;
    for i in 5..rings {
        let r = 0.02 * f64::from(i);
        let (km, kp) = (1.0 / (1.0 + r * r).powf(1.5), 1.0 / (1.0 + r * r).sqrt());
        for j in [0, n] {
            let v = id(i, j) as usize;
            let (a, b) = (
                pc.k1[v].abs().max(pc.k2[v].abs()),
                pc.k1[v].abs().min(pc.k2[v].abs()),
            );
            worst = worst.max((a - kp).abs() / kp).max((b - km).abs() / km);
        }
    }
    eprintln!("worst relative error at the straight boundary: {worst}");
    assert!(worst < 0.02, "{worst}");
    assert!(pc.k1[0].is_finite() && pc.k2[0].is_finite());
}

#[test]
fn flat_grids_with_boundary_stay_planar_exactly() {
    // Every point of a plane has z = 0 in the frame of the (exact) plane normal, so the jets
    // are exactly zero: no rounding enters, k1 = k2 = 0 bit for bit, boundary included.
    for (n, m) in [(1, 1), (2, 1), (6, 5), (20, 20)] {
        let (_, pc) = principal_of(&egregium_testkit::grid(n, m));
        assert!(pc.undefined.is_empty());
        assert!(pc.k1.iter().chain(&pc.k2).all(|&k| k == 0.0), "{n}×{m}");
    }
}

#[test]
fn small_boundary_fans_fall_back_cleanly() {
    // Open pyramids: an apex of valence 3, 4 or 5 over a polygon rim. The mesh has k + 1
    // vertices, so a rim vertex sees at most k ≤ 5 other points, too few for a jet (8): they keep Max's normals (the estimator of before), finite, with k1 ≥ k2,
    // and convex like the pyramid.
    for k in [3usize, 4, 5] {
        let mut p = vec![[0.0, 0.0, 0.5]];
        let mut f = Vec::new();
        for i in 0..k {
            let a = i as f64 / k as f64 * std::f64::consts::TAU;
            p.push([a.cos(), a.sin(), 0.0]);
            f.push([0, 1 + i as u32, 1 + ((i + 1) % k) as u32]);
        }
        let (_, pc) = principal_of(&PolygonSoup::from_triangles(p, &f));
        check_principal("pyramid", &pc);
        assert!(pc.undefined.is_empty());
        assert!(pc.k1.iter().all(|&k| k > 0.0), "k = {k}: {:?}", pc.k1);
        // The rim is symmetric: every rim vertex gets the same values.
        for v in 2..=k {
            assert!((pc.k1[v] - pc.k1[1]).abs() < 1e-12 && (pc.k2[v] - pc.k2[1]).abs() < 1e-12);
        }
    }
}

/// The faces of `soup` whose corners all satisfy `keep` (positions and numbering kept, so
/// the cut-off vertices become isolated).
fn cut(soup: &PolygonSoup, keep: impl Fn([f64; 3]) -> bool) -> PolygonSoup {
    let faces: Vec<[u32; 3]> = (0..soup.n_faces())
        .map(|f| {
            let c = soup.polygon(f);
            [c[0], c[1], c[2]]
        })
        .filter(|t| t.iter().all(|&v| keep(soup.positions[v as usize])))
        .collect();
    PolygonSoup::from_triangles(soup.positions.clone(), &faces)
}

/// Where a vertex sits relative to the boundary.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Zone {
    Boundary,
    /// An interior vertex with a boundary neighbour.
    RingOne,
    Inside,
}

fn zone(mesh: &egregium_core::SurfaceMesh, v: VertexId) -> Zone {
    if mesh.is_boundary_vertex(v) {
        Zone::Boundary
    } else if mesh.vertex_vertices(v).any(|w| mesh.is_boundary_vertex(w)) {
        Zone::RingOne
    } else {
        Zone::Inside
    }
}

/// Max errors per zone (boundary, ring one, inside) of `err(v)` over the non-isolated
/// vertices, with the mean edge length, for the boundary operator `boundary`.
fn zone_errors(
    soup: &PolygonSoup,
    boundary: BoundaryOperator,
    err: impl Fn(&PrincipalCurvatures, usize) -> f64,
) -> (f64, [f64; 3]) {
    let m = TriangleMesh::from_soup(soup).unwrap();
    let pc = principal_curvatures_with(&m.geometry().unwrap(), &PrincipalOptions { boundary });
    check_principal("cut", &pc);
    let mut e = [0.0f64; 3];
    let mut count = [0usize; 3];
    for v in m.mesh.vertices() {
        if m.mesh.is_isolated(v) {
            assert!(pc.k1[v.idx()].is_nan());
            continue;
        }
        let z = zone(&m.mesh, v) as usize;
        e[z] = e[z].max(err(&pc, v.idx()));
        count[z] += 1;
    }
    assert!(count.iter().all(|&c| c > 10), "{count:?}");
    assert!(
        pc.undefined
            .iter()
            .all(|(v, w)| *w == Undefined::Isolated && m.mesh.is_isolated(*v))
    );
    (mean_edge(&m), e)
}

/// A sphere cap: the icosphere of radius 1 at `level` cut at z > −0.2.
fn sphere_cap(level: u32) -> PolygonSoup {
    cut(&icosphere(level, 1.0), |p| p[2] > -0.2)
}

#[test]
fn sphere_cap_boundary_error_falls_at_second_order() {
    // With Max's normals the boundary fans' one-sided normals left an O(1) error (0.50 at
    // boundary vertices, 0.27 one ring in, at every level). Now the boundary normals come
    // from cubic jets (error O(h³)), so the faces touching the boundary fit tensors to
    // O(h²) (the normal differences over an edge are divided by h). On a sphere the
    // curvature is the same everywhere, so the one-sided face average has no bias and both
    // boundary operators are second order, as is the ring one. Observed slopes: see the
    // printout (face average: 1.96 at the boundary, 1.88 one ring in).
    for boundary in [BoundaryOperator::FaceAverage, BoundaryOperator::Jet] {
        let e: Vec<(f64, [f64; 3])> = (3..=6)
            .map(|l| {
                zone_errors(&sphere_cap(l), boundary, |pc, v| {
                    (pc.k1[v] - 1.0).abs().max((pc.k2[v] - 1.0).abs())
                })
            })
            .collect();
        println!("sphere cap {boundary:?} (h, [boundary, ring one, inside]): {e:?}");
        for (z, name) in [(0, "boundary"), (1, "ring one")] {
            let pts: Vec<(f64, f64)> = e.iter().map(|x| (x.0, x.1[z])).collect();
            let s = log_slope(&pts);
            println!("{name}: slope {s}");
            assert!(s > SLOPE_CAP, "{boundary:?} {name}: slope {s}; {pts:?}");
            for w in pts.windows(2) {
                assert!(w[1].1 < w[0].1, "{name}: errors fall: {pts:?}");
            }
        }
        // Away from the boundary every face sees exact normals: exact to rounding, as on
        // the closed sphere.
        for x in &e {
            assert!(x.1[2] < 1e-12, "{x:?}");
        }
    }
}

/// Lower bound of the convergence slope at and next to the boundary of the sphere cap:
/// second order expected (see the test), 1.8 fails a first-order estimate.
const SLOPE_CAP: f64 = 1.8;

/// A torus cut (R = 2, r = 1, about square quads, `m` around the tube).
#[derive(Clone, Copy, Debug)]
enum TorusCut {
    /// By the plane y = 0 through the axis: the boundary runs along two meridians, the same
    /// stencils at every resolution.
    Axial,
    /// By the plane x = 0.7: a staircase boundary across the outer (elliptic), top and inner
    /// (hyperbolic) parts, whose stencils change with the resolution.
    Oblique,
}

/// Errors on a torus patch: max |k − k_true| · r (k1 = 1/r along the meridian, k2 =
/// cos θ / (R + r cos θ) along the parallel) and max |sin| of the angle between the
/// directions and the meridian / parallel (up to sign), per zone, with h / r.
fn torus_patch_errors(
    m: u32,
    how: TorusCut,
    boundary: BoundaryOperator,
) -> (f64, [f64; 3], [f64; 3]) {
    let (big, small) = (2.0, 1.0);
    let n = 2 * m;
    let torus = torus_with_radii(n, m, big, small);
    let soup = match how {
        // sin π is 1.2e-16, not 0: a tolerance far below an edge keeps both meridians.
        TorusCut::Axial => cut(&torus, |p| p[1] > -1e-9),
        TorusCut::Oblique => cut(&torus, |p| p[0] > 0.7),
    };
    let truth = |vtx: usize| {
        let (i, j) = (vtx as u32 % n, vtx as u32 / n);
        let u = i as f64 / n as f64 * std::f64::consts::TAU;
        let v = j as f64 / m as f64 * std::f64::consts::TAU;
        let meridian = [-v.sin() * u.cos(), -v.sin() * u.sin(), v.cos()];
        let parallel = [-u.sin(), u.cos(), 0.0];
        (
            1.0 / small,
            v.cos() / (big + small * v.cos()),
            meridian,
            parallel,
        )
    };
    let (h, ek) = zone_errors(&soup, boundary, |pc, v| {
        let (t1, t2, _, _) = truth(v);
        ((pc.k1[v] - t1).abs().max((pc.k2[v] - t2).abs())) * small
    });
    let (_, ed) = zone_errors(&soup, boundary, |pc, v| {
        let (_, _, d1, d2) = truth(v);
        norm(cross(pc.d1[v], d1)).max(norm(cross(pc.d2[v], d2)))
    });
    (h / small, ek, ed)
}

/// The convergence slopes of k and of the directions per zone (boundary, ring one, inside)
/// of a torus cut over `ms`.
fn torus_patch_slopes(how: TorusCut, boundary: BoundaryOperator, ms: &[u32]) -> [[f64; 2]; 3] {
    let e: Vec<_> = ms
        .iter()
        .map(|&m| torus_patch_errors(m, how, boundary))
        .collect();
    println!("torus {how:?} {boundary:?} (h, k errors per zone, direction errors per zone): {e:?}");
    [0, 1, 2].map(|z| {
        [1usize, 2].map(|pick| {
            let pts: Vec<(f64, f64)> = e
                .iter()
                .map(|x| (x.0, if pick == 1 { x.1[z] } else { x.2[z] }))
                .collect();
            log_slope(&pts)
        })
    })
}

#[test]
fn torus_patch_boundary_curvatures_and_directions_converge() {
    // The torus has no umbilic, so the directions are defined and checked everywhere.
    // Expected orders (module docs, Accuracy): inside 2; one ring in 2 (face tensors from
    // O(h³) jet normals); at the boundary 2 with the jet's second fundamental form and 1
    // with the one-sided face average (on the axial cut the faces' offsets run along the
    // parallels, where the curvature is constant, so its bias vanishes there: observed
    // 1.77). The axial cut starts at m = 48: at m = 24 a 3-ring spans a third of the tube
    // (observed local slopes 0.9 then 1.8–2.0 at the boundary).
    for boundary in [BoundaryOperator::FaceAverage, BoundaryOperator::Jet] {
        for (how, ms, second) in [
            (TorusCut::Axial, &[48u32, 96, 192][..], SLOPE_PATCH),
            (TorusCut::Oblique, &[24u32, 48, 96, 192][..], SLOPE_OBLIQUE),
        ] {
            let s = torus_patch_slopes(how, boundary, ms);
            println!("{how:?} {boundary:?} slopes [k, d] per zone: {s:?}");
            let at_boundary = match boundary {
                BoundaryOperator::FaceAverage => SLOPE_FIRST,
                _ => second,
            };
            for (z, bound) in [(0, at_boundary), (1, second), (2, SLOPE_PATCH)] {
                for x in s[z] {
                    assert!(x > bound, "{how:?} {boundary:?} zone {z}: {s:?}");
                }
            }
        }
    }
}

/// Lower bound of the axial torus patch's convergence slopes (second order expected).
const SLOPE_PATCH: f64 = 1.8;
/// Lower bound for the oblique cut: second order expected too, but its staircase boundary
/// has different stencils at each resolution, so the worst vertex's constant changes from
/// level to level (observed level-to-level slopes 1.2–2.2, fitted 1.46–1.9).
const SLOPE_OBLIQUE: f64 = 1.3;
/// Lower bound where first order is expected (the face average at a boundary vertex).
const SLOPE_FIRST: f64 = 0.9;

#[test]
fn zero_area_faces_give_reasons_not_silent_nans() {
    let soup = crate::bad::square_with_slivers();
    let (_, pc) = principal_of(&soup);
    check_principal("slivers", &pc);
    // File vertices: vertex 2's zero-area fan (7 in the split mesh) does not count.
    assert_eq!(
        pc.undefined,
        vec![
            (VertexId(4), Undefined::ZeroArea),
            (VertexId(5), Undefined::ZeroArea),
            (VertexId(6), Undefined::ZeroArea),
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
        if pc.no_direction.contains(&VertexId(v as u32)) {
            assert!(pc.k1[v].is_finite() && pc.k2[v].is_finite() && pc.k1[v] >= pc.k2[v]);
            assert!(pc.d1[v][0].is_nan() && pc.d2[v][0].is_nan(), "{name} v{v}");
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
    for n in ["adis16480_ascii.stl", "bunny_ascii.ply", "face.obj"] {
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
        // The jet operator changes values at boundary vertices only, never which are NaN.
        let jet = PrincipalOptions {
            boundary: BoundaryOperator::Jet,
        };
        let pj = principal_curvatures_with(&g, &jet);
        check_principal(name, &pj);
        assert_eq!(pj.undefined, pc.undefined, "{name}");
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
