//! Deformation energies: zero under rigid motions, the analytic bending and stretching of
//! an isometric roll (a flat strip rolled into a cylinder) and of in-plane stretches, their
//! convergence slopes under refinement, and the correspondence errors.

use egregium_core::PolygonSoup;
use egregium_shape::{EnergyCounts, EnergyOptions, EnergyTotals, Error, SoupEnergies, energies};
use egregium_testkit::assert_close;

use crate::{Rng, bent_torus, rotate};

fn run(r: &PolygonSoup, d: &PolygonSoup) -> SoupEnergies {
    energies(r, d, &EnergyOptions::default()).unwrap()
}

fn with_positions(s: &PolygonSoup, f: impl Fn([f64; 3]) -> [f64; 3]) -> PolygonSoup {
    let mut t = s.clone();
    t.positions.iter_mut().for_each(|p| *p = f(*p));
    t
}

/// An `nu × nv` grid of `[0, lu] × [0, lv]` in the plane z = 0 (each cell split by the
/// diagonal from its lower-left corner).
fn strip(nu: u32, nv: u32, lu: f64, lv: f64) -> PolygonSoup {
    let (hu, hv) = (lu / nu as f64, lv / nv as f64);
    with_positions(&egregium_testkit::grid(nu, nv), |p| {
        [p[0] * hu, p[1] * hv, 0.0]
    })
}

/// The plane rolled isometrically onto the cylinder of radius `r` about the axis
/// `x = 0, z = r` (parallel to y): arc length u goes round, v along the axis.
fn roll(p: [f64; 3], r: f64) -> [f64; 3] {
    [r * (p[0] / r).sin(), p[1], r * (1.0 - (p[0] / r).cos())]
}

/// The slope of `log err` against `log h` between two refinements that halve h.
fn slope(coarse: f64, fine: f64) -> f64 {
    (coarse / fine).log2()
}

fn bending(t: &EnergyTotals) -> [f64; 3] {
    [t.bending_shell, t.bending_mean, t.bending_shape_operator]
}

fn stretching(t: &EnergyTotals) -> [f64; 4] {
    [t.membrane, t.area, t.shape, t.metric]
}

#[test]
fn rigid_motions_cost_nothing() {
    let mut rng = Rng(0x5eed_e4e7);
    let mut jittered = strip(12, 9, 3.0, 2.0);
    for p in &mut jittered.positions {
        *p = [
            p[0] + 0.05 * rng.normal(),
            p[1] + 0.05 * rng.normal(),
            0.1 * rng.normal(),
        ];
    }
    for mesh in [bent_torus(), egregium_testkit::icosphere(2, 1.5), jittered] {
        let scale = crate::bbox_diagonal(&mesh.positions);
        for _ in 0..4 {
            let rot = rng.rotation();
            // A translation ten times the mesh size: rounding of large coordinates included.
            let t = [0, 1, 2].map(|_| 10.0 * scale * rng.normal());
            let moved = with_positions(&mesh, |p| {
                let q = rotate(&rot, p);
                [q[0] + t[0], q[1] + t[1], q[2] + t[2]]
            });
            let e = run(&mesh, &moved);
            // Bending energies are dimensionless, of order Σ θ² ~ 1e1 for these meshes:
            // rounding of angles (1e-15 at coordinates 10× the size) enters squared.
            for b in bending(&e.totals) {
                assert!(b.abs() < 1e-12, "bending {b} after a rigid motion");
            }
            // Stretching is an area: relative to the reference area, rounding level.
            for s in stretching(&e.totals) {
                assert!(s.abs() < 1e-12 * e.totals.reference_area, "stretching {s}");
            }
            assert_eq!(e.counts.degenerate_faces, 0);
        }
    }
}

/// The roll of a strip `[0, lu] × [0, lv]` of `nu × nv` cells onto radius `r`.
struct Roll {
    hu: f64,
    e: EnergyTotals,
}

fn rolled(nu: u32, nv: u32, lu: f64, lv: f64, r: f64) -> Roll {
    let flat = strip(nu, nv, lu, lv);
    let e = run(&flat, &with_positions(&flat, |p| roll(p, r)));
    Roll {
        hu: lu / nu as f64,
        e: e.totals,
    }
}

const LU: f64 = 2.0;
const LV: f64 = 1.0;
const R: f64 = 0.8;

#[test]
fn isometric_roll_has_the_analytic_discrete_shell_bending() {
    // Every cell's four corners lie on one chord plane of the cylinder, so only the edges
    // along the axis fold, each by exactly the angle step hu/R; their two faces have
    // reference area hu·hv/2 each, so each term is (hu/R)² hv² · 3/(hu hv) = 3 hu hv / R²
    // and the (nu − 1)·nv interior axial edges give E = 3 (lu − hu) lv / R². The continuum
    // limit 3 lu lv / R² (= 3 ∫κ₁² dA = 12 ∫H² dA for this axis-aligned triangulation) is
    // approached at slope 1 (one missing column of edges at the boundary).
    let limit = 3.0 * LU * LV / (R * R);
    let rolls: Vec<Roll> = [8, 16, 32].map(|n| rolled(n, n / 2, LU, LV, R)).into();
    for r in &rolls {
        let exact = 3.0 * (LU - r.hu) * LV / (R * R);
        // E ≈ 8, a sum of ~1e3 terms of one rounding each: no floor needed.
        assert_close!(r.e.bending_shell, exact, rel = 1e-12, abs = 0.0);
    }
    let err: Vec<f64> = rolls.iter().map(|r| limit - r.e.bending_shell).collect();
    for w in err.windows(2) {
        let s = slope(w[0], w[1]);
        assert!((s - 1.0).abs() < 1e-9, "slope {s}");
    }
}

#[test]
fn isometric_roll_stretches_at_fourth_order_only() {
    // Rolling keeps the axial edges and shortens the circumferential ones to chords of
    // ratio σ = 2R sin(hu/2R)/hu: every face has G = diag(σ², 1) in its cell's frame, so
    // the stretching energies are the reference area times closed forms in σ, which vanish
    // like hu⁴ (σ² − 1 ≈ −hu²/12R²): slope 4 under refinement.
    let area = LU * LV;
    let mut last: Option<EnergyTotals> = None;
    for n in [8, 16, 32] {
        let r = rolled(n, n / 2, LU, LV, R);
        let sigma = 2.0 * R * (r.hu / (2.0 * R)).sin() / r.hu;
        let (x, ln) = (sigma * sigma, sigma.ln());
        let o = EnergyOptions::default();
        let w = 0.5 * o.mu * (x - 1.0 - 2.0 * ln) + 0.25 * o.lambda * (x - 1.0 - 2.0 * ln);
        // The energies are of order area·hu⁴ ~ 1e-4…6e-8, never zero: no absolute floor,
        // so an energy that vanished would fail (with the old floor equal to `rel`, 0 passed
        // for the membrane energy at n = 32). The membrane density `tr G − 2 − ln det G`
        // cancels O(1) terms down to ~hu⁴: the rounding of G (ε) is ~ε/hu⁴ ≈ 1e-9 of it at
        // n = 32 (measured 5e-10), hence 1e-8. The others come from `G − I` without that
        // cancellation (measured ≤ 6e-13): 1e-11. The deformed area is O(1) (1e-14).
        assert_close!(r.e.metric, area * (x - 1.0).powi(2), rel = 1e-11, abs = 0.0);
        assert_close!(r.e.membrane, area * w, rel = 1e-8, abs = 0.0);
        assert_close!(r.e.area, area * ln * ln, rel = 1e-11, abs = 0.0);
        assert_close!(r.e.shape, area * ln * ln / 2.0, rel = 1e-11, abs = 0.0);
        assert_close!(r.e.deformed_area, area * sigma, rel = 1e-12, abs = 0.0);
        if let Some(p) = last {
            for (c, f) in stretching(&p).into_iter().zip(stretching(&r.e)) {
                let s = slope(c, f);
                assert!((s - 4.0).abs() < 0.05, "stretching slope {s}");
            }
        }
        last = Some(r.e);
    }
}

#[test]
fn isometric_roll_mean_and_shape_operator_bending_converge() {
    // Continuum: H = 1/2R and the shape operator has eigenvalues 1/R and 0, so
    // ∫(H − H̃)² = lu·lv/4R² and ∫‖S − S̃‖² = lu·lv/R². On the rolled grid the cotangent
    // mean curvature is exactly 1/2R at interior vertices (chord c, axial edge hv: cotan
    // weight hv/c, |Lx| = 2(hv/c)·c²/2R, mixed area c·hv), whose reference Voronoi areas are
    // hu·hv: the Willmore sum is (lu − hu)(lv − hv)/4R², approaching the limit at slope 1
    // (the boundary band is left out). The shape operator is exact on interior faces; on
    // the band of faces touching the boundary, of width O(h), the vertex normals lean:
    // slope 1 again.
    let area = LU * LV;
    let rolls: Vec<Roll> = [8, 16, 32, 64].map(|n| rolled(n, n / 2, LU, LV, R)).into();
    for r in &rolls {
        // hv = hu for these strips (lv = lu/2, nv = nu/2).
        let interior = (LU - r.hu) * (LV - r.hu) / (4.0 * R * R);
        // 0.5…0.75, far from zero: no floor.
        assert_close!(r.e.bending_mean, interior, rel = 1e-12, abs = 0.0);
    }
    let err = |f: fn(&EnergyTotals) -> f64, limit: f64| -> Vec<f64> {
        rolls.iter().map(|r| (f(&r.e) - limit).abs()).collect()
    };
    let err_mean = err(|t| t.bending_mean, area / (4.0 * R * R));
    let err_so = err(|t| t.bending_shape_operator, area / (R * R));
    for i in 1..rolls.len() {
        let sm = slope(err_mean[i - 1], err_mean[i]);
        let so = slope(err_so[i - 1], err_so[i]);
        assert!((sm - 1.0).abs() < 0.1, "Willmore slope {sm}");
        assert!((so - 1.0).abs() < 0.1, "shape-operator slope {so}");
    }
    // At h = 1/32 the band costs a few per cent of the limit.
    assert!(err_so[3] < 0.05 * area / (R * R), "{err_so:?}");
}

/// A flat jittered grid in a random plane of space (so that no coordinate is special), and
/// the in-plane map `(u, v) ↦ (a u, b v)` of its plane coordinates.
fn stretched_plane(a: f64, b: f64) -> (PolygonSoup, PolygonSoup) {
    let mut rng = Rng(0xa11_5ca1e);
    let mut flat = strip(10, 7, 2.0, 1.4);
    for p in &mut flat.positions {
        *p = [p[0] + 0.04 * rng.normal(), p[1] + 0.04 * rng.normal(), 0.0];
    }
    let rot = rng.rotation();
    let place = |p: [f64; 3]| rotate(&rot, p);
    let deformed = with_positions(&flat, |p| place([a * p[0], b * p[1], 0.0]));
    (with_positions(&flat, place), deformed)
}

/// For each face, the relative rounding its metric `G` may carry: every coordinate of the
/// two meshes is rounded to `ε·P` (`P` their largest coordinate), so an edge vector to
/// `ε·P/e_min` of its length, and the reference frame's inverse amplifies that by the face's
/// conditioning `e_max² / 2A` (`e_min`, `e_max`, `A` its shortest and longest edge and area).
fn conditioning_rounding(r: &PolygonSoup, d: &PolygonSoup) -> Vec<f64> {
    let all = r.positions.iter().chain(&d.positions).flatten();
    let pmax = all.fold(0.0f64, |m, c| m.max(c.abs()));
    r.polygons()
        .map(|f| {
            let p = |k: usize| r.positions[f[k] as usize];
            let e = [0, 1, 2].map(|k| crate::dist(p(k), p((k + 1) % 3)));
            let (emin, emax) = (e[0].min(e[1]).min(e[2]), e[0].max(e[1]).max(e[2]));
            let u = [0, 1, 2].map(|k| p(1)[k] - p(0)[k]);
            let v = [0, 1, 2].map(|k| p(2)[k] - p(0)[k]);
            let c = [
                u[1] * v[2] - u[2] * v[1],
                u[2] * v[0] - u[0] * v[2],
                u[0] * v[1] - u[1] * v[0],
            ];
            let twice_area = crate::dist(c, [0.0; 3]);
            f64::EPSILON * pmax / emin * emax * emax / twice_area
        })
        .collect()
}

/// `μ/2 (tr G − 2 − ln det G) + λ/4 (det G − 1 − ln det G)` for `G = diag(a², b²)`.
fn membrane(a: f64, b: f64, o: &EnergyOptions) -> f64 {
    let (t, d) = (a * a + b * b, (a * b).powi(2));
    0.5 * o.mu * (t - 2.0 - d.ln()) + 0.25 * o.lambda * (d - 1.0 - d.ln())
}

#[test]
fn uniform_stretch_has_the_analytic_strain_and_no_bending() {
    let s = 1.3;
    let (r, d) = stretched_plane(s, s);
    let o = EnergyOptions {
        mu: 0.7,
        lambda: 2.5,
    };
    let e = energies(&r, &d, &o).unwrap();
    let area = e.totals.reference_area;
    // s = 1.3: every quantity compared is O(1) (the smallest, ln s² ≈ 0.52; area ≈ 2.8),
    // so no floor.
    for (f, bound) in e.faces.iter().zip(conditioning_rounding(&r, &d)) {
        assert_close!(f.trace_g, 2.0 * s * s, rel = 1e-13, abs = 0.0);
        assert_close!(f.det_g, s.powi(4), rel = 1e-13, abs = 0.0);
        assert_close!(f.log_area_ratio, (s * s).ln(), rel = 1e-13, abs = 0.0);
        // The eigenvalue spread is computed without cancellation: the rounding of the
        // edges, amplified by the face's shape (measured ≤ 0.6 of the bound, over two
        // generators' jitter; a fixed 1e-14 held for one draw only, the worst face of
        // another is at 6e-14).
        assert!(
            f.shape_strain <= 2.0 * bound,
            "shape strain {} against {bound:e}",
            f.shape_strain
        );
    }
    let t = &e.totals;
    assert_close!(
        t.membrane,
        area * membrane(s, s, &o),
        rel = 1e-13,
        abs = 0.0
    );
    assert_close!(t.area, area * (s * s).ln().powi(2), rel = 1e-13, abs = 0.0);
    assert_close!(
        t.metric,
        area * 2.0 * (s * s - 1.0).powi(2),
        rel = 1e-13,
        abs = 0.0
    );
    assert_close!(t.deformed_area, area * s * s, rel = 1e-13, abs = 0.0);
    assert!(t.shape < 1e-26 * area);
    // Flat before and after: no dihedral angle, no curvature, constant normals.
    for b in bending(t) {
        assert!(b.abs() < 1e-20, "bending {b}");
    }
}

#[test]
fn anisotropic_stretch_has_a_shape_part() {
    let (a, b) = (1.6, 0.75);
    let (r, d) = stretched_plane(a, b);
    let o = EnergyOptions::default();
    let e = energies(&r, &d, &o).unwrap();
    let t = &e.totals;
    let area = t.reference_area;
    // (a, b) = (1.6, 0.75): the smallest value compared, area·ln²(ab) ≈ 0.09, is far from
    // zero (and ln(a/b)/√2 ≈ 0.54): no floor.
    assert_close!(
        t.shape,
        area * (a / b).ln().powi(2) / 2.0,
        rel = 1e-12,
        abs = 0.0
    );
    assert_close!(t.area, area * (a * b).ln().powi(2), rel = 1e-12, abs = 0.0);
    assert_close!(
        t.membrane,
        area * membrane(a, b, &o),
        rel = 1e-12,
        abs = 0.0
    );
    let metric = (a * a - 1.0).powi(2) + (b * b - 1.0).powi(2);
    assert_close!(t.metric, area * metric, rel = 1e-12, abs = 0.0);
    for f in &e.faces {
        assert_close!(
            f.shape_strain,
            (a / b).ln() / 2f64.sqrt(),
            rel = 1e-12,
            abs = 0.0
        );
    }
    for x in bending(t) {
        assert!(x.abs() < 1e-20, "bending {x}");
    }
}

#[test]
fn scaling_a_sphere_keeps_the_dihedral_angles() {
    // Every face of a uniformly scaled surface has G = s²I; the dihedral angles are kept
    // (no discrete-shell bending) while H scales by 1/s: Σ(H/s − H)²Ã = (1/s − 1)² ΣH²Ã.
    let s = 0.6;
    let sphere = egregium_testkit::icosphere(3, 1.0);
    let e = run(&sphere, &with_positions(&sphere, |p| p.map(|c| s * c)));
    let t = &e.totals;
    assert!(t.bending_shell < 1e-20);
    let same = run(&sphere, &with_positions(&sphere, |p| p.map(|c| 1e-9 * c)));
    // H̃²Ã summed, from the energy against an almost-point (H = 1e9 H̃): (1e9 − 1)² ΣH̃²Ã.
    let sum_h2 = same.totals.bending_mean / (1e9 - 1.0_f64).powi(2);
    // (1/s − 1)² ΣH̃²Ã ≈ 5.6, ΣH̃²Ã ≈ 4π and the metric energy ≈ 10: no floor.
    assert_close!(
        t.bending_mean,
        (1.0 / s - 1.0).powi(2) * sum_h2,
        rel = 1e-9,
        abs = 0.0
    );
    // ΣH̃²Ã ≈ 4π·r²·(1/r)² = 4π on the unit sphere.
    assert_close!(sum_h2, 4.0 * std::f64::consts::PI, rel = 1e-2, abs = 0.0);
    assert_close!(
        t.metric,
        2.0 * (s * s - 1.0).powi(2) * t.reference_area,
        rel = 1e-12,
        abs = 0.0
    );
}

#[test]
fn polygons_sum_their_triangles_and_degenerate_faces_are_counted() {
    // Quads: each face's energies are the sums over its two fan triangles.
    let cube = egregium_testkit::cube_quads();
    let s = 1.5;
    let e = run(&cube, &with_positions(&cube, |p| [s * p[0], p[1], p[2]]));
    assert_eq!(e.faces.len(), 6);
    // closed: 12 triangles, 18 edges and 8 vertices, all with a term
    assert_eq!(
        e.counts,
        EnergyCounts {
            faces: 12,
            degenerate_faces: 0,
            faces_without_normals: 0,
            interior_edges: 18,
            boundary_edges: 0,
            skipped_edges: 0,
            interior_vertices: 8,
            skipped_vertices: 0,
        }
    );
    let total: f64 = e.faces.iter().map(|f| f.membrane).sum();
    // The membrane energy is ≈ 1.3: no floor. The bending is zero to rounding (the box
    // keeps its right dihedral angles, < 1e-24 below), which is its floor.
    assert_close!(total, e.totals.membrane, rel = 1e-14, abs = 0.0);
    let bend: f64 = e.faces.iter().map(|f| f.bending_shell).sum();
    assert_close!(bend, e.totals.bending_shell, rel = 1e-14, abs = 1e-24);
    // Stretching along x keeps the dihedral angles of a box (all π/2).
    assert!(e.totals.bending_shell < 1e-24);
    // A degenerate (collinear) reference triangle: no strain, counted, totals finite.
    let mut grid = strip(3, 3, 1.0, 1.0);
    // Vertex 1 onto the midpoint of vertices 0 and 5: face [0, 1, 5] becomes collinear.
    let (p0, p5) = (grid.positions[0], grid.positions[5]);
    grid.positions[1] = [0, 1, 2].map(|k| 0.5 * (p0[k] + p5[k]));
    let e = run(
        &grid,
        &with_positions(&grid, |p| [p[0], p[1], 0.2 * p[0] * p[1]]),
    );
    assert_eq!(e.counts.degenerate_faces, 1, "{:?}", e.counts);
    // 18 triangles; of the 33 edges the 12 on the rim have no dihedral angle and the two
    // interior edges of the collinear face [0, 1, 5] (0–5, 1–5) none that counts; the four
    // interior vertices either have a term or are skipped
    let c = e.counts;
    assert_eq!(
        (c.faces, c.boundary_edges, c.skipped_edges),
        (18, 12, 2),
        "{c:?}"
    );
    assert_eq!(c.interior_edges, 33 - 12 - 2, "{c:?}");
    assert_eq!(c.interior_vertices + c.skipped_vertices, 4, "{c:?}");
    let terms = e.faces.iter().filter(|f| f.bending_shell > 0.0).count();
    assert!(terms > 0 && c.interior_vertices > 0, "{c:?}");
    assert!(e.totals.membrane.is_finite() && e.totals.bending_shell.is_finite());
    let nan_rows = e.faces.iter().filter(|f| f.membrane.is_nan()).count();
    assert_eq!(nan_rows, e.counts.degenerate_faces);
}

#[test]
fn meshes_out_of_correspondence_are_errors() {
    let a = strip(3, 2, 1.0, 1.0);
    let o = EnergyOptions::default();
    let mut b = a.clone();
    b.positions.push([0.0; 3]);
    assert!(matches!(
        energies(&a, &b, &o),
        Err(Error::VertexCount {
            reference: 12,
            deformed: 13
        })
    ));
    let mut c = a.clone();
    c.indices.swap(6, 7); // face 2's last two corners
    match energies(&a, &c, &o) {
        Err(Error::Connectivity { face: 2, .. }) => {}
        other => panic!("{other:?}"),
    }
    let mut d = a.clone();
    d.positions[4] = [f64::NAN, 0.0, 0.0];
    let err = energies(&a, &d, &o).unwrap_err();
    assert!(
        err.to_string().starts_with("deformed mesh: vertex 4"),
        "{err}"
    );
    let bad = EnergyOptions { mu: -1.0, ..o };
    assert!(matches!(
        energies(&a, &a, &bad),
        Err(Error::InvalidOption { option: "mu", .. })
    ));
    let mut e = a.clone();
    e.push_polygon(&[0, 1, 5]);
    assert!(matches!(energies(&a, &e, &o), Err(Error::FaceCount { .. })));
}

#[test]
fn stretching_of_a_graph_converges_at_second_order() {
    // The unit square lifted onto the graph z = c u²: the continuum G = diag(1 + 4c²u², 1),
    // so every stretching energy is ∫₀¹ w(1 + 4c²u²) du with a closed density w of
    // λ₁ = 1 + 4c²u², λ₂ = 1. On the grid each face's G is that of its cell's midpoint
    // u (the interpolated slope of u² over a cell is 2·u_mid exactly): a midpoint rule,
    // second order.
    let c = 0.8;
    let o = EnergyOptions::default();
    let densities = |l: f64| {
        let ln = l.ln();
        [
            membrane(l.sqrt(), 1.0, &o),
            (0.5 * ln).powi(2),
            ln * ln / 8.0,
            (l - 1.0).powi(2),
        ]
    };
    // Composite Simpson with 2000 panels: exact to ~1e-14 for these smooth integrands.
    let m = 2000;
    let mut exact = [0.0; 4];
    for i in 0..=m {
        let u = i as f64 / m as f64;
        let wgt = if i == 0 || i == m {
            1.0
        } else if i % 2 == 1 {
            4.0
        } else {
            2.0
        };
        for (e, d) in exact.iter_mut().zip(densities(1.0 + 4.0 * c * c * u * u)) {
            *e += wgt * d / (3.0 * m as f64);
        }
    }
    let errors: Vec<[f64; 4]> = [8, 16, 32]
        .map(|n| {
            let flat = strip(n, n, 1.0, 1.0);
            let e = run(
                &flat,
                &with_positions(&flat, |p| [p[0], p[1], c * p[0] * p[0]]),
            );
            let got = stretching(&e.totals);
            [0, 1, 2, 3].map(|k| (got[k] - exact[k]).abs())
        })
        .into();
    for w in errors.windows(2) {
        for k in 0..4 {
            let s = slope(w[0][k], w[1][k]);
            assert!((s - 2.0).abs() < 0.05, "energy {k}: slope {s}");
        }
    }
    // Already at h = 1/32 within 0.1 % of the limit.
    for k in 0..4 {
        assert!(
            errors[2][k] < 1e-3 * exact[k],
            "{k}: {:?} vs {exact:?}",
            errors[2]
        );
    }
}

#[test]
fn energies_do_not_depend_on_the_numbering() {
    // The same deformation of spot, with vertices renumbered, faces shuffled and triangle
    // corners rotated identically in both meshes: every total is the same to rounding.
    let spot = crate::load("spot.obj");
    let bend = |p: [f64; 3]| {
        let [x, y, z] = p;
        [
            x + 0.2 * y * y,
            1.1 * y + 0.1 * x * z,
            0.9 * z - 0.15 * x * x,
        ]
    };
    let deformed = with_positions(&spot, bend);
    let a = run(&spot, &deformed).totals;
    let (r2, _) = crate::renumber(&spot, &mut Rng(77));
    let (d2, _) = crate::renumber(&deformed, &mut Rng(77));
    let b = run(&r2, &d2).totals;
    let pairs = bending(&a)
        .into_iter()
        .zip(bending(&b))
        .chain(stretching(&a).into_iter().zip(stretching(&b)));
    for (x, y) in pairs {
        assert!(x > 1e-3, "a deformation that does something: {a:?}");
        // Sums in another order: rounding of ~6000 terms; x > 1e-3 (above), so no floor.
        assert_close!(x, y, rel = 1e-11, abs = 0.0);
    }
}

/// Two unit icospheres touching at one point, as one soup: with the point one shared (pinched)
/// vertex, or with a vertex of its own in each sphere.
fn touching_spheres(pinched: bool) -> PolygonSoup {
    let a = egregium_testkit::icosphere(2, 1.0);
    // Vertex 0 of the icosphere is at u, vertex 3 at −u: the second sphere, centred at 2u,
    // has its vertex 3 at u.
    let u = a.positions[0];
    let mut p = a.positions.clone();
    let n = p.len() as u32;
    p.extend(
        a.positions
            .iter()
            .map(|q| [q[0] + 2.0 * u[0], q[1] + 2.0 * u[1], q[2] + 2.0 * u[2]]),
    );
    let id = |v: u32| if pinched && v == 3 { 0 } else { v + n };
    let mut f: Vec<[u32; 3]> = a.polygons().map(|t| [t[0], t[1], t[2]]).collect();
    f.extend(a.polygons().map(|t| [id(t[0]), id(t[1]), id(t[2])]));
    PolygonSoup::from_triangles(p, &f)
}

#[test]
fn a_pinched_vertex_costs_what_its_fans_cost() {
    // Each fan of a pinched vertex is a sheet of its own: the energies of two spheres
    // touching at a shared vertex are those of the same spheres apart (issue 13: the
    // file's vertex ids must not index the mesh's per-fan values).
    let bend = |p: [f64; 3]| {
        let [x, y, z] = p;
        [
            x + 0.1 * y * y,
            1.1 * y + 0.05 * x * z,
            0.9 * z - 0.08 * x * x,
        ]
    };
    let (r1, r2) = (touching_spheres(true), touching_spheres(false));
    let a = run(&r1, &with_positions(&r1, bend));
    let b = run(&r2, &with_positions(&r2, bend));
    assert_eq!(a.counts, b.counts);
    let pairs = bending(&a.totals)
        .into_iter()
        .zip(bending(&b.totals))
        .chain(stretching(&a.totals).into_iter().zip(stretching(&b.totals)));
    for (x, y) in pairs {
        assert!(
            x > 1e-3,
            "a deformation that does something: {:?}",
            a.totals
        );
        // The same terms summed in another order (~2000 of them); x > 1e-3, so no floor.
        assert_close!(x, y, rel = 1e-11, abs = 0.0);
    }
}
