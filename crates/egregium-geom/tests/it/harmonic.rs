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
            assert_eq!(u.len(), m.positions.len());
            let mut worst = 0.0f64;
            for r in &rows {
                let (v, want) = (r[0] as usize, r[2 + k as usize]);
                if want.is_nan() {
                    assert!(u[v].is_nan(), "{mesh} k={k}: vertex {v} is unreferenced");
                    continue;
                }
                // `f64::max` drops a NaN argument: a NaN of ours must fail here.
                assert!(u[v].is_finite(), "{mesh} k={k}: vertex {v}: {}", u[v]);
                worst = worst.max((u[v] - want).abs());
            }
            eprintln!(
                "{mesh} k={k}: worst |ours − libigl| = {:.1e} of max |u|",
                worst / scale
            );
            // Both sides round at ε·cond(Q), and cond(Q) grows like cond(L)^k. Measured
            // worst (spot): 4.1e-15, 3.7e-13, 2.2e-10 for k = 1, 2, 3 (patch_holes ≤ 1.4e-15);
            // 5× that.
            let tol = [2e-14, 2e-12, 1.1e-9][k as usize - 1];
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
            p[0] += 0.4 * rng.range(-1.0, 1.0);
            p[1] += 0.4 * rng.range(-1.0, 1.0);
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
        // |f| ≤ 28 on the grid; measured worst 3.9e-14 (1.4e-15 of |f|): 5× that.
        assert!((x - f(tm.positions[v])).abs() < 2e-13, "vertex {v}: {x}");
    }
}

/// The solution minimizes the energy among functions with the same fixed values: any
/// perturbation of the free values raises `uᵀ Q u`, for `Q = L`, `L M⁻¹ L` and
/// `(L M⁻¹)² L` (evaluated as `uᵀ L u`, `|L u|²_M⁻¹` and `wᵀ L w` with `w = M⁻¹ L u`).
#[test]
fn harmonic_minimizes_the_dirichlet_energy() {
    let m = data_mesh("patch_holes.ply");
    let g = m.geometry().unwrap();
    let l = g.cotan_laplacian();
    let mass = g.vertex_areas(egregium_geom::MassKind::MixedVoronoi);
    // Vertices in no face have no energy (L row and mass 0): they are NaN in `u`.
    let energy = |x: &[f64], k: u32| -> f64 {
        let x: Vec<f64> = x
            .iter()
            .map(|v| if v.is_nan() { 0.0 } else { *v })
            .collect();
        if k == 1 {
            return l.quadratic_form(&x);
        }
        let w: Vec<f64> = l
            .matvec(&x)
            .iter()
            .zip(mass.iter())
            .map(|(y, a)| if *a > 0.0 { y / a } else { 0.0 })
            .collect();
        if k == 2 {
            w.iter().zip(mass.iter()).map(|(y, a)| y * y * a).sum()
        } else {
            l.quadratic_form(&w)
        }
    };
    let fixed = [1usize, 2, 30];
    for k in 1..=3 {
        let h = Harmonic::new(&g, &fixed.map(|v| VertexId(v as u32)), k).unwrap();
        let u = h.solve(&[0.0, 1.0, -2.0]).unwrap();
        let e0 = energy(&u, k);
        let mut rng = Rng(5);
        for _ in 0..10 {
            let mut w = u.clone();
            for (v, x) in w.iter_mut().enumerate() {
                if !fixed.contains(&v) {
                    *x += 1e-3 * rng.range(-1.0, 1.0);
                }
            }
            assert!(energy(&w, k) > e0, "k={k}");
        }
        // Fixed values come back exactly.
        assert_eq!((u[1], u[2], u[30]), (0.0, 1.0, -2.0));
    }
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
        reason(Harmonic::new(&g, &[VertexId(9999)], 1).unwrap_err()),
        "fixed vertex 9999 is out of range: the mesh has 2930 vertices"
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

/// A vertex only in degenerate faces (collinear, or with a repeated point) has no
/// Laplacian entry and, for k ≥ 2, no mass: NaN for every order, not an error.
#[test]
fn vertices_only_in_degenerate_faces_are_nan() {
    for far in [[2.0, 0.0, 0.0], [1.0, 0.0, 0.0]] {
        let p = vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], far];
        let m = TriangleMesh::from_soup(&PolygonSoup::from_triangles(p, &[[0, 1, 2], [0, 3, 1]]))
            .unwrap();
        let g = m.geometry().unwrap();
        for k in 1..=3 {
            let u = harmonic(&g, &[VertexId(0), VertexId(2)], &[0.0, 1.0], k).unwrap();
            assert!(u[3].is_nan() && u[1].is_finite(), "k={k}: {u:?}");
            if k == 1 {
                // The right angle at vertex 0 gives edge 1–2 no weight: u1 = u0.
                assert!(u[1].abs() < 1e-15, "{}", u[1]);
            }
        }
    }
}

/// A non-manifold vertex is one vertex of the file (its fans are joined, as in libigl);
/// in the split space (`Geometry::split`) it is one vertex per fan, and fixing the input
/// vertex fixes its first fan only (as documented on `Harmonic::new`).
#[test]
fn split_fans_are_vertices_of_their_own_only_when_split() {
    // Two triangles touching at vertex 0 (a bowtie): its second fan becomes vertex 5.
    let p = vec![
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [1.0, 1.0, 0.0],
        [-1.0, 0.0, 0.0],
        [-1.0, -1.0, 0.0],
    ];
    let m =
        TriangleMesh::from_soup(&PolygonSoup::from_triangles(p, &[[0, 1, 2], [0, 3, 4]])).unwrap();
    assert_eq!((m.n_input_vertices(), m.mesh.n_vertices()), (5, 6));
    let file = m.geometry().unwrap();
    // File vertices: vertex 0 anchors both triangles.
    let u = harmonic(&file, &[VertexId(0), VertexId(1)], &[0.0, 1.0], 1).unwrap();
    assert_eq!(u.len(), 5);
    for v in [3, 4] {
        assert!(u[v].abs() < 1e-15, "vertex {v}: {}", u[v]);
    }
    let g = file.split();
    let e = harmonic(g, &[VertexId(0), VertexId(1)], &[0.0, 1.0], 1).unwrap_err();
    assert!(matches!(e, Error::HarmonicInput { ref reason } if reason.contains("vertex 3")));
    // Fixing vertex 3 anchors the second fan, whose copy of vertex 0 takes its value.
    let u = harmonic(
        g,
        &[VertexId(0), VertexId(1), VertexId(3)],
        &[0.0, 1.0, 2.0],
        1,
    )
    .unwrap();
    assert_eq!(u.len(), 6);
    assert_eq!((u[0], u[1], u[3]), (0.0, 1.0, 2.0));
    for v in [2, 4, 5] {
        let want = if v == 2 { 1.0 } else { 2.0 };
        assert!((u[v] - want).abs() < 1e-15, "vertex {v}: {}", u[v]);
    }
    // Fixing both fans of vertex 0 gives it one value.
    let u = harmonic(
        g,
        &[VertexId(0), VertexId(5), VertexId(3)],
        &[0.0, 0.0, 2.0],
        1,
    )
    .unwrap();
    assert_eq!((u[0], u[5]), (0.0, 0.0));
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(48))]
    /// Random fixed sets on a torus and on patch_holes (boundary, unreferenced
    /// vertices), any order: either an error naming the problem, or finite values
    /// everywhere but the vertices in no face, the given values at the fixed ones, and
    /// (k = 1) a maximum principle: free values between the fixed extremes on the torus,
    /// whose cotangent weights are all ≥ 0 (to rounding: the most negative is −2.6e-16).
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
            let values: Vec<f64> = fixed.iter().map(|_| rng.range(-1.0, 1.0)).collect();
            let result = harmonic(&g, &fixed, &values, k);
            if let Ok(u) = &result {
                proptest::prop_assert_eq!(u.len(), n);
            }
            match result {
                Err(Error::HarmonicInput { reason }) => {
                    proptest::prop_assert!(reason.contains("no fixed vertex"), "{}", reason);
                }
                Err(e) => proptest::prop_assert!(false, "{}", e),
                Ok(u) => {
                    let (lo, hi) = values.iter().fold((f64::MAX, f64::MIN), |(a, b), &x| (a.min(x), b.max(x)));
                    // Values in [−1, 1); the overshoot measured over several runs is at
                    // most 1.1e-14 (rounding, and weights of −2.6e-16): 100× that.
                    for (v, x) in u.iter().enumerate() {
                        let isolated = g.cotan_laplacian().row(v).1.iter().all(|&w| w == 0.0);
                        proptest::prop_assert_eq!(x.is_nan(), isolated && !fixed.contains(&VertexId(v as u32)));
                        if k == 1 && n > 100 && !x.is_nan() {
                            proptest::prop_assert!(*x >= lo - 1e-12 && *x <= hi + 1e-12, "{} not in [{}, {}]", x, lo, hi);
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
