//! Per-corner normals with a crease angle: libigl's `per_corner_normals`, the limits 0 and
//! π, a cube, degenerate polygons, bad input.

use std::f64::consts::PI;

use egregium_core::PolygonSoup;
use egregium_geom::{CornerNormals, Error, NormalWeighting, TriangleMesh, corner_normals};
use egregium_testkit::cube_quads;

use crate::{read, reference_rows};

const WEIGHTINGS: [NormalWeighting; 3] = [
    NormalWeighting::Uniform,
    NormalWeighting::Area,
    NormalWeighting::Angle,
];

fn data(name: &str) -> PolygonSoup {
    read(&egregium_testkit::data(name))
}

fn dist(a: [f64; 3], b: [f64; 3]) -> f64 {
    (0..3).map(|c| (a[c] - b[c]).abs()).fold(0.0, f64::max)
}

fn all_defined(name: &str, cn: &CornerNormals) {
    assert!(cn.undefined.is_empty(), "{name}: {:?}", cn.undefined);
    for n in &cn.normals {
        let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
        assert!((len - 1.0).abs() < 1e-12, "{name}: |n| = {len}");
    }
}

/// libigl's `per_corner_normals(V, F, 20)` and `(…, 60)` (area-weighted) on a sample of
/// corners (`tests/data/reference/geom/corner_normals_<mesh>.csv`, from
/// `make_corner_normals_reference.py`; on both meshes a third of the corners differ between
/// the two angles).
#[test]
fn corner_normals_match_libigl() {
    for mesh in ["spot.obj", "fertility.off"] {
        let soup = data(mesh);
        let by_angle = [20.0f64, 60.0]
            .map(|deg| corner_normals(&soup, NormalWeighting::Area, deg.to_radians()).unwrap());
        let stem = mesh.rsplit_once('.').unwrap().0;
        let (mut rows, mut worst) = (0, 0.0f64);
        for x in reference_rows(&format!("corner_normals_{stem}.csv")) {
            let c = x[0] as usize;
            for (k, cn) in by_angle.iter().enumerate() {
                let want = [x[1 + 3 * k], x[2 + 3 * k], x[3 + 3 * k]];
                let d = dist(cn.normals[c], want);
                worst = worst.max(d);
                // Bit-identical (measured; the README says so): same sums in the same order.
                assert!(
                    d == 0.0,
                    "{mesh}: corner {c}: {:?} vs libigl {want:?}",
                    cn.normals[c]
                );
            }
            rows += 1;
        }
        eprintln!("{mesh}: {rows} corners, worst difference {worst:.1e}");
        assert!(rows >= 600, "{mesh}: {rows} rows");
    }
}

/// At crease π every corner gets its vertex's normal: `vertex_normals` with the same
/// weighting, on triangle meshes. At crease 0 each corner gets its own face's normal on a
/// mesh without coplanar neighbours.
#[test]
fn the_limits_are_vertex_and_face_normals() {
    let mut meshes = vec![
        ("spot.obj", data("spot.obj")),
        ("fertility.off", data("fertility.off")),
    ];
    if let Some(d) = egregium_testkit::shared_meshes() {
        meshes.push(("bunny_ascii.ply", read(&d.join("bunny_ascii.ply"))));
    }
    for (name, soup) in &meshes {
        let tm = TriangleMesh::from_soup(soup).unwrap();
        let g = tm.geometry().unwrap();
        let mut worst = [0.0f64; 2];
        for w in WEIGHTINGS {
            let cn = corner_normals(soup, w, PI).unwrap();
            let vn = &g.vertex_normals(w).normals;
            for (c, &v) in soup.indices.iter().enumerate() {
                let d = dist(cn.normals[c], vn[v as usize]);
                worst[0] = worst[0].max(d);
                // Measured: 3.3e-16 (1.5 ulp of a unit vector's component); 3× that.
                assert!(d <= 1e-15, "{name} {w:?}: corner {c}: {d:e}");
            }
        }
        let cn = corner_normals(soup, NormalWeighting::Area, 0.0).unwrap();
        all_defined(name, &cn);
        let fnorm = g.face_normals();
        for (c, n) in cn.normals.iter().enumerate() {
            let d = dist(*n, fnorm[c / 3]);
            worst[1] = worst[1].max(d);
            // Measured: 3.3e-16, as at π.
            assert!(d <= 1e-15, "{name}: crease 0, corner {c}: {d:e}");
        }
        eprintln!("{name}: worst at π {:.1e}, at 0 {:.1e}", worst[0], worst[1]);
    }
}

/// A cube of quads: below 90° every corner is its face's axis; above, the three faces at a
/// corner average to the diagonal, whatever the weighting (equal areas and angles).
#[test]
fn cube_corners_are_sharp_below_ninety_degrees() {
    let soup = cube_quads();
    let centre = [0.5; 3];
    for w in WEIGHTINGS {
        let sharp = corner_normals(&soup, w, 80f64.to_radians()).unwrap();
        let smooth = corner_normals(&soup, w, 100f64.to_radians()).unwrap();
        all_defined("cube", &sharp);
        for (c, &v) in soup.indices.iter().enumerate() {
            let p = soup.positions[v as usize];
            let out = [0, 1, 2].map(|k| (p[k] - centre[k]).signum());
            let diag = out.map(|x| x / 3f64.sqrt());
            assert!(dist(smooth.normals[c], diag) < 1e-15, "{w:?} corner {c}");
            // The sharp normal is one of the three axes pointing out of the cube.
            let n = sharp.normals[c];
            let k = (0..3).find(|&k| n[k].abs() > 0.5).unwrap();
            let mut axis = [0.0; 3];
            axis[k] = out[k];
            assert!(dist(n, axis) < 1e-15, "{w:?} corner {c}: {n:?}");
        }
    }
}

/// A degenerate triangle takes its vertices' normals from the other faces and gives them
/// nothing; a vertex whose faces are all degenerate has no normal.
#[test]
fn degenerate_polygons_borrow_their_vertex_normals() {
    let p = vec![
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [2.0, 0.0, 0.0],
        [5.0, 5.0, 5.0],
    ];
    // Face 1 is collinear (0, 3, 1); face 2 a segment (two corners); face 3 repeats 4.
    let soup = PolygonSoup::from_polygons(
        p,
        &[vec![0, 1, 2], vec![0, 3, 1], vec![1, 3], vec![4, 4, 4]],
    );
    let cn = corner_normals(&soup, NormalWeighting::Area, 0.1).unwrap();
    let z = [0.0, 0.0, 1.0];
    for c in 0..3 {
        assert_eq!(cn.normals[c], z);
    }
    // Face 1: vertices 0 and 1 have face 0's normal; vertex 3 has none.
    assert_eq!(cn.normals[3], z);
    assert_eq!(cn.normals[5], z);
    assert!(cn.normals[4].iter().all(|x| x.is_nan()));
    assert_eq!(cn.normals[6], z);
    assert_eq!(cn.undefined, vec![4, 7, 8, 9, 10]);
}

/// Non-manifold meshes need no half-edge structure: every corner with a non-degenerate
/// polygon gets a unit normal.
#[test]
fn nonmanifold_meshes_have_corner_normals() {
    for name in ["bowtie.off", "truck.obj", "suzanne.obj"] {
        let soup = data(name);
        let cn = corner_normals(&soup, NormalWeighting::Angle, 30f64.to_radians()).unwrap();
        assert_eq!(cn.normals.len(), soup.indices.len());
        for (c, n) in cn.normals.iter().enumerate() {
            assert_eq!(
                n[0].is_nan(),
                cn.undefined.binary_search(&c).is_ok(),
                "{name}"
            );
        }
        assert!(
            cn.undefined.len() * 100 <= soup.indices.len(),
            "{name}: {}",
            cn.undefined.len()
        );
    }
}

/// A cone of `n` sides: apex 0 at height `h`, rim vertices 1..=n on the unit circle.
fn cone(n: usize, h: f64) -> PolygonSoup {
    let mut p = vec![[0.0, 0.0, h]];
    for k in 0..n {
        let a = k as f64 / n as f64 * std::f64::consts::TAU;
        p.push([a.cos(), a.sin(), 0.0]);
    }
    let t: Vec<[u32; 3]> = (0..n)
        .map(|k| [0, 1 + k as u32, 1 + ((k + 1) % n) as u32])
        .collect();
    PolygonSoup::from_triangles(p, &t)
}

/// The apex of a many-sided cone (every face at it, with distinct normals): each apex corner
/// sums the faces within the crease angle, as the direct definition does, and the whole
/// takes milliseconds (the direct pass over the fan for every corner took 12 s at 80 000
/// sides: `deg²`).
#[test]
fn a_high_valence_vertex_is_summed_in_a_tree() {
    let mut worst = 0.0f64;
    for (n, crease) in [(49, 0.5), (500, 0.3), (4000, 0.05), (4000, PI), (4000, 0.0)] {
        let soup = cone(n, 0.7);
        for w in WEIGHTINGS {
            let cn = corner_normals(&soup, w, crease).unwrap();
            all_defined("cone", &cn);
            // The direct definition at the apex (corner 3f of face f).
            let fnorm: Vec<([f64; 3], f64)> = soup
                .polygons()
                .map(|f| {
                    let q = f
                        .iter()
                        .map(|&v| soup.positions[v as usize])
                        .collect::<Vec<_>>();
                    let (a, b) = (
                        [0, 1, 2].map(|k| q[1][k] - q[0][k]),
                        [0, 1, 2].map(|k| q[2][k] - q[0][k]),
                    );
                    let x = [
                        a[1] * b[2] - a[2] * b[1],
                        a[2] * b[0] - a[0] * b[2],
                        a[0] * b[1] - a[1] * b[0],
                    ];
                    let len = (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]).sqrt();
                    let angle = len.atan2(a[0] * b[0] + a[1] * b[1] + a[2] * b[2]);
                    let weight = match w {
                        NormalWeighting::Uniform => 1.0,
                        NormalWeighting::Area => 0.5 * len,
                        NormalWeighting::Angle => angle,
                    };
                    (x.map(|c| c / len), weight)
                })
                .collect();
            let cos = if crease == PI {
                f64::NEG_INFINITY
            } else {
                crease.cos()
            };
            for (f, &(nf, _)) in fnorm.iter().enumerate().step_by(7) {
                let mut s = [0.0; 3];
                for (g, &(ng, wg)) in fnorm.iter().enumerate() {
                    let d = nf[0] * ng[0] + nf[1] * ng[1] + nf[2] * ng[2];
                    if f == g || d >= cos {
                        (0..3).for_each(|k| s[k] += wg * ng[k]);
                    }
                }
                let len = (s[0] * s[0] + s[1] * s[1] + s[2] * s[2]).sqrt();
                let want = s.map(|c| c / len);
                // Summed in another order: a few rounding errors of a unit vector (measured
                // 1.1e-15 at 4000 sides).
                let d = dist(cn.normals[3 * f], want);
                worst = worst.max(d);
                assert!(
                    d <= 5e-15,
                    "{n} sides, crease {crease}, {w:?}, face {f}: {d:e}"
                );
            }
        }
    }
    eprintln!("cone apexes: worst difference from the direct sums {worst:.1e}");
    // Degenerate triangles at a high-valence apex take the apex's normal over all faces
    // (the one every apex corner has at π), and change no other corner's beyond rounding.
    let plain = cone(300, 0.7);
    let mut polys: Vec<Vec<u32>> = plain.polygons().map(<[u32]>::to_vec).collect();
    polys.extend((1..=20).map(|k| vec![0, k, k]));
    let soup = PolygonSoup::from_polygons(plain.positions.clone(), &polys);
    for w in WEIGHTINGS {
        let at_pi = corner_normals(&soup, w, PI).unwrap().normals[0];
        let cn = corner_normals(&soup, w, 0.2).unwrap();
        let before = corner_normals(&plain, w, 0.2).unwrap();
        // The apex's tree is built over more entries (zero ones): other sums, in another
        // order, so equal to rounding.
        for (c, (a, b)) in cn.normals.iter().zip(&before.normals).enumerate() {
            assert!(dist(*a, *b) <= 5e-15, "{w:?} corner {c}: {a:?} vs {b:?}");
        }
        for f in 300..320 {
            assert_eq!(cn.normals[3 * f], at_pi, "{w:?} face {f}");
        }
    }
    let soup = cone(200_000, 0.7);
    let t = std::time::Instant::now();
    let cn = corner_normals(&soup, NormalWeighting::Area, 0.3).unwrap();
    all_defined("cone", &cn);
    // Measured ≈ 0.1 s; the direct pass would take minutes.
    assert!(t.elapsed().as_secs_f64() < 10.0, "{:?}", t.elapsed());
}

/// Angle weighting on a non-convex polygon: the reflex corner of an L-shaped hexagon weighs
/// its interior angle 3π/2, not the π/2 between its edge vectors.
#[test]
fn reflex_corners_weigh_their_interior_angle() {
    let p = vec![
        [0.0, 0.0, 0.0],
        [2.0, 0.0, 0.0],
        [2.0, 1.0, 0.0],
        [1.0, 1.0, 0.0],
        [1.0, 2.0, 0.0],
        [0.0, 2.0, 0.0],
        [1.0, 1.0, -1.0],
    ];
    // The L (normal +z) and a vertical triangle at its reflex corner 3 (normal +x).
    let soup = PolygonSoup::from_polygons(p, &[vec![0, 1, 2, 3, 4, 5], vec![3, 6, 4]]);
    let cn = corner_normals(&soup, NormalWeighting::Angle, PI).unwrap();
    // At vertex 3: 3π/2 · z + (π/2) · x (the triangle is right-angled at 3); the angle
    // between the edge vectors would give π/2 · z, the normal (x + z)/√2.
    let (a, b) = (PI / 2.0, 1.5 * PI);
    let len = (a * a + b * b).sqrt();
    let want = [a / len, 0.0, b / len];
    assert!(
        dist(cn.normals[3], want) < 1e-15,
        "{:?} vs {want:?}",
        cn.normals[3]
    );
    assert!(dist(cn.normals[6], want) < 1e-15, "{:?}", cn.normals[6]);
}

#[test]
fn bad_angles_and_positions_are_errors() {
    let soup = cube_quads();
    for a in [-0.1, 3.2, f64::NAN] {
        let e = corner_normals(&soup, NormalWeighting::Area, a).unwrap_err();
        assert!(matches!(e, Error::CreaseAngle { .. }), "{a}: {e}");
    }
    let mut bad = soup.clone();
    bad.positions[5][1] = f64::INFINITY;
    let e = corner_normals(&bad, NormalWeighting::Area, 0.5).unwrap_err();
    assert_eq!(e, Error::NonFinitePosition { vertex: 5 });
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(128))]
    /// Arbitrary polygon soups (polygons of 0–6 corners, repeated and shared vertices,
    /// coincident and collinear points on a coarse lattice): no panic, one normal per
    /// corner, unit length or NaN exactly on the listed corners, and at crease π every
    /// corner of a vertex has the same normal.
    #[test]
    fn any_soup_gets_unit_or_listed_normals(
        points in proptest::collection::vec([0i8..3, 0i8..3, 0i8..3], 1..12),
        polys in proptest::collection::vec(proptest::collection::vec(0usize..12, 0..7), 0..12),
        crease in 0.0f64..=PI,
        w in 0usize..3,
    ) {
        let positions: Vec<[f64; 3]> =
            points.iter().map(|p| p.map(f64::from)).collect();
        let n = positions.len();
        let polys: Vec<Vec<u32>> =
            polys.iter().map(|f| f.iter().map(|&v| (v % n) as u32).collect()).collect();
        let soup = PolygonSoup::from_polygons(positions, &polys);
        for c in [crease, PI] {
            let cn = corner_normals(&soup, WEIGHTINGS[w], c).unwrap();
            proptest::prop_assert_eq!(cn.normals.len(), soup.indices.len());
            for (k, x) in cn.normals.iter().enumerate() {
                let listed = cn.undefined.binary_search(&k).is_ok();
                if listed {
                    proptest::prop_assert!(x.iter().all(|c| c.is_nan()));
                } else {
                    let len = (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]).sqrt();
                    proptest::prop_assert!((len - 1.0).abs() < 1e-12, "{:?}", x);
                }
            }
            if c == PI {
                for v in 0..n as u32 {
                    let mut at = soup.indices.iter().zip(&cn.normals).filter(|(u, _)| **u == v);
                    if let Some((_, first)) = at.next() {
                        let bits = first.map(f64::to_bits);
                        proptest::prop_assert!(at.all(|(_, x)| x.map(f64::to_bits) == bits));
                    }
                }
            }
        }
    }
}
