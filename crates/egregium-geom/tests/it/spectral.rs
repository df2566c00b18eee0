//! The Laplace spectrum and the robust Laplacian: analytic spectra (sphere, rectangle),
//! operator identities, and agreement with scipy / robust-laplacian (the peers' values,
//! shipped in `tests/data/reference/geom`).

use std::f64::consts::PI;

use egregium_core::PolygonSoup;
use egregium_geom::robust::robust_laplacian_soup;
use egregium_geom::{
    Error, MassKind, Multiplicities, RobustOptions, SparseMatrix, Spectrum, SpectrumOptions,
    TriangleMesh, full_mass_matrix, mass_matrix, spectrum,
};
use serde_json::Value;

use crate::read;

fn reference(file: &str) -> Value {
    let p = egregium_testkit::repo_root()
        .join("tests/data/reference/geom")
        .join(file);
    serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
}

fn values(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

/// Cotangent Laplacian and mass of a soup.
fn cotan(soup: &PolygonSoup, kind: MassKind) -> (SparseMatrix, SparseMatrix) {
    let tm = TriangleMesh::from_soup(soup).unwrap();
    let g = tm.geometry().unwrap();
    (g.cotan_laplacian().clone(), mass_matrix(&g, kind))
}

/// Checks `ΦᵀMΦ = I` and the residuals `‖Lφ − λMφ‖_{M⁻¹}`.
///
/// Bound: the solver stops when `‖Op x − θx‖_M ≤ tol·θ` for `Op = (L − σM)⁻¹M`, and then
/// `‖Lx − λMx‖_{M⁻¹} ≤ tol·(λ_max − σ)`, with `λ_max ≤ 2 max_i L_ii/M_ii` (Gershgorin, all
/// off-diagonal entries ≤ 0 in row i summing to −L_ii). Ten times that, for rounding.
fn check_pairs(l: &SparseMatrix, m: &SparseMatrix, s: &Spectrum) {
    let mass = m.diagonal();
    let lmax = l
        .diagonal()
        .iter()
        .zip(&mass)
        .filter(|(_, w)| **w > 0.0)
        .map(|(d, w)| 2.0 * d.abs() / w)
        .fold(0.0, f64::max);
    let bound = 10.0 * SpectrumOptions::default().tolerance * lmax;
    for (i, (li, xi)) in s.values.iter().zip(&s.vectors).enumerate() {
        let mx = m.matvec(xi);
        let lx = l.matvec(xi);
        let r: f64 = lx
            .iter()
            .zip(&mx)
            .zip(&mass)
            .filter(|(_, w)| **w > 0.0)
            .map(|((a, b), w)| (a - li * b).powi(2) / w)
            .sum::<f64>()
            .sqrt();
        assert!(r <= bound, "pair {i}: residual {r} > {bound} (λ = {li})");
        for (j, xj) in s.vectors.iter().enumerate() {
            let g: f64 = xj.iter().zip(&mx).map(|(a, b)| a * b).sum();
            let want = if i == j { 1.0 } else { 0.0 };
            assert!((g - want).abs() < 1e-9, "Φᵀ M Φ [{i}][{j}] = {g}");
        }
    }
}

/// `ours` against `theirs` to 1e-6 relative; eigenvalues below 1e-9 of the largest count as
/// zero (the peers' are ±1e-12 rounding) and must be zero to 1e-9 of the largest.
fn assert_spectra_match(what: &str, ours: &[f64], theirs: &[f64]) {
    assert_eq!(ours.len(), theirs.len(), "{what}");
    let top = theirs.iter().fold(0.0f64, |a, b| a.max(b.abs()));
    for (i, (a, b)) in ours.iter().zip(theirs).enumerate() {
        if b.abs() <= 1e-9 * top {
            assert!(a.abs() <= 1e-9 * top, "{what} λ{i}: {a} should be 0");
        } else {
            let rel = (a - b).abs() / b.abs();
            assert!(rel <= 1e-6, "{what} λ{i}: {a} vs {b} (rel {rel:e})");
        }
    }
}

#[test]
fn unit_sphere_spectrum_converges_at_second_order() {
    // λ = l(l+1) with multiplicity 2l+1: 0; 2 ×3; 6 ×5 — the first nine.
    let exact = [0.0, 2.0, 2.0, 2.0, 6.0, 6.0, 6.0, 6.0, 6.0];
    let mut errors = Vec::new();
    for level in 2..=4 {
        let soup = egregium_testkit::icosphere(level, 1.0);
        let (l, m) = cotan(&soup, MassKind::MixedVoronoi);
        let s = spectrum(&l, &m, 9, &SpectrumOptions::default()).unwrap();
        check_pairs(&l, &m, &s);
        assert!(s.values[0].abs() < 1e-10, "{}", s.values[0]);
        errors.push(max_error(&s.values, &exact));
    }
    assert_second_order(&errors);
    // Level 4 (2562 vertices): 0.14 % relative error measured; 0.3 % bounds it with margin.
    assert!(errors[2] < 3e-3, "{errors:?}");
}

/// Sizes of the runs of equal values in ascending `values`: equal means within 1e-9
/// relative (the solver's eigenvalues are accurate to ~1e-14, and the icosphere's distinct
/// ones near 19.5 are 1.5e-3 apart).
fn multiplicities(values: &[f64]) -> Vec<usize> {
    let mut sizes = vec![1];
    for w in values.windows(2) {
        if (w[1] - w[0]).abs() <= 1e-9 * w[1].abs() {
            *sizes.last_mut().unwrap() += 1;
        } else {
            sizes.push(1);
        }
    }
    sizes
}

#[test]
fn deflation_finds_the_copies_block_one_misses() {
    // The first 25 of an icosphere: l = 0, 1, 2 (multiplicities 1, 3, 5), l = 3 split by
    // the icosahedral group into 3 + 4, l = 4 into 5 + 4.
    let want = [1, 3, 5, 3, 4, 5, 4];
    let o = SpectrumOptions::default();
    let plain = SpectrumOptions {
        multiplicities: Multiplicities::Block,
        ..o
    };
    let former = SpectrumOptions {
        block_size: 6,
        ..plain
    };
    for level in [2, 3] {
        let (l, m) = cotan(
            &egregium_testkit::icosphere(level, 1.0),
            MassKind::MixedVoronoi,
        );
        // Block 1 alone misses copies of the l = 4 pairs (measured: 3 + 3 instead of 5 + 4).
        let p = spectrum(&l, &m, 25, &plain).unwrap();
        assert_ne!(
            multiplicities(&p.values),
            want,
            "level {level}: {:?}",
            p.values
        );
        let s = spectrum(&l, &m, 25, &o).unwrap();
        check_pairs(&l, &m, &s);
        assert_eq!(
            multiplicities(&s.values),
            want,
            "level {level}: {:?}",
            s.values
        );
        // The former default (block 6, no check) agrees to the eigenvalues' accuracy
        // (~1e-14 relative; 1e-10 for rounding across different bases).
        let r = spectrum(&l, &m, 25, &former).unwrap();
        for (a, b) in s.values.iter().zip(&r.values).skip(1) {
            assert!(
                (a - b).abs() <= 1e-10 * b,
                "{:?} vs {:?}",
                s.values,
                r.values
            );
        }
    }
}

#[test]
fn neumann_rectangle_spectrum() {
    // grid(2n, n) of unit squares: a rectangle 2n × n, λ n² → π²(p²/4 + q²) with Neumann
    // boundary; the first five: (p,q) = (0,0), (1,0), (2,0), (0,1), (1,1).
    let exact: Vec<f64> = [0.0, 0.25, 1.0, 1.0, 1.25]
        .iter()
        .map(|x| x * PI * PI)
        .collect();
    let mut errors = Vec::new();
    for n in [8u32, 16, 32] {
        let (l, m) = cotan(&egregium_testkit::grid(2 * n, n), MassKind::Barycentric);
        let s = spectrum(&l, &m, 5, &SpectrumOptions::default()).unwrap();
        check_pairs(&l, &m, &s);
        let scaled: Vec<f64> = s.values.iter().map(|v| v * f64::from(n * n)).collect();
        errors.push(max_error(&scaled, &exact));
    }
    assert_second_order(&errors);
}

/// Largest error, absolute below 1 and relative above (the exact values span 0 to ~12).
fn max_error(ours: &[f64], exact: &[f64]) -> f64 {
    ours.iter()
        .zip(exact)
        .map(|(a, b)| (a - b).abs() / b.max(1.0))
        .fold(0.0, f64::max)
}

/// Halving h each step: second-order convergence gives slopes log2(e_i / e_{i+1}) ≈ 2.
fn assert_second_order(errors: &[f64]) {
    for w in errors.windows(2) {
        let slope = (w[0] / w[1]).log2();
        assert!(
            (1.8..2.3).contains(&slope),
            "slope {slope}, errors {errors:?}"
        );
    }
}

#[test]
fn every_component_has_its_zero_eigenvalue() {
    // Two unit spheres far apart, and an unreferenced vertex between them.
    let a = egregium_testkit::icosphere(2, 1.0);
    let mut p = a.positions.clone();
    p.extend(a.positions.iter().map(|q| [q[0] + 10.0, q[1], q[2]]));
    p.push([5.0, 0.0, 0.0]);
    let n0 = a.positions.len() as u32;
    let tris: Vec<[u32; 3]> = a
        .polygons()
        .flat_map(|f| [[f[0], f[1], f[2]], [f[0] + n0, f[1] + n0, f[2] + n0]])
        .collect();
    let (l, m) = cotan(
        &PolygonSoup::from_triangles(p, &tris),
        MassKind::MixedVoronoi,
    );
    let s = spectrum(&l, &m, 8, &SpectrumOptions::default()).unwrap();
    assert_eq!(s.n_components, 2);
    check_pairs(&l, &m, &s);
    assert!(
        s.values[..2].iter().all(|v| v.abs() < 1e-10),
        "{:?}",
        s.values
    );
    assert!(
        s.values[2..].iter().all(|v| (v - 2.0).abs() < 0.05),
        "{:?}",
        s.values
    );
    // The unreferenced vertex is in no eigenvector.
    assert!(s.vectors.iter().all(|x| x[2 * n0 as usize] == 0.0));
}

/// With the full (consistent) mass matrix: scipy's `eigsh` on libigl's L and FULL mass
/// (`tests/data/reference/geom/full_mass_eigs_<mesh>.csv`), eigenvectors M-orthonormal; on
/// unit icospheres the eigenvalues lie above l(l+1) (the Rayleigh–Ritz bound of
/// conforming elements, up to the polyhedron's own geometry error) and converge at second
/// order.
#[test]
fn full_mass_spectra_match_scipy_and_converge() {
    let full = |soup: &PolygonSoup| {
        let tm = TriangleMesh::from_soup(soup).unwrap();
        let g = tm.geometry().unwrap();
        (g.cotan_laplacian().clone(), full_mass_matrix(&g))
    };
    for name in ["spot.obj", "fertility.off"] {
        let soup = read(&egregium_testkit::data(name));
        let (l, m) = full(&soup);
        let s = spectrum(&l, &m, 10, &SpectrumOptions::default()).unwrap();
        for (i, xi) in s.vectors.iter().enumerate() {
            let mx = m.matvec(xi);
            for (j, xj) in s.vectors.iter().enumerate() {
                let g: f64 = xj.iter().zip(&mx).map(|(a, b)| a * b).sum();
                let want = if i == j { 1.0 } else { 0.0 };
                assert!((g - want).abs() < 1e-9, "{name}: Φᵀ M Φ [{i}][{j}] = {g}");
            }
        }
        let stem = name.rsplit_once('.').unwrap().0;
        let scipy: Vec<f64> = crate::reference_rows(&format!("full_mass_eigs_{stem}.csv"))
            .iter()
            .map(|r| r[0])
            .collect();
        assert_spectra_match(name, &s.values, &scipy);
    }
    let exact = [0.0, 2.0, 2.0, 2.0, 6.0, 6.0, 6.0, 6.0, 6.0];
    let mut errors = Vec::new();
    for level in 2..=4 {
        let (l, m) = full(&egregium_testkit::icosphere(level, 1.0));
        let s = spectrum(&l, &m, 9, &SpectrumOptions::default()).unwrap();
        assert!(
            s.values[1..].iter().zip(&exact[1..]).all(|(a, b)| a > b),
            "{:?}",
            s.values
        );
        errors.push(max_error(&s.values, &exact));
    }
    eprintln!("full mass, icosphere levels 2–4: max relative errors {errors:?}");
    assert_second_order(&errors);
}

#[test]
fn cotan_spectra_match_scipy() {
    let r = reference("oracle_spectra.json");
    for name in ["spot.obj", "fertility.off"] {
        let soup = read(&egregium_testkit::data(name));
        let (l, m) = cotan(&soup, MassKind::MixedVoronoi);
        let s = spectrum(&l, &m, 10, &SpectrumOptions::default()).unwrap();
        check_pairs(&l, &m, &s);
        assert_spectra_match(name, &s.values, &values(&r[name]["laplace_eigenvalues"]));
    }
    // Pinched and non-manifold meshes: the operator of the file's vertices is libigl's, so
    // the spectrum is scipy's on libigl's matrices (cow.obj's λ₁ 0.067316, not the split
    // mesh's 0.065511). References: make_operator_reference.py.
    for name in [
        "cow.obj",
        "suzanne.obj",
        "truck.obj",
        "bowtie.off",
        "patch_holes.ply",
    ] {
        let stem = name.rsplit_once('.').unwrap().0;
        let want: Vec<f64> = crate::reference_rows(&format!("operators_{stem}_eigs.csv"))
            .into_iter()
            .map(|r| r[0])
            .collect();
        let (l, m) = cotan(&read(&egregium_testkit::data(name)), MassKind::MixedVoronoi);
        let s = spectrum(&l, &m, want.len(), &SpectrumOptions::default()).unwrap();
        check_pairs(&l, &m, &s);
        assert_spectra_match(name, &s.values, &want);
    }
}

#[test]
fn robust_spectra_match_robust_laplacian() {
    let oracle = reference("oracle_spectra.json");
    let extra = reference("robust_spectra.json");
    let mut cases: Vec<(String, std::path::PathBuf, &Value)> = Vec::new();
    for name in ["spot.obj", "fertility.off"] {
        cases.push((name.into(), egregium_testkit::data(name), &oracle[name]));
    }
    for name in ["bowtie.off", "truck.obj", "suzanne.obj"] {
        cases.push((name.into(), egregium_testkit::data(name), &extra[name]));
    }
    if let Some(dir) = egregium_testkit::shared_meshes() {
        cases.push((
            "adis".into(),
            dir.join("adis16480_ascii.stl"),
            &extra["adis16480_ascii.stl"],
        ));
        cases.push((
            "bunny".into(),
            dir.join("bunny_ascii.ply"),
            &oracle["bunny_ascii.ply"],
        ));
    }
    for (name, path, r) in cases {
        if !path.is_file() {
            continue;
        }
        let rl = robust_laplacian_soup(&read(&path), &RobustOptions::default()).unwrap();
        let (l, m) = (&rl.laplacian, &rl.mass);
        let want = values(&r["robust_laplace_eigenvalues"]);
        let s = spectrum(l, m, want.len(), &SpectrumOptions::default()).unwrap();
        check_pairs(l, m, &s);
        assert_spectra_match(&name, &s.values, &want);
        let msum = r["robust_mass_sum"].as_f64().unwrap();
        assert!(
            (m.sum() - msum).abs() <= 1e-9 * msum,
            "{name} ΣM {} vs {msum}",
            m.sum()
        );
        let lsum = r["robust_laplacian_abs_sum"].as_f64().unwrap();
        assert!(
            (l.abs_sum() - lsum).abs() <= 1e-9 * lsum,
            "{name} Σ|L| {} vs {lsum}",
            l.abs_sum()
        );
    }
}

#[test]
fn refuses_bad_requests() {
    let (l, m) = cotan(&egregium_testkit::octahedron(), MassKind::MixedVoronoi);
    let o = SpectrumOptions::default();
    assert!(matches!(
        spectrum(&l, &m, 7, &o),
        Err(Error::TooManyEigenpairs {
            requested: 7,
            available: 6
        })
    ));
    let small = SparseMatrix::from_diagonal(&[1.0; 3]);
    assert!(matches!(
        spectrum(&l, &small, 2, &o),
        Err(Error::MatrixSize { .. })
    ));
    let mut bad = m.diagonal();
    bad[2] = -1.0;
    assert!(matches!(
        spectrum(&l, &SparseMatrix::from_diagonal(&bad), 2, &o),
        Err(Error::InvalidMass { row: 2 })
    ));
    // Options that would never converge, or whose Krylov basis would be unbounded.
    for (opts, what) in [
        (
            SpectrumOptions {
                tolerance: f64::NAN,
                ..o
            },
            "tolerance NaN",
        ),
        (
            SpectrumOptions {
                tolerance: 0.0,
                ..o
            },
            "tolerance 0",
        ),
        (SpectrumOptions { shift: -1.0, ..o }, "shift -1"),
        (SpectrumOptions { shift: 0.0, ..o }, "shift 0"),
        (
            SpectrumOptions {
                shift: f64::INFINITY,
                ..o
            },
            "shift inf",
        ),
        (SpectrumOptions { block_size: 0, ..o }, "block size 0"),
        (
            SpectrumOptions {
                block_size: 1 << 40,
                ..o
            },
            "block size 1099511627776",
        ),
    ] {
        match spectrum(&l, &m, 2, &opts) {
            Err(e @ Error::SpectrumInput { .. }) => {
                assert!(e.to_string().contains(what), "{e} / {what}")
            }
            r => panic!("{what}: {r:?}"),
        }
    }
    assert!(matches!(
        spectrum(&l, &m, 1001, &o),
        Err(Error::SpectrumInput { .. })
    ));
    // All six eigenpairs of the octahedron: the Krylov space is the whole space.
    let s = spectrum(&l, &m, 6, &o).unwrap();
    check_pairs(&l, &m, &s);
}
