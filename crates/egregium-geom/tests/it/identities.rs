//! Operator identities: L·1 = 0, symmetry, PSD, Σ M = area, Gauss–Bonnet, exact cotangent
//! values on meshes whose angles are known.

use std::f64::consts::{PI, TAU};

use egregium_geom::curvature::{self, euler_characteristic_of_faces, total_angle_defect};
use egregium_geom::{
    MassKind, NormalWeighting, TriangleMesh, VertexSpace, full_mass_matrix, uniform_laplacian,
};
use egregium_testkit::{cube_quads, grid, icosphere, octahedron, torus};

use crate::{Rng, data_mesh, reference_rows};

/// The closed meshes of `tests/data` and the procedural ones, with their χ.
fn closed_meshes() -> Vec<(&'static str, TriangleMesh, i64)> {
    vec![
        ("spot.obj", data_mesh("spot.obj"), 2),
        ("fertility.off", data_mesh("fertility.off"), -6),
        ("torus_binary.stl", data_mesh("torus_binary.stl"), 0),
        ("spot_quad.obj", data_mesh("spot_quad.obj"), 2),
        ("icosphere(3)", tm(&icosphere(3, 1.0)), 2),
        ("torus(20,10)", tm(&torus(20, 10)), 0),
        ("cube", tm(&cube_quads()), 2),
    ]
}

fn tm(s: &egregium_core::PolygonSoup) -> TriangleMesh {
    TriangleMesh::from_soup(s).unwrap()
}

#[test]
fn laplacian_kills_constants_and_is_symmetric() {
    for (name, m, _) in closed_meshes() {
        let g = m.geometry().unwrap();
        let l = g.cotan_laplacian();
        // Each row sum is computed as −Σ of the off-diagonal entries, so it is zero up to the
        // rounding of a sum of ~7 terms of size max|L_ij|: a few ulps of the largest entry.
        let scale = l.val().iter().fold(0.0f64, |a, v| a.max(v.abs()));
        let r = l.matvec(&vec![1.0; l.n()]);
        let worst = r.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        assert!(
            worst <= 16.0 * f64::EPSILON * scale,
            "{name}: L·1 = {worst}"
        );
        // Both entries of an edge come from the same weight: exactly symmetric.
        assert_eq!(l.max_asymmetry(), 0.0, "{name}");
        let u = uniform_laplacian(&m.mesh, VertexSpace::Split);
        assert!(u.matvec(&vec![1.0; u.n()]).iter().all(|&x| x == 0.0));
        assert_eq!(u.max_asymmetry(), 0.0);
    }
}

#[test]
fn mass_sums_to_the_surface_area() {
    for (name, m, _) in closed_meshes() {
        let g = m.geometry().unwrap();
        let area = g.surface_area();
        for kind in [MassKind::Barycentric, MassKind::MixedVoronoi] {
            let s: f64 = g.vertex_areas(kind).iter().sum();
            // Two different summation orders of F positive terms: relative rounding ~F·ε at
            // worst; 1e-12 is far above that for these sizes and far below any real error.
            assert!(
                (s - area).abs() <= 1e-12 * area,
                "{name} {kind:?}: {s} vs {area}"
            );
            assert!(g.vertex_areas(kind).iter().all(|&a| a > 0.0), "{name}");
        }
    }
}

#[test]
fn gauss_bonnet_on_closed_meshes() {
    for (name, m, chi) in closed_meshes() {
        let g = m.geometry().unwrap();
        assert_eq!(euler_characteristic_of_faces(&g), chi, "{name}");
        let total = total_angle_defect(&g);
        // The tolerance: 1e-9 (the sum of 3F angles, each correct to an ulp).
        assert!(
            (total - TAU * chi as f64).abs() <= 1e-9,
            "{name}: Σ defect = {total}, 2πχ = {}",
            TAU * chi as f64
        );
    }
}

#[test]
fn gauss_bonnet_with_boundary() {
    // π − Σθ at boundary vertices: the discrete Gauss–Bonnet theorem with the boundary's
    // turning angles, Σ = 2πχ.
    for (s, chi) in [(grid(5, 3), 1), (grid(1, 1), 1)] {
        let m = TriangleMesh::from_soup(&s).unwrap();
        let g = m.geometry().unwrap();
        assert_eq!(euler_characteristic_of_faces(&g), chi);
        assert!((total_angle_defect(&g) - TAU * chi as f64).abs() < 1e-12);
    }
    let m = data_mesh("patch_holes.ply");
    let g = m.geometry().unwrap();
    let chi = euler_characteristic_of_faces(&g) as f64;
    assert!((total_angle_defect(&g) - TAU * chi).abs() < 1e-9);
}

#[test]
fn psd_on_delaunay_meshes() {
    // Icosphere (all angles acute) and the right-angled grid are Delaunay: every cotangent
    // weight is ≥ 0, so xᵀLx = Σ w_ij (x_i − x_j)² ≥ 0. A random x must give ≥ 0 up to the
    // rounding of the sum (relative 1e-12 of Σ|L_ij||x_i||x_j|).
    for s in [icosphere(3, 1.0), grid(8, 5)] {
        let m = TriangleMesh::from_soup(&s).unwrap();
        let g = m.geometry().unwrap();
        let l = g.cotan_laplacian();
        assert!(g.edge_cotan_weights().iter().all(|&w| w >= -1e-15));
        let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
        for _ in 0..20 {
            let x: Vec<f64> = (0..l.n()).map(|_| rng.range(-1.0, 1.0)).collect();
            let q = l.quadratic_form(&x);
            assert!(q >= -1e-12 * l.abs_sum(), "xᵀLx = {q}");
            assert!(q > 0.0, "a non-constant x has positive energy");
        }
    }
}

#[test]
fn cotangent_values_on_the_grid() {
    // Unit squares split along the diagonal: right isosceles triangles. Axis edges see two
    // 45° angles (w = ½(1 + 1) = 1, boundary: ½), diagonals see two right angles (w = 0).
    let m = TriangleMesh::from_soup(&grid(3, 3)).unwrap();
    let g = m.geometry().unwrap();
    let l = g.cotan_laplacian();
    let id = |i: usize, j: usize| j * 4 + i;
    // Interior vertex (1, 1): neighbours (0,1), (2,1), (1,0), (1,2) at −1, diagonals 0.
    let v = id(1, 1);
    assert_eq!(l.get(v, v), 4.0);
    for u in [id(0, 1), id(2, 1), id(1, 0), id(1, 2)] {
        assert!((l.get(v, u) + 1.0).abs() < 1e-15);
    }
    assert!(l.get(v, id(2, 2)).abs() < 1e-15);
    assert!(l.get(v, id(0, 0)).abs() < 1e-15);
    // Boundary edge (0,0)–(1,0): one 45° angle, w = ½.
    assert!((l.get(id(0, 0), id(1, 0)) + 0.5).abs() < 1e-15);
    // Corner angles: 90° at the right-angle corner, 45° at the others.
    for a in g.corner_angles() {
        let mut s = *a;
        s.sort_by(f64::total_cmp);
        assert!((s[0] - PI / 4.0).abs() < 1e-15 && (s[2] - PI / 2.0).abs() < 1e-15);
    }
    // Mixed Voronoi area of an interior vertex of a unit grid is 1 (right triangles: the
    // obtuse rule is not triggered, the Voronoi cell is the unit square around it).
    let a = g.vertex_areas(MassKind::MixedVoronoi);
    assert!((a[v] - 1.0).abs() < 1e-15);
    // Barycentric: six triangles of area ½ around (1,1), a third each.
    assert!((g.vertex_areas(MassKind::Barycentric)[v] - 1.0).abs() < 1e-15);
}

#[test]
fn cotangent_values_on_the_octahedron_and_cube() {
    // Equilateral faces: every edge sees two 60° angles, w = cot 60° = 1/√3.
    let m = TriangleMesh::from_soup(&octahedron()).unwrap();
    let g = m.geometry().unwrap();
    for &w in g.edge_cotan_weights() {
        assert!((w - 1.0 / 3f64.sqrt()).abs() < 1e-15);
    }
    assert_eq!(g.cotan_laplacian().count_nonzeros(), 6 + 2 * 12);
    // Every vertex normal of the octahedron is its position (symmetry), for all weightings.
    for wt in [
        NormalWeighting::Uniform,
        NormalWeighting::Area,
        NormalWeighting::Angle,
    ] {
        let n = g.vertex_normals(wt);
        assert!(n.undefined.is_empty());
        for (a, b) in n.normals.iter().zip(g.positions()) {
            assert!((0..3).all(|k| (a[k] - b[k]).abs() < 1e-15), "{wt:?}");
        }
    }
    // Fan-triangulated unit cube: 12 right isosceles triangles; the face diagonals see two
    // right angles (w = 0), cube edges see two 45° angles (w = 1).
    let m = TriangleMesh::from_soup(&cube_quads()).unwrap();
    assert_eq!(m.mesh.n_faces(), 12);
    assert_eq!(m.triangle_polygon, vec![0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 5, 5]);
    let g = m.geometry().unwrap();
    let mut ones = 0;
    for (e, &w) in g.edge_cotan_weights().iter().enumerate() {
        let [a, b] = m.mesh.edge_vertices(egregium_core::EdgeId(e as u32));
        let d = g.positions()[a.idx()]
            .iter()
            .zip(&g.positions()[b.idx()])
            .filter(|(x, y)| x != y)
            .count();
        if d == 1 {
            assert!((w - 1.0).abs() < 1e-15);
            ones += 1;
        } else {
            assert!(w.abs() < 1e-15);
        }
    }
    assert_eq!(ones, 12);
    // Each cube corner has three right angles: defect 2π − 3π/2 = π/2.
    let d = curvature::angle_defects(&g);
    assert!(d.iter().all(|x| (x - PI / 2.0).abs() < 1e-14));
}

#[test]
fn uniform_laplacian_is_the_graph_laplacian() {
    let m = TriangleMesh::from_soup(&torus(6, 5)).unwrap();
    let u = uniform_laplacian(&m.mesh, VertexSpace::Split);
    for v in m.mesh.vertices() {
        assert_eq!(u.get(v.idx(), v.idx()), m.mesh.valence(v) as f64);
        for w in m.mesh.vertex_vertices(v) {
            assert_eq!(u.get(v.idx(), w.idx()), -1.0);
        }
    }
    assert_eq!(u.nnz(), m.mesh.n_vertices() + 2 * m.mesh.n_edges());
}

#[test]
fn lazy_caches_return_the_same_values() {
    // A cache can go wrong by serving one kind's value for another (a shared slot, a value
    // filled for the wrong kind) or by depending on what was filled before. So every kind
    // is asked for on one Geometry after the others were filled, compared with the free
    // function on a fresh Geometry, and the kinds must differ from each other on spot (else
    // a shared slot would go unseen).
    let m = data_mesh("spot.obj");
    let fresh = || m.geometry().unwrap();
    let g = m.geometry().unwrap();
    let weightings = [
        NormalWeighting::Uniform,
        NormalWeighting::Area,
        NormalWeighting::Angle,
    ];
    for w in weightings {
        g.vertex_normals(w);
    }
    let mut normals = Vec::new();
    for w in weightings.into_iter().rev() {
        let cached = g.vertex_normals(w);
        assert_eq!(*cached, egregium_geom::vertex_normals(&fresh(), w), "{w:?}");
        assert!(
            std::ptr::eq(cached, g.vertex_normals(w)),
            "{w:?}: filled once"
        );
        normals.push(cached);
    }
    for (i, j) in [(0, 1), (1, 2), (0, 2)] {
        assert_ne!(
            normals[i], normals[j],
            "weightings {i} and {j} give the same normals"
        );
    }
    let kinds = [MassKind::Barycentric, MassKind::MixedVoronoi];
    for k in kinds {
        g.vertex_areas(k);
    }
    for k in kinds.into_iter().rev() {
        assert_eq!(
            g.vertex_areas(k),
            egregium_geom::vertex_areas(&fresh(), k),
            "{k:?}"
        );
    }
    assert_ne!(
        g.vertex_areas(MassKind::Barycentric),
        g.vertex_areas(MassKind::MixedVoronoi)
    );
    // Filled after the cotangents and the areas above: the same matrix as from scratch.
    let l = g.cotan_laplacian();
    assert!(std::ptr::eq(l, g.cotan_laplacian()), "filled once");
    assert_eq!(*l, egregium_geom::cotan_laplacian(&fresh()));
    // Edge lengths against the faces' sides from the positions: spot is closed, so every
    // edge is a side of two faces. Sums of ~9000 lengths of ~0.05 in another order: 1e-13.
    let el = g.edge_lengths();
    assert_eq!(el.len(), m.mesh.n_edges());
    assert!(el.iter().all(|&l| l > 0.0));
    let p = &m.positions;
    let sides: f64 = g
        .triangles()
        .iter()
        .flat_map(|t| (0..3).map(move |k| (t[k], t[(k + 1) % 3])))
        .map(|(a, b)| {
            egregium_core::vec3::norm(egregium_core::vec3::sub(p[a as usize], p[b as usize]))
        })
        .sum();
    // The total (~420) is far from zero: no absolute floor.
    egregium_testkit::assert_close!(el.iter().sum::<f64>(), sides / 2.0, rel = 1e-13, abs = 0.0);
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(64))]
    /// Random perturbations of a torus (any angles, obtuse ones included): the identities
    /// that do not depend on the mesh quality hold exactly (up to rounding).
    #[test]
    fn identities_hold_on_perturbed_tori(seed in 1u64.., amp in 0.0f64..0.4) {
        let mut s = torus(9, 7);
        let mut rng = Rng(seed);
        for p in s.positions.iter_mut() {
            for c in p.iter_mut() {
                *c += amp * rng.range(-1.0, 1.0);
            }
        }
        let m = TriangleMesh::from_soup(&s).unwrap();
        let g = m.geometry().unwrap();
        let l = g.cotan_laplacian();
        let scale = l.val().iter().fold(0.0f64, |a, v| a.max(v.abs()));
        for r in l.matvec(&vec![1.0; l.n()]) {
            proptest::prop_assert!(r.abs() <= 16.0 * f64::EPSILON * scale);
        }
        proptest::prop_assert_eq!(l.max_asymmetry(), 0.0);
        let area = g.surface_area();
        for kind in [MassKind::Barycentric, MassKind::MixedVoronoi] {
            let s: f64 = g.vertex_areas(kind).iter().sum();
            proptest::prop_assert!((s - area).abs() <= 1e-12 * area);
            proptest::prop_assert!(g.vertex_areas(kind).iter().all(|&a| a >= 0.0));
        }
        proptest::prop_assert!(total_angle_defect(&g).abs() <= 1e-10);
    }
}

#[test]
fn dihedral_angles_of_the_octahedron_and_grid() {
    // Octahedron: the normals of adjacent faces make the angle arccos(1/3); every edge is
    // convex, so positive.
    let m = TriangleMesh::from_soup(&octahedron()).unwrap();
    let g = m.geometry().unwrap();
    for d in g.dihedral_angles() {
        let d = d.expect("closed mesh");
        assert!((d - (1.0f64 / 3.0).acos()).abs() < 1e-15, "{d}");
    }
    // Flipped winding: the same angles, negative (the surface now bends towards its normals).
    let mut s = octahedron();
    for w in s.offsets.windows(2) {
        s.indices[w[0] as usize..w[1] as usize].reverse();
    }
    let mf = TriangleMesh::from_soup(&s).unwrap();
    for d in mf.geometry().unwrap().dihedral_angles() {
        assert!((d.unwrap() + (1.0f64 / 3.0).acos()).abs() < 1e-15);
    }
    // A flat grid: 0 inside, None on the boundary.
    let m = TriangleMesh::from_soup(&grid(3, 2)).unwrap();
    let g = m.geometry().unwrap();
    for (e, d) in g.dihedral_angles().into_iter().enumerate() {
        let boundary = m.mesh.is_boundary_edge(egregium_core::EdgeId(e as u32));
        assert_eq!(d.is_none(), boundary);
        if let Some(d) = d {
            assert_eq!(d, 0.0);
        }
    }
}

/// The full mass matrix: symmetric, rows summing to the barycentric areas, positive
/// definite on random vectors, and libigl's `massmatrix(V, F, FULL)` entry for entry on a
/// sample of rows (`tests/data/reference/geom/full_mass_<mesh>.csv`).
#[test]
fn full_mass_matrix_identities_and_libigl() {
    for (name, m, _) in closed_meshes() {
        let g = m.geometry().unwrap();
        let mm = full_mass_matrix(&g);
        assert_eq!(mm.max_asymmetry(), 0.0, "{name}");
        let rows = mm.matvec(&vec![1.0; mm.n()]);
        for (r, a) in rows.iter().zip(g.vertex_areas(MassKind::Barycentric)) {
            assert!((r - a).abs() <= 1e-14 * a.max(1e-300), "{name}: {r} vs {a}");
        }
        // Positive definite, with the bound of the element matrices: each face's is
        // A/12 [[2,1,1],[1,2,1],[1,1,2]] with eigenvalues A/12 · (4, 1, 1), so
        // uᵀ M u ≥ Σ_f A_f/12 Σ_{i∈f} u_i² = ¼ Σ_i a_i u_i² (a_i the barycentric area); a
        // mass with a wrong split between diagonal and off-diagonal fails it on some `u`
        // (the alternating vectors below).
        let bary = g.vertex_areas(MassKind::Barycentric);
        let mut rng = Rng(11);
        for t in 0..6 {
            let u: Vec<f64> = (0..mm.n())
                .map(|i| match t {
                    0 => 1.0,
                    1 => {
                        if i % 2 == 0 {
                            1.0
                        } else {
                            -1.0
                        }
                    }
                    _ => rng.range(-1.0, 1.0),
                })
                .collect();
            let bound: f64 = u.iter().zip(bary).map(|(x, a)| 0.25 * a * x * x).sum();
            let q = mm.quadratic_form(&u);
            assert!(
                q >= bound * (1.0 - 1e-12) && q > 0.0,
                "{name}: {q} < {bound}"
            );
        }
    }
    for mesh in ["spot.obj", "fertility.off"] {
        let g = data_mesh(mesh);
        let mm = full_mass_matrix(&g.geometry().unwrap());
        let stem = mesh.rsplit_once('.').unwrap().0;
        let mut n = 0;
        for x in reference_rows(&format!("full_mass_{stem}.csv")) {
            let (i, j) = (x[0] as usize, x[1] as usize);
            let ours = mm.get(i, j);
            assert!(
                (ours - x[2]).abs() <= 1e-15 * x[2].abs(),
                "{mesh} ({i}, {j}): {ours} vs {}",
                x[2]
            );
            n += 1;
        }
        // Same pattern: the sampled rows hold no entry libigl lacks.
        let ref_rows: std::collections::BTreeSet<usize> =
            reference_rows(&format!("full_mass_{stem}.csv"))
                .iter()
                .map(|x| x[0] as usize)
                .collect();
        let ours: usize = ref_rows.iter().map(|&i| mm.row(i).0.len()).sum();
        assert_eq!(ours, n, "{mesh}");
    }
}

/// `uᵀ M u = ∫ u²` is exact on the piecewise-linear interpolant, so on icospheres it
/// converges to the sphere's `∫ x² dA = 4π r⁴ / 3` at second order in the edge length.
#[test]
fn full_mass_integrates_squares_at_second_order() {
    let r = 1.5f64;
    let exact = 4.0 * PI * r.powi(4) / 3.0;
    let errors: Vec<f64> = (2..=5)
        .map(|level| {
            let m = tm(&icosphere(level, r));
            let mm = full_mass_matrix(&m.geometry().unwrap());
            let x: Vec<f64> = m.positions.iter().map(|p| p[0]).collect();
            (mm.quadratic_form(&x) - exact).abs() / exact
        })
        .collect();
    eprintln!("relative errors of ∫x²: {errors:?}");
    for w in errors.windows(2) {
        let rate = (w[0] / w[1]).log2();
        assert!((1.9..2.1).contains(&rate), "{errors:?}: rate {rate}");
    }
}
