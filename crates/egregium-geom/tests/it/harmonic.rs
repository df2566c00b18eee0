//! k-harmonic interpolation: libigl's `harmonic`, linear precision, energy minimality, bad
//! input.

use egregium_core::{PolygonSoup, VertexId};
use egregium_geom::{Error, Harmonic, TriangleMesh, harmonic};
use egregium_testkit::grid;

use crate::{Rng, data_mesh, reference_rows};

/// libigl's `harmonic(V, F, b, bc, k)` for k = 1, 2, 3
/// (`tests/data/reference/geom/harmonic_<mesh>.csv`, from `make_harmonic_reference.py`):
/// patch_holes (two boundary loops fixed, three unreferenced vertices on which libigl fails
/// and ours gives NaN) and spot (closed, every 97th vertex fixed).
#[test]
fn harmonic_matches_libigl() {
    for mesh in ["patch_holes.ply", "spot.obj"] {
        let m = data_mesh(mesh);
        let g = m.geometry().unwrap();
        let stem = mesh.rsplit_once('.').unwrap().0;
        let rows = reference_rows(&format!("harmonic_{stem}.csv"));
        let fixed: Vec<VertexId> = rows
            .iter()
            .filter(|r| r[1] == 1.0)
            .map(|r| VertexId(r[0] as u32))
            .collect();
        let values: Vec<f64> = rows.iter().filter(|r| r[1] == 1.0).map(|r| r[2]).collect();
        let scale = values.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        for k in 1..=3u32 {
            let u = harmonic(&g, &fixed, &values, k).unwrap();
            let mut worst = 0.0f64;
            for r in &rows {
                let (v, want) = (r[0] as usize, r[2 + k as usize]);
                if want.is_nan() {
                    assert!(u[v].is_nan(), "{mesh} k={k}: vertex {v} is unreferenced");
                    continue;
                }
                worst = worst.max((u[v] - want).abs());
            }
            eprintln!(
                "{mesh} k={k}: worst |ours − libigl| = {:.1e} of max |u|",
                worst / scale
            );
            // Both sides round at ε·cond(Q), and cond(Q) grows like cond(L)^k. Measured
            // worst (spot): 4.1e-15, 3.7e-13, 2.2e-10 for k = 1, 2, 3.
            let tol = [2e-13, 2e-11, 1e-8][k as usize - 1];
            assert!(worst <= tol * scale, "{mesh} k={k}: {worst:e}");
        }
    }
}

/// On a planar mesh whose boundary is fixed to a linear function, the harmonic
/// interpolant is that function (the cotangent Laplacian's linear precision), on any
/// triangulation, obtuse angles included.
#[test]
fn harmonic_reproduces_linear_functions_on_planar_meshes() {
    let mut soup = grid(14, 9);
    let mut rng = Rng(3);
    let n = soup.positions.len();
    let tm0 = TriangleMesh::from_soup(&soup).unwrap();
    let boundary: Vec<bool> = (0..n)
        .map(|v| tm0.mesh.is_boundary_vertex(VertexId(v as u32)))
        .collect();
    for (v, p) in soup.positions.iter_mut().enumerate() {
        if !boundary[v] {
            p[0] += 0.4 * rng.next_f64();
            p[1] += 0.4 * rng.next_f64();
        }
    }
    let tm = TriangleMesh::from_soup(&soup).unwrap();
    let g = tm.geometry().unwrap();
    let f = |p: [f64; 3]| 2.0 * p[0] - 0.7 * p[1] + 0.3;
    let fixed: Vec<VertexId> = (0..n as u32)
        .filter(|&v| boundary[v as usize])
        .map(VertexId)
        .collect();
    let values: Vec<f64> = fixed.iter().map(|v| f(tm.positions[v.idx()])).collect();
    let u = harmonic(&g, &fixed, &values, 1).unwrap();
    for (v, x) in u.iter().enumerate() {
        assert!((x - f(tm.positions[v])).abs() < 1e-12, "vertex {v}: {x}");
    }
}

/// The solution minimizes the energy among functions with the same fixed values: any
/// perturbation of the free values raises `uᵀ Q u` (tested for k = 1 through the Laplacian).
#[test]
fn harmonic_minimizes_the_dirichlet_energy() {
    let m = data_mesh("patch_holes.ply");
    let g = m.geometry().unwrap();
    let h = Harmonic::new(&g, &[VertexId(1), VertexId(2), VertexId(30)], 1).unwrap();
    let u = h.solve(&[0.0, 1.0, -2.0]).unwrap();
    let l = g.cotan_laplacian();
    let clean = |x: &[f64]| -> Vec<f64> {
        x.iter()
            .map(|v| if v.is_nan() { 0.0 } else { *v })
            .collect()
    };
    let e0 = l.quadratic_form(&clean(&u));
    let mut rng = Rng(5);
    for _ in 0..10 {
        let mut w = clean(&u);
        for (v, x) in w.iter_mut().enumerate() {
            if ![1, 2, 30].contains(&v) {
                *x += 1e-3 * rng.next_f64();
            }
        }
        assert!(l.quadratic_form(&w) > e0);
    }
    // Fixed values come back exactly.
    assert_eq!((u[1], u[2], u[30]), (0.0, 1.0, -2.0));
}

#[test]
fn bad_requests_are_errors() {
    let m = data_mesh("spot.obj");
    let g = m.geometry().unwrap();
    let reason = |e: Error| match e {
        Error::HarmonicInput { reason } => reason,
        e => panic!("{e}"),
    };
    assert!(reason(Harmonic::new(&g, &[VertexId(0)], 0).unwrap_err()).contains("order 0"));
    assert!(reason(Harmonic::new(&g, &[VertexId(0)], 4).unwrap_err()).contains("order 4"));
    assert!(reason(Harmonic::new(&g, &[], 1).unwrap_err()).contains("no fixed vertex"));
    assert!(
        reason(Harmonic::new(&g, &[VertexId(3), VertexId(3)], 1).unwrap_err()).contains("twice")
    );
    assert_eq!(
        Harmonic::new(&g, &[VertexId(9999)], 1).unwrap_err(),
        Error::SourceOutOfRange {
            vertex: 9999,
            n_vertices: 2930
        }
    );
    let h = Harmonic::new(&g, &[VertexId(0), VertexId(7)], 2).unwrap();
    assert!(matches!(h.solve(&[1.0]), Err(Error::FieldSize { .. })));
    assert!(reason(h.solve(&[1.0, f64::NAN]).unwrap_err()).contains("not finite"));
    // Two triangles apart: the second component has nothing fixed.
    let p = vec![
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [5.0, 0.0, 0.0],
        [6.0, 0.0, 0.0],
        [5.0, 1.0, 0.0],
    ];
    let two =
        TriangleMesh::from_soup(&PolygonSoup::from_triangles(p, &[[0, 1, 2], [3, 4, 5]])).unwrap();
    let g2 = two.geometry().unwrap();
    let e = reason(Harmonic::new(&g2, &[VertexId(1)], 1).unwrap_err());
    assert!(e.contains("component of vertex 3"), "{e}");
    let u = harmonic(&g2, &[VertexId(1), VertexId(4)], &[2.0, 5.0], 1).unwrap();
    assert_eq!(u, vec![2.0, 2.0, 2.0, 5.0, 5.0, 5.0]);
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(48))]
    /// Random fixed sets on a perturbed torus and on patch_holes (boundary, unreferenced
    /// vertices), any order: either an error naming the problem, or finite values
    /// everywhere but the vertices in no face, the given values at the fixed ones, and
    /// (k = 1) a maximum principle: free values between the fixed extremes on a Delaunay
    /// grid.
    #[test]
    fn any_fixed_set_gives_an_error_or_finite_values(
        picks in proptest::collection::vec(0usize..400, 1..12),
        k in 1u32..=3,
        seed in 1u64..,
    ) {
        let mut rng = Rng(seed);
        for m in [TriangleMesh::from_soup(&egregium_testkit::torus(14, 9)).unwrap(), data_mesh("patch_holes.ply")] {
            let g = m.geometry().unwrap();
            let n = m.positions.len();
            let mut fixed: Vec<VertexId> = picks.iter().map(|&p| VertexId((p % n) as u32)).collect();
            fixed.sort();
            fixed.dedup();
            let values: Vec<f64> = fixed.iter().map(|_| rng.next_f64()).collect();
            match harmonic(&g, &fixed, &values, k) {
                Err(Error::HarmonicInput { reason }) => {
                    proptest::prop_assert!(reason.contains("no fixed vertex"), "{}", reason);
                }
                Err(e) => proptest::prop_assert!(false, "{}", e),
                Ok(u) => {
                    let (lo, hi) = values.iter().fold((f64::MAX, f64::MIN), |(a, b), &x| (a.min(x), b.max(x)));
                    for (v, x) in u.iter().enumerate() {
                        let isolated = g.cotan_laplacian().row(v).1.iter().all(|&w| w == 0.0);
                        proptest::prop_assert_eq!(x.is_nan(), isolated && !fixed.contains(&VertexId(v as u32)));
                        if k == 1 && n > 100 && !x.is_nan() {
                            proptest::prop_assert!(*x >= lo - 1e-9 && *x <= hi + 1e-9, "{} not in [{}, {}]", x, lo, hi);
                        }
                    }
                    for (v, x) in fixed.iter().zip(&values) {
                        proptest::prop_assert_eq!(u[v.idx()], *x);
                    }
                }
            }
        }
    }
}
