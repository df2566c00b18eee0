//! Procrustes alignment and Kendall shape distances.

use egregium_shape::{
    Error, ProcrustesOptions, Reflection, Scaling, full_procrustes, linalg, procrustes,
};

use crate::{Rng, dist, load, rotate};

fn cloud(rng: &mut Rng, n: usize) -> Vec<[f64; 3]> {
    (0..n)
        .map(|_| {
            [
                rng.range(-1.0, 1.0),
                rng.range(-0.5, 0.5),
                rng.range(-0.2, 0.3),
            ]
        })
        .collect()
}

fn similar(p: &[[f64; 3]], r: &[[f64; 3]; 3], s: f64, t: [f64; 3]) -> Vec<[f64; 3]> {
    p.iter()
        .map(|q| {
            let x = rotate(r, *q);
            [0, 1, 2].map(|i| s * x[i] + t[i])
        })
        .collect()
}

fn max_diff(a: &[[f64; 3]; 3], b: &[[f64; 3]; 3]) -> f64 {
    (0..9)
        .map(|k| (a[k / 3][k % 3] - b[k / 3][k % 3]).abs())
        .fold(0.0, f64::max)
}

#[test]
fn recovers_a_known_similarity_exactly() {
    let mut rng = Rng(11);
    for n in [3usize, 4, 10, 1000] {
        for _ in 0..20 {
            let x = cloud(&mut rng, n);
            let r = rng.rotation();
            let s = 10f64.powf(rng.range(-3.0, 3.0));
            let t = [0; 3].map(|_| rng.range(-10.0, 10.0));
            let y = similar(&x, &r, s, t);
            let o = ProcrustesOptions {
                scaling: Scaling::Uniform,
                ..Default::default()
            };
            let p = procrustes(&x, &y, &o).unwrap();
            // rounding of the data (~ε of the coordinates) against the configuration's
            // spread (≥ 0.1 here): 1e-12 leaves room for ill-conditioned 3-point clouds
            assert!(max_diff(&p.similarity.rotation, &r) < 1e-11, "{n}: {p:?}");
            assert!((p.similarity.scale - s).abs() < 1e-12 * s);
            assert!(dist(p.similarity.translation, t) < 1e-12 * (s + 10.0));
            // the target's coordinates (up to s + 10) carry ε of their magnitude
            assert!(p.rms < 1e-13 * (s + 10.0), "{n}: rms {}", p.rms);
            for (a, b) in p.aligned.iter().zip(&y) {
                assert!(dist(*a, *b) < 1e-12 * (s + 10.0));
            }
            // the similarity maps the source onto the aligned shape
            let q = p.similarity.transform_point(x[0]);
            assert!(dist(q, p.aligned[0]) < 1e-12 * (s + 10.0));
            // rigid fit of a scaled copy: the rotation is still recovered, the residual is
            // that of the size difference
            let rigid = procrustes(&x, &y, &ProcrustesOptions::default()).unwrap();
            assert_eq!(rigid.similarity.scale, 1.0);
            assert!(max_diff(&rigid.similarity.rotation, &r) < 1e-11);
        }
    }
}

#[test]
fn identical_shapes_are_at_distance_zero() {
    let mut rng = Rng(12);
    let x = cloud(&mut rng, 200);
    let d = full_procrustes(&x, &x, Reflection::Forbid).unwrap();
    assert!(d.kendall_distance < 1e-15 && d.full_distance < 1e-15 && d.partial_distance < 1e-15);
    assert!(max_diff(&d.rotation, &linalg::IDENTITY) < 1e-14);
    // a similar copy has the same shape
    let y = similar(&x, &rng.rotation(), 123.0, [5.0, -7.0, 1e3]);
    let d = full_procrustes(&x, &y, Reflection::Forbid).unwrap();
    // the translation by 1e3 leaves ~1e3·ε/123 of the size in the data
    assert!(d.kendall_distance < 1e-13, "{d:?}");
    assert!((d.scale - 1.0).abs() < 1e-13);
    // a real mesh against a similar copy of itself (renumbered consistently)
    let s = load("spot.obj");
    let y = similar(&s.positions, &rng.rotation(), 1e-3, [0.1, 0.2, 0.3]);
    let d = full_procrustes(&s.positions, &y, Reflection::Forbid).unwrap();
    // The copy's coordinates (~0.3, the translation) are rounded to ε·max|y| each, which is
    // √(3n)·ε·max|y| / ‖y − ȳ‖ of its centred size (1e-3 of spot's): ~1.6e-13; twice that
    // for the centring's own rounding. Over 78 random rotations the distance reaches 1.0 of
    // the one bound (a fixed 1e-13 held for some rotations only).
    let n = y.len() as f64;
    let mean = [0, 1, 2].map(|k| y.iter().map(|p| p[k]).sum::<f64>() / n);
    let size = y.iter().map(|p| dist(*p, mean).powi(2)).sum::<f64>().sqrt();
    let ymax = y.iter().flatten().fold(0.0f64, |m, c| m.max(c.abs()));
    let rounding = f64::EPSILON * ymax * (3.0 * n).sqrt() / size;
    assert!(
        d.kendall_distance <= 2.0 * rounding,
        "{} against {rounding:e}",
        d.kendall_distance
    );
    let p = procrustes(
        &s.positions,
        &y,
        &ProcrustesOptions {
            scaling: Scaling::Uniform,
            ..Default::default()
        },
    )
    .unwrap();
    assert!(p.rms < 1e-15, "{}", p.rms); // spot is ~1 unit, scaled by 1e-3
}

#[test]
fn full_procrustes_distance_is_symmetric_and_a_metric() {
    let mut rng = Rng(13);
    for _ in 0..50 {
        let a = cloud(&mut rng, 30);
        let b = cloud(&mut rng, 30);
        let c = cloud(&mut rng, 30);
        let ab = full_procrustes(&a, &b, Reflection::Forbid).unwrap();
        let ba = full_procrustes(&b, &a, Reflection::Forbid).unwrap();
        // the distances are computed from residuals of unit-size pre-shapes: ~1e-16 each
        assert!((ab.kendall_distance - ba.kendall_distance).abs() < 1e-14);
        assert!((ab.full_distance - ba.full_distance).abs() < 1e-14);
        assert!((ab.partial_distance - ba.partial_distance).abs() < 1e-14);
        // the inverse rotation
        assert!(max_diff(&ab.rotation, &linalg::transpose(&ba.rotation)) < 1e-12);
        // ρ ∈ [0, π/2], d_F = sin ρ, d_P = 2 sin(ρ/2), β = cos ρ
        let rho = ab.kendall_distance;
        assert!((0.0..=std::f64::consts::FRAC_PI_2).contains(&rho));
        assert!((ab.full_distance - rho.sin()).abs() < 1e-15);
        assert!((ab.scale - rho.cos()).abs() < 1e-12);
        // full residual: ‖Z₂ − β R Z₁‖ = d_F
        let res: f64 = ab
            .aligned
            .iter()
            .zip(&ab.target)
            .map(|(p, q)| dist(*p, *q).powi(2))
            .sum();
        assert!((res.sqrt() - ab.full_distance).abs() < 1e-12);
        // the triangle inequality of the Riemannian distance
        let bc = full_procrustes(&b, &c, Reflection::Forbid).unwrap();
        let ac = full_procrustes(&a, &c, Reflection::Forbid).unwrap();
        assert!(ac.kendall_distance <= ab.kendall_distance + bc.kendall_distance + 1e-14);
    }
}

#[test]
fn reflections_only_when_allowed() {
    let mut rng = Rng(14);
    let x = cloud(&mut rng, 100);
    // a mirror image (x → −x), rotated and moved
    let mirrored: Vec<[f64; 3]> = x.iter().map(|p| [-p[0], p[1], p[2]]).collect();
    let y = similar(&mirrored, &rng.rotation(), 2.0, [1.0, 2.0, 3.0]);
    let scaled = ProcrustesOptions {
        scaling: Scaling::Uniform,
        reflection: Reflection::Forbid,
    };
    let forbid = procrustes(&x, &y, &scaled).unwrap();
    assert!(linalg::det(&forbid.similarity.rotation) > 0.0);
    assert!(!forbid.similarity.is_reflection());
    // a random cloud is far from its mirror image
    assert!(forbid.rms > 0.05, "{}", forbid.rms);
    let allow = procrustes(
        &x,
        &y,
        &ProcrustesOptions {
            reflection: Reflection::Allow,
            ..scaled
        },
    )
    .unwrap();
    assert!(allow.similarity.is_reflection());
    assert!((linalg::det(&allow.similarity.rotation) + 1.0).abs() < 1e-14);
    assert!(allow.rms < 1e-13, "{}", allow.rms);
    assert!((allow.similarity.scale - 2.0).abs() < 1e-13);
    let kf = full_procrustes(&x, &y, Reflection::Forbid).unwrap();
    let ka = full_procrustes(&x, &y, Reflection::Allow).unwrap();
    assert!(kf.kendall_distance > 0.05 && ka.kendall_distance < 1e-13);
    // without a reflection in the data, allowing one changes nothing
    let z = similar(&x, &rng.rotation(), 0.5, [0.0; 3]);
    let p = procrustes(
        &x,
        &z,
        &ProcrustesOptions {
            reflection: Reflection::Allow,
            ..scaled
        },
    )
    .unwrap();
    assert!(!p.similarity.is_reflection() && p.rms < 1e-14);
}

#[test]
fn noise_gives_the_expected_residual() {
    // target = similarity(source) + N(0, σ²) per coordinate. The least-squares fit of the
    // 7 parameters leaves E[residual] = σ²(3n − 7): rms ≈ σ √(3 − 7/n). With n = 3000 the
    // residual is a χ² with ~9000 degrees of freedom: its relative spread is ~1.5 %, so a
    // 5 % band is over 3 standard deviations (and the seed is fixed).
    let mut rng = Rng(15);
    let n = 3000;
    let x = cloud(&mut rng, n);
    let r = rng.rotation();
    for sigma in [1e-6, 1e-4, 1e-2] {
        let y: Vec<[f64; 3]> = similar(&x, &r, 3.0, [1.0, -1.0, 0.5])
            .into_iter()
            .map(|p| p.map(|c| c + sigma * rng.normal()))
            .collect();
        let p = procrustes(
            &x,
            &y,
            &ProcrustesOptions {
                scaling: Scaling::Uniform,
                ..Default::default()
            },
        )
        .unwrap();
        let want = sigma * (3.0 - 7.0 / n as f64).sqrt();
        assert!(
            (p.rms / want - 1.0).abs() < 0.05,
            "σ {sigma}: rms {} vs {want}",
            p.rms
        );
        // the fitted rotation stays within ~σ/spread of the true one
        assert!(max_diff(&p.similarity.rotation, &r) < 10.0 * sigma);
    }
}

#[test]
fn degenerate_configurations() {
    // two points: every two-point configuration has the same shape
    let a = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]];
    let b = [[3.0, 1.0, 0.0], [3.0, 1.0, 7.0]];
    let d = full_procrustes(&a, &b, Reflection::Forbid).unwrap();
    assert!(d.kendall_distance < 1e-15, "{d:?}");
    // collinear points with the same spacing: recovered up to the rotation about the line
    let p = procrustes(&a, &b, &ProcrustesOptions::default()).unwrap();
    assert!((linalg::det(&p.similarity.rotation) - 1.0).abs() < 1e-14);
    assert!(p.rms > 0.0); // lengths 1 and 7 differ without scaling
    let p = procrustes(
        &a,
        &b,
        &ProcrustesOptions {
            scaling: Scaling::Uniform,
            ..Default::default()
        },
    )
    .unwrap();
    assert!(p.rms < 1e-15 && (p.similarity.scale - 7.0).abs() < 1e-14);
    // planar configurations (rank-2 cross-covariance) are recovered exactly
    let mut rng = Rng(16);
    let flat: Vec<[f64; 3]> = (0..20)
        .map(|_| [rng.range(-1.0, 1.0), rng.range(-1.0, 1.0), 0.0])
        .collect();
    let r = rng.rotation();
    let y = similar(&flat, &r, 1.0, [0.0; 3]);
    let p = procrustes(&flat, &y, &ProcrustesOptions::default()).unwrap();
    assert!(max_diff(&p.similarity.rotation, &r) < 1e-13, "{p:?}");
    // errors
    assert_eq!(
        procrustes(&a, &b[..1], &ProcrustesOptions::default()),
        Err(Error::CountMismatch {
            source_len: 2,
            target_len: 1
        })
    );
    assert!(matches!(
        full_procrustes(
            &[[1.0; 3]; 4],
            &[[0.0; 3], [1.0; 3], [2.0; 3], [0.5; 3]],
            Reflection::Forbid
        ),
        Err(Error::ZeroSize { which: "first" })
    ));
    assert_eq!(
        procrustes(&[[f64::NAN; 3]], &[[0.0; 3]], &ProcrustesOptions::default()),
        Err(Error::NonFinite { vertex: 0 })
    );
    assert!(matches!(
        procrustes(&[] as &[[f64; 3]], &[], &ProcrustesOptions::default()),
        Err(Error::Empty { .. })
    ));
}
