//! Gradient and divergence: exact on linear functions, `div ∘ grad = −L`, libigl's `grad`.

use egregium_core::PolygonSoup;
use egregium_geom::{Error, TriangleMesh, divergence, face_gradients};
use egregium_testkit::{icosphere, torus};

use crate::{Rng, data_mesh, reference_rows, shared_mesh};

/// Meshes of several kinds: closed, genus 5, quads (fan-triangulated), boundary and
/// isolated vertices, needles (when `../shared/meshes` is there).
fn meshes() -> Vec<(&'static str, TriangleMesh)> {
    let mut m = vec![
        ("spot.obj", data_mesh("spot.obj")),
        ("fertility.off", data_mesh("fertility.off")),
        ("spot_quad.obj", data_mesh("spot_quad.obj")),
        ("patch_holes.ply", data_mesh("patch_holes.ply")),
        ("icosphere(3)", tm(&icosphere(3, 2.0))),
        ("torus(20,10)", tm(&torus(20, 10))),
    ];
    for name in ["bunny_ascii.ply", "adis16480_ascii.stl"] {
        if let Some(s) = shared_mesh(name) {
            m.push((name, s));
        }
    }
    m
}

fn tm(s: &PolygonSoup) -> TriangleMesh {
    TriangleMesh::from_soup(s).unwrap()
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// The gradient of `u = a · p` is `a` projected onto each face's plane, on every
/// non-degenerate face, to rounding relative to |a|.
#[test]
fn gradient_of_a_linear_function_is_its_tangential_part() {
    let a = [0.3, -1.7, 0.9];
    for (name, m) in meshes() {
        let g = m.geometry().unwrap();
        let u: Vec<f64> = m.positions.iter().map(|p| dot(a, *p)).collect();
        let grad = face_gradients(&g, &u).unwrap();
        let mut worst = 0.0f64;
        for (gf, n) in grad.iter().zip(g.face_normals()) {
            if *n == [0.0; 3] {
                assert_eq!(*gf, [0.0; 3], "{name}: degenerate face");
                continue;
            }
            let an = dot(a, *n);
            let t = [a[0] - an * n[0], a[1] - an * n[1], a[2] - an * n[2]];
            let err = (0..3).map(|c| (gf[c] - t[c]).abs()).fold(0.0, f64::max);
            worst = worst.max(err);
        }
        eprintln!(
            "{name}: worst |∇u − a_t| = {:.1e} |a|",
            worst / dot(a, a).sqrt()
        );
        // Measured: at most 5.1e-14 on tests/data, 7.8e-13 (bunny), 5.8e-13 on adis16480's
        // needles: 2.5× the worst.
        assert!(worst <= 2e-12 * dot(a, a).sqrt(), "{name}: {worst:e}");
    }
}

/// `div(∇u) = −L u` for random `u`, to rounding relative to the size of `L u`'s terms, and
/// every divergence sums to zero.
#[test]
fn divergence_of_the_gradient_is_minus_the_laplacian() {
    let mut rng = Rng(7);
    for (name, m) in meshes() {
        let g = m.geometry().unwrap();
        let u: Vec<f64> = (0..m.positions.len())
            .map(|_| rng.range(-1.0, 1.0))
            .collect();
        let div = divergence(&g, &face_gradients(&g, &u).unwrap()).unwrap();
        let l = g.cotan_laplacian();
        let lu = l.matvec(&u);
        // Terms of (Lu)_i are |L_ij| |u_j| ≤ |L_ij|: compare with the row's absolute sum.
        let mut worst = 0.0f64;
        for (i, (d, x)) in div.iter().zip(&lu).enumerate() {
            let (_, vals) = l.row(i);
            let scale = vals
                .iter()
                .map(|v| v.abs())
                .sum::<f64>()
                .max(f64::MIN_POSITIVE);
            worst = worst.max((d + x).abs() / scale);
            // Measured: at most 4.5e-16 (spot_quad); 4× that.
            assert!(
                (d + x).abs() <= 2e-15 * scale,
                "{name}: vertex {i}: div ∇u = {d}, −Lu = {}",
                -x
            );
        }
        eprintln!("{name}: worst |div ∇u + Lu| = {worst:.1e} of the row's Σ|L_ij|");
        let x: Vec<[f64; 3]> = (0..g.triangles().len())
            .map(|_| {
                [
                    rng.range(-1.0, 1.0),
                    rng.range(-1.0, 1.0),
                    rng.range(-1.0, 1.0),
                ]
            })
            .collect();
        let d = divergence(&g, &x).unwrap();
        let total: f64 = d.iter().sum();
        let size: f64 = d.iter().map(|v| v.abs()).sum();
        eprintln!("{name}: |Σ div| = {:.1e} of Σ|div|", total.abs() / size);
        // Measured: at most 2.4e-17 (icosphere); 40× that, the sum's rounding growing with n.
        assert!(total.abs() <= 1e-15 * size, "{name}: Σ div = {total}");
    }
}

/// libigl's `grad(V, F) * u` (measured: within 4.4e-14 of |∇u|) for `u = sin(3x/d) + (y/d)² z/d` on a sample of faces
/// (`tests/data/reference/geom/gradient_<mesh>.csv`, from `make_gradient_reference.py`).
#[test]
fn gradients_match_libigl() {
    for mesh in ["spot.obj", "fertility.off"] {
        let m = data_mesh(mesh);
        let g = m.geometry().unwrap();
        let (lo, hi) = m.positions.iter().fold(
            ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]),
            |(lo, hi), p| {
                (
                    [0, 1, 2].map(|c| lo[c].min(p[c])),
                    [0, 1, 2].map(|c| hi[c].max(p[c])),
                )
            },
        );
        let d = (0..3).map(|c| (hi[c] - lo[c]).powi(2)).sum::<f64>().sqrt();
        let u: Vec<f64> = m
            .positions
            .iter()
            .map(|p| (3.0 * p[0] / d).sin() + (p[1] / d).powi(2) * (p[2] / d))
            .collect();
        let grad = face_gradients(&g, &u).unwrap();
        let stem = mesh.rsplit_once('.').unwrap().0;
        let (mut rows, mut worst) = (0, 0.0f64);
        for x in reference_rows(&format!("gradient_{stem}.csv")) {
            let f = x[0] as usize;
            let scale = (x[1] * x[1] + x[2] * x[2] + x[3] * x[3])
                .sqrt()
                .max(1.0 / d);
            for c in 0..3 {
                worst = worst.max((grad[f][c] - x[1 + c]).abs() / scale);
                // Measured: 4.4e-14 (fertility), 1.7e-14 (spot).
                assert!(
                    (grad[f][c] - x[1 + c]).abs() <= 2e-13 * scale,
                    "{mesh}: face {f}: {:?} vs libigl {:?}",
                    grad[f],
                    &x[1..]
                );
            }
            rows += 1;
        }
        eprintln!("{mesh}: {rows} faces, worst difference {worst:.1e} of |∇u|");
        assert!(rows >= 500, "{mesh}: {rows} rows");
    }
}

#[test]
fn wrong_field_sizes_are_errors() {
    let m = data_mesh("spot.obj");
    let g = m.geometry().unwrap();
    let e = face_gradients(&g, &[0.0; 3]).unwrap_err();
    assert!(matches!(
        e,
        Error::FieldSize {
            what: "vertex",
            found: 3,
            expected: 2930
        }
    ));
    assert_eq!(
        e.to_string(),
        "3 values for a field with one per vertex, and 2930 of them"
    );
    let e = divergence(&g, &[[0.0; 3]; 2]).unwrap_err();
    assert!(matches!(
        e,
        Error::FieldSize {
            what: "face",
            found: 2,
            expected: 5856
        }
    ));
}

/// A degenerate face (three collinear corners) has a zero gradient and adds nothing to the
/// divergence; the rest of the mesh is unaffected.
#[test]
fn degenerate_faces_give_zero() {
    let p = vec![
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [2.0, 0.0, 0.0],
    ];
    let soup = PolygonSoup::from_triangles(p, &[[0, 1, 2], [0, 3, 1]]);
    let m = tm(&soup);
    let g = m.geometry().unwrap();
    let u = [0.0, 1.0, 2.0, 5.0];
    let grad = face_gradients(&g, &u).unwrap();
    assert!((grad[0][0] - 1.0).abs() < 1e-15 && (grad[0][1] - 2.0).abs() < 1e-15);
    assert_eq!(grad[1], [0.0; 3]);
    let d = divergence(&g, &[[1.0, 0.0, 0.0], [7.0, 7.0, 7.0]]).unwrap();
    // Only face 0: −A ∇φ_i · x with A = ½, ∇φ = (−1, −1), (1, 0), (0, 1).
    let want = [0.5, -0.5, 0.0, 0.0];
    for (a, b) in d.iter().zip(want) {
        assert!((a - b).abs() < 1e-15, "{d:?}");
    }
}
