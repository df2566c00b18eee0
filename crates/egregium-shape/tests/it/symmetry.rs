//! Reflection symmetry: the true plane found within 1° on mirror-symmetric meshes under
//! random rigid motions, with noise, with parts cut away and on an open scan; the three
//! planes and the centre; determinism.

use egregium_core::PolygonSoup;
use egregium_shape::{
    Constraint, Error, Plane, Symmetry, SymmetryMeasure, SymmetryOptions, symmetry,
};

use crate::{Rng, bbox_diagonal, rotate};

#[path = "../../benches/common/mirror_torus.rs"]
mod mirror_torus;

/// The accuracy target.
const ONE_DEGREE: f64 = std::f64::consts::PI / 180.0;

/// The mirror torus of the bench (symmetric in y only), 4 096 triangles.
fn mirror_torus() -> PolygonSoup {
    mirror_torus::mirror_torus(64)
}

/// An ellipsoid with semi-axes 3, 2, 1: the icosphere is symmetric in every coordinate
/// plane, so the three principal planes are exact and the centre is the origin.
fn ellipsoid() -> PolygonSoup {
    let mut s = egregium_testkit::icosphere(4, 1.0);
    for p in &mut s.positions {
        *p = [3.0 * p[0], 2.0 * p[1], p[2]];
    }
    s
}

/// A random rotation and translation (up to 10 sizes away) of the soup; returns the map.
fn moved(s: &PolygonSoup, rng: &mut Rng) -> (PolygonSoup, [[f64; 3]; 3], [f64; 3]) {
    let r = rng.rotation();
    let size = bbox_diagonal(&s.positions);
    let t = [0; 3].map(|_| rng.range(-10.0, 10.0) * size);
    let mut out = s.clone();
    for p in &mut out.positions {
        let q = rotate(&r, *p);
        *p = [q[0] + t[0], q[1] + t[1], q[2] + t[2]];
    }
    (out, r, t)
}

/// The plane `n·x = d` moved by `x ↦ R x + t`.
fn moved_plane(p: &Plane, r: &[[f64; 3]; 3], t: [f64; 3]) -> Plane {
    let n = rotate(r, p.normal);
    Plane {
        normal: n,
        offset: p.offset + n[0] * t[0] + n[1] * t[1] + n[2] * t[2],
    }
}

/// The found plane is `truth` within 1° and passes within `offset_tol` of the point of
/// `truth` nearest to `near` (a point of the shape: the offset itself mixes in the angle
/// error times the distance from the origin).
fn assert_plane(found: &Plane, truth: &Plane, near: [f64; 3], offset_tol: f64, what: &str) {
    let angle = found.angle_to(truth);
    let on_truth = truth.reflect(near);
    let on_truth = [0, 1, 2].map(|i| 0.5 * (near[i] + on_truth[i]));
    let doff = found.signed_distance(on_truth).abs();
    eprintln!(
        "{what}: {:.4}°, offset off by {doff:.2e}",
        angle.to_degrees()
    );
    assert!(angle < ONE_DEGREE, "{what}: {}° off", angle.to_degrees());
    assert!(doff < offset_tol, "{what}: offset off by {doff}");
}

fn y_plane() -> Plane {
    Plane {
        normal: [0.0, 1.0, 0.0],
        offset: 0.0,
    }
}

/// The three planes are perpendicular to rounding and the centre lies on all of them.
fn assert_frame(s: &Symmetry, diag: f64) {
    for i in 0..3 {
        let n = s.planes[i].plane.normal;
        assert!((n.iter().map(|x| x * x).sum::<f64>() - 1.0).abs() < 1e-12);
        for j in i + 1..3 {
            let m = s.planes[j].plane.normal;
            assert!((n[0] * m[0] + n[1] * m[1] + n[2] * m[2]).abs() < 1e-12);
        }
        assert!(s.planes[i].plane.signed_distance(s.center).abs() < 1e-12 * diag);
        assert!((0.0..=1.0).contains(&s.planes[i].score));
    }
    assert!(s.planes[0].score >= s.planes[1].score && s.planes[1].score >= s.planes[2].score);
}

#[test]
fn mirror_torus_plane_under_rigid_motions() {
    let s = mirror_torus();
    let diag = bbox_diagonal(&s.positions);
    let mut rng = Rng(41);
    for k in 0..3 {
        let (m, r, t) = moved(&s, &mut rng);
        let found = symmetry(&m, &SymmetryOptions::default()).unwrap();
        assert_frame(&found, diag);
        // the mirror image is exact: all but the disc approximation is matched
        assert!(found.planes[0].score > 0.95, "{}", found.planes[0].score);
        assert_plane(
            &found.planes[0].plane,
            &moved_plane(&y_plane(), &r, t),
            t,
            1e-3 * diag,
            &format!("torus {k}"),
        );
    }
}

#[test]
fn ellipsoid_three_planes_and_centre() {
    let s = ellipsoid();
    let diag = bbox_diagonal(&s.positions);
    let (m, r, t) = moved(&s, &mut Rng(5));
    let found = symmetry(&m, &SymmetryOptions::default()).unwrap();
    assert_frame(&found, diag);
    let mut axes: Vec<Plane> = (0..3)
        .map(|i| {
            let mut n = [0.0; 3];
            n[i] = 1.0;
            moved_plane(
                &Plane {
                    normal: n,
                    offset: 0.0,
                },
                &r,
                t,
            )
        })
        .collect();
    for p in &found.planes {
        assert!(p.score > 0.95, "{}", p.score);
        let k = (0..axes.len())
            .min_by(|&a, &b| {
                p.plane
                    .angle_to(&axes[a])
                    .total_cmp(&p.plane.angle_to(&axes[b]))
            })
            .unwrap();
        assert_plane(&p.plane, &axes[k], t, 1e-3 * diag, "ellipsoid");
        axes.remove(k);
    }
    let c = found.center;
    let d = ((c[0] - t[0]).powi(2) + (c[1] - t[1]).powi(2) + (c[2] - t[2]).powi(2)).sqrt();
    assert!(d < 1e-3 * diag, "centre off by {d}");
}

#[test]
fn noisy_mirror_torus() {
    let s = mirror_torus();
    let diag = bbox_diagonal(&s.positions);
    let mut rng = Rng(77);
    let (mut m, r, t) = moved(&s, &mut rng);
    // jitter of 0.5 % of the diagonal, uniform in a cube (RMS ~0.29 %·√3 per vertex)
    for p in &mut m.positions {
        for x in p.iter_mut() {
            *x += rng.range(-0.005, 0.005) * diag;
        }
    }
    let found = symmetry(&m, &SymmetryOptions::default()).unwrap();
    assert_plane(
        &found.planes[0].plane,
        &moved_plane(&y_plane(), &r, t),
        t,
        3e-3 * diag,
        "noisy torus",
    );
}

#[test]
fn mirror_torus_with_a_part_cut_away() {
    let s = mirror_torus();
    let diag = bbox_diagonal(&s.positions);
    // delete the faces in a ball about the vertex farthest out in +y
    let centre = *s
        .positions
        .iter()
        .max_by(|a, b| a[1].total_cmp(&b[1]))
        .unwrap();
    let faces: Vec<Vec<u32>> = s
        .polygons()
        .filter(|f| {
            let c = f.iter().fold([0.0; 3], |c, &v| {
                let p = s.positions[v as usize];
                [c[0] + p[0] / 3.0, c[1] + p[1] / 3.0, c[2] + p[2] / 3.0]
            });
            crate::dist(c, centre) > 1.6
        })
        .map(|f| f.to_vec())
        .collect();
    let cut = PolygonSoup::from_polygons(s.positions.clone(), &faces);
    let removed = s.n_faces() - cut.n_faces();
    assert!(removed * 20 > s.n_faces(), "{removed} faces cut");
    let (m, r, t) = moved(&cut, &mut Rng(3));
    let found = symmetry(&m, &SymmetryOptions::default()).unwrap();
    // a tenth of the surface has no mirror image now
    assert!(found.planes[0].score < 0.97 && found.planes[0].score > 0.8);
    assert_plane(
        &found.planes[0].plane,
        &moved_plane(&y_plane(), &r, t),
        t,
        1e-3 * diag,
        "cut torus",
    );
}

#[test]
fn deterministic_bit_for_bit() {
    let s = mirror_torus();
    let o = SymmetryOptions::default();
    let a = symmetry(&s, &o).unwrap();
    assert_eq!(a, symmetry(&s.clone(), &o).unwrap());
    // another seed samples differently but finds the same plane
    let b = symmetry(&s, &SymmetryOptions { seed: 9, ..o }).unwrap();
    assert_ne!(a, b);
    assert!(a.planes[0].plane.angle_to(&b.planes[0].plane) < 0.1 * ONE_DEGREE);
}

#[test]
fn score_peaks_at_the_true_plane() {
    let s = mirror_torus();
    let m = SymmetryMeasure::new(&s, &SymmetryOptions::default()).unwrap();
    let truth = m.score(&y_plane());
    // tilted by 3° or shifted by 2 σ, the reflection misses most of the surface
    let tilted = Plane::through([0.0; 3], [0.0, 1.0, 0.05]);
    let shifted = Plane {
        offset: 2.0 * m.sigma(),
        ..y_plane()
    };
    assert!(truth > 0.95, "{truth}");
    assert!(m.score(&tilted) < 0.7 * truth, "{}", m.score(&tilted));
    assert!(m.score(&shifted) < 0.7 * truth, "{}", m.score(&shifted));
    // refinement from 5° away returns to the plane
    let start = Plane::through([0.0, 0.05, 0.0], [0.05, 1.0, 0.06]);
    let r = m.refine(start, Constraint::Free);
    assert!(r.plane.angle_to(&y_plane()) < 0.05 * ONE_DEGREE);
    assert!(r.score >= truth - 1e-3);
}

#[test]
fn errors_are_typed() {
    let empty = PolygonSoup::from_triangles(vec![[0.0; 3]; 3], &[[0, 1, 2]]);
    assert!(matches!(
        symmetry(&empty, &SymmetryOptions::default()),
        Err(Error::Empty { .. })
    ));
    let nan = PolygonSoup::from_triangles(
        vec![[0.0; 3], [1.0, 0.0, 0.0], [0.0, f64::NAN, 0.0]],
        &[[0, 1, 2]],
    );
    assert!(matches!(
        symmetry(&nan, &SymmetryOptions::default()),
        Err(Error::NonFinite { vertex: 2 })
    ));
    let o = SymmetryOptions {
        sigma: f64::NAN,
        ..Default::default()
    };
    let err = symmetry(&egregium_testkit::torus(8, 4), &o).unwrap_err();
    assert!(
        matches!(
            err,
            Error::InvalidOption {
                option: "sigma",
                ..
            }
        ),
        "{err:?}"
    );
    // the message names the option and the value given
    assert_eq!(
        err.to_string(),
        "invalid option sigma = NaN: it must be positive and finite"
    );
    let o = SymmetryOptions {
        samples: egregium_shape::MAX_SAMPLES + 1,
        ..Default::default()
    };
    assert!(matches!(
        symmetry(&egregium_testkit::torus(8, 4), &o),
        Err(Error::TooManySamples { .. })
    ));
    // the quadratic vote is bounded too (refused before sampling)
    let o = SymmetryOptions {
        vote_samples: egregium_shape::symmetry::MAX_VOTE_SAMPLES + 1,
        ..Default::default()
    };
    assert!(matches!(
        symmetry(&egregium_testkit::torus(8, 4), &o),
        Err(Error::InvalidOption {
            option: "vote_samples",
            ..
        })
    ));
    // the message's limit is the constant's (it is spelled out in a &'static str)
    let err = symmetry(&egregium_testkit::torus(8, 4), &o).unwrap_err();
    let limit = egregium_shape::MAX_VOTE_SAMPLES;
    assert!(err.to_string().contains(&format!("= {limit} ")), "{err}");
    let o = SymmetryOptions {
        queries: 0,
        ..Default::default()
    };
    assert!(matches!(
        symmetry(&egregium_testkit::torus(8, 4), &o),
        Err(Error::Empty { .. })
    ));
}

/// `Rotate::Symmetry`: the most symmetric normal goes onto x, and the result does not
/// depend on the pose of the input (to the search's accuracy).
#[test]
fn normalize_by_symmetry() {
    use egregium_shape::{NormalizeOptions, Rotate, SignRule, linalg, normalize};
    let s = mirror_torus();
    let o = NormalizeOptions {
        rotate: Rotate::Symmetry,
        ..Default::default()
    };
    let base = normalize(&s, &o).unwrap();
    assert!((linalg::det(&base.rotation) - 1.0).abs() < 1e-12);
    assert_eq!(base.sign_rules[0], SignRule::Determinant);
    assert_eq!(base.sign_rules[1], SignRule::ThirdMoment);
    assert_eq!(base.sign_rules[2], SignRule::ThirdMoment);
    assert!(
        base.rotation[0][1].abs() > 1.0 - 1e-8,
        "{:?}",
        base.rotation
    );
    assert!(base.symmetry.is_some() && base.eigenvalues.is_none());
    let (m, _, _) = moved(&s, &mut Rng(8));
    let other = normalize(&m, &o).unwrap();
    let (mut p, mut q) = (s.positions.clone(), m.positions.clone());
    base.apply(&mut p);
    other.apply(&mut q);
    // unit area: the torus is ~3 across; the planes agree to ~1e-4 rad
    let worst = p
        .iter()
        .zip(&q)
        .map(|(a, b)| crate::dist(*a, *b))
        .fold(0.0, f64::max);
    assert!(worst < 1e-3, "{worst}");
}

/// Brute force over a sphere of directions: no plane through the sample mean scores
/// better than the one found (up to the discretisation of the grid).
fn assert_beats_brute_force(s: &PolygonSoup, found: &Symmetry) {
    let o = SymmetryOptions {
        queries: 1000,
        ..Default::default()
    };
    let m = SymmetryMeasure::new(s, &o).unwrap();
    let n = 2000;
    let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    let mut best = 0.0f64;
    for k in 0..n {
        // a Fibonacci half-sphere: ~2.3° apart
        let z = 1.0 - (k as f64 + 0.5) / n as f64;
        let r = (1.0 - z * z).sqrt();
        let t = golden * k as f64;
        let p = Plane::through(m.mean(), [r * t.cos(), r * t.sin(), z]);
        best = best.max(m.score(&p));
    }
    let mine = m.score(&found.planes[0].plane);
    eprintln!("found {mine:.4}, brute force {best:.4}");
    assert!(mine >= best, "found {mine}, brute force {best}");
}

/// The plane found in a rigidly moved copy is the moved plane.
fn assert_stable(s: &PolygonSoup, found: &Symmetry, seed: u64, what: &str) {
    let diag = bbox_diagonal(&s.positions);
    let (m, r, t) = moved(s, &mut Rng(seed));
    let again = symmetry(&m, &SymmetryOptions::default()).unwrap();
    let near = rotate(&r, found.center);
    assert_plane(
        &again.planes[0].plane,
        &moved_plane(&found.planes[0].plane, &r, t),
        [near[0] + t[0], near[1] + t[1], near[2] + t[2]],
        1e-3 * diag,
        what,
    );
}

fn shared(name: &str) -> Option<PolygonSoup> {
    let path = egregium_testkit::shared_meshes()?.join(name);
    path.exists()
        .then(|| egregium_io::read(&path).unwrap().soup)
}

/// spot (../shared, optional): nearly mirror symmetric in x.
#[test]
fn spot_is_symmetric_in_x() {
    let Some(s) = shared("spot.obj") else { return };
    let found = symmetry(&s, &SymmetryOptions::default()).unwrap();
    let p = found.planes[0];
    eprintln!("spot: {p:?}");
    assert!(p.plane.normal[0] > (ONE_DEGREE).cos(), "{p:?}");
    assert_beats_brute_force(&s, &found);
    assert_stable(&s, &found, 12, "spot moved");
}

/// fertility (../shared, optional): a genus-4 statue, roughly mirror symmetric.
#[test]
fn fertility_plane_is_stable() {
    let Some(s) = shared("fertility.off") else {
        return;
    };
    let found = symmetry(&s, &SymmetryOptions::default()).unwrap();
    eprintln!("fertility: {:?}", found.planes[0]);
    assert_beats_brute_force(&s, &found);
    assert_stable(&s, &found, 13, "fertility moved");
}

/// face.obj (../shared, optional), an open scan: its plane is stable under rigid motions
/// and beats a brute-force search; made exactly symmetric (one half and its mirror image),
/// the plane found is the mirror.
#[test]
fn face_scan() {
    let Some(s) = shared("face.obj") else { return };
    let found = symmetry(&s, &SymmetryOptions::default()).unwrap();
    eprintln!("face: {:?}", found.planes[0]);
    assert_beats_brute_force(&s, &found);
    assert_stable(&s, &found, 14, "face moved");
    // the half on the positive side of the plane found, and its mirror image
    let mirror = found.planes[0].plane;
    let keep: Vec<Vec<u32>> = s
        .polygons()
        .filter(|f| {
            f.iter()
                .all(|&v| mirror.signed_distance(s.positions[v as usize]) >= 0.0)
        })
        .map(|f| f.to_vec())
        .collect();
    let n = s.n_vertices() as u32;
    let mut positions = s.positions.clone();
    positions.extend(s.positions.iter().map(|p| mirror.reflect(*p)));
    let mut faces = keep.clone();
    faces.extend(
        keep.iter()
            .map(|f| f.iter().rev().map(|&v| v + n).collect()),
    );
    let half = PolygonSoup::from_polygons(positions, &faces);
    let diag = bbox_diagonal(&s.positions);
    let (m, r, t) = moved(&half, &mut Rng(15));
    let again = symmetry(&m, &SymmetryOptions::default()).unwrap();
    let near = rotate(&r, found.center);
    assert_plane(
        &again.planes[0].plane,
        &moved_plane(&mirror, &r, t),
        [near[0] + t[0], near[1] + t[1], near[2] + t[2]],
        1e-3 * diag,
        "face half and mirror",
    );
}
