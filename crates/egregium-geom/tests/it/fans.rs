//! Curvature at every vertex that has area (issue 13, point 1): bad-but-readable meshes
//! (pinched cones, faces back to back, bowties, needles, two tetrahedra sharing a face) and
//! every real mesh get finite `gaussian`, `mean`, `k1` and `k2` wherever the mixed Voronoi
//! area is positive, and a non-manifold vertex's row combines its fans by the documented
//! rule (integrated values add up, pointwise ones are sums over the summed area).

use std::f64::consts::TAU;

use egregium_core::{PolygonSoup, VertexId};
use egregium_geom::curvature::{euler_characteristic_of_faces, total_angle_defect};
use egregium_geom::{MassKind, NormalFallback, TriangleMesh, curvatures, principal_curvatures};

use crate::{data_mesh, read};

/// A cone of `n` sides: apex `apex`, base ring of radius `r` at height `apex.z + h`,
/// capped by a fan around a base centre, outward wound. Vertex ids start at `first`, the
/// apex given separately (so two cones can share it).
fn cone(p: &mut Vec<[f64; 3]>, f: &mut Vec<[u32; 3]>, apex: u32, n: u32, r: f64, h: f64) {
    let a = p[apex as usize];
    let first = p.len() as u32;
    for i in 0..n {
        let t = TAU * f64::from(i) / f64::from(n);
        p.push([a[0] + r * t.cos(), a[1] + r * t.sin(), a[2] + h]);
    }
    let centre = p.len() as u32;
    p.push([a[0], a[1], a[2] + h]);
    for i in 0..n {
        let (u, w) = (first + i, first + (i + 1) % n);
        // Outward: the side faces look away from the axis, the cap away from the apex.
        if h > 0.0 {
            f.push([apex, w, u]);
            f.push([centre, u, w]);
        } else {
            f.push([apex, u, w]);
            f.push([centre, w, u]);
        }
    }
}

/// Two closed cones touching at their apex (vertex 0): a pinched vertex with two closed
/// fans, of heights `h_up` and `h_down`.
fn pinched_cones(h_up: f64, h_down: f64) -> PolygonSoup {
    let mut p = vec![[0.0; 3]];
    let mut f = Vec::new();
    cone(&mut p, &mut f, 0, 12, 1.0, h_up);
    cone(&mut p, &mut f, 0, 9, 0.7, -h_down);
    PolygonSoup::from_triangles(p, &f)
}

/// A jittered height field and the same triangles reversed on the same vertices: a sheet
/// of zero thickness whose area-weighted normals cancel at every vertex.
fn back_to_back() -> PolygonSoup {
    let mut s = egregium_testkit::grid(5, 4);
    for (k, q) in s.positions.iter_mut().enumerate() {
        q[2] = 0.1 * (q[0] * 0.7).sin() * (q[1] * 0.9).cos() + 1e-3 * ((k * 7) % 5) as f64;
    }
    let mut tris: Vec<[u32; 3]> = (0..s.n_faces())
        .map(|i| {
            let t = s.polygon(i);
            [t[0], t[1], t[2]]
        })
        .collect();
    let back: Vec<[u32; 3]> = tris.iter().map(|t| [t[0], t[2], t[1]]).collect();
    tris.extend(back);
    PolygonSoup::from_triangles(s.positions, &tris)
}

/// Fans of triangles around vertex 0 meeting only there (a bowtie of three fans, one of
/// them folded back over another), plus a lone needle triangle through it.
fn bowties_and_needles() -> PolygonSoup {
    let mut p = vec![[0.0, 0.0, 0.0]];
    let mut f = Vec::new();
    for (k, z) in [(0u32, 0.3), (1, -0.2), (2, 0.1)] {
        let base = p.len() as u32;
        let t0 = TAU * f64::from(k) / 3.0;
        for j in 0..4 {
            let t = t0 + 0.35 * f64::from(j);
            p.push([t.cos(), t.sin(), z * f64::from(j)]);
        }
        for j in 0..3 {
            f.push([0, base + j, base + j + 1]);
        }
    }
    // A folded copy of the first fan's faces, reversed: back to back with it.
    f.push([0, 2, 1]);
    // Needles: a triangle of height 1e-9 on a unit base, and one of height 1e-16 (its sine
    // is below the degeneracy threshold: no normal, no cotangent, but it has area; its
    // apex is in no other face).
    let n = p.len() as u32;
    p.extend([
        [2.0, 0.0, 0.0],
        [3.0, 0.0, 0.0],
        [2.5, 1e-9, 0.0],
        [2.5, 1e-16, 0.0],
    ]);
    f.push([n, n + 1, n + 2]);
    f.push([n + 3, n + 1, n]);
    PolygonSoup::from_triangles(p, &f)
}

/// Two tetrahedra on either side of a shared triangle, as an STL would weld them: the shared
/// face appears twice, back to back, and its edges have four faces each.
fn tetrahedra_back_to_back() -> PolygonSoup {
    let p = vec![
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.3, 0.3, 1.0],
        [0.3, 0.3, -0.8],
    ];
    let up = [[0, 2, 1], [0, 1, 3], [1, 2, 3], [2, 0, 3]];
    let down = [[0, 1, 2], [0, 4, 1], [1, 4, 2], [2, 4, 0]];
    let tris: Vec<[u32; 3]> = up.iter().chain(&down).copied().collect();
    PolygonSoup::from_triangles(p, &tris)
}

/// Every vertex with positive area has finite values; every other one is listed.
fn check_finite_where_area(name: &str, tm: &TriangleMesh) {
    let g = tm.geometry().unwrap();
    let c = curvatures(&g);
    let pc = principal_curvatures(&g);
    let area = g.vertex_areas(MassKind::MixedVoronoi);
    let mut n_checked = 0;
    for (v, &a) in area.iter().enumerate() {
        let vals = [c.gaussian[v], c.mean[v], pc.k1[v], pc.k2[v]];
        if a > 0.0 {
            n_checked += 1;
            assert!(
                vals.iter().all(|x| x.is_finite()),
                "{name}: vertex {v} (area {a:e}): K, H, k1, k2 = {vals:?}"
            );
            assert!(pc.k1[v] >= pc.k2[v], "{name}: vertex {v}");
        } else {
            assert!(
                c.undefined.iter().any(|(u, _)| u.idx() == v),
                "{name}: vertex {v} without area is not listed"
            );
        }
    }
    // Gauss–Bonnet over the file's vertices: the fans' defects add up.
    let chi = euler_characteristic_of_faces(&g) as f64;
    assert!(
        (total_angle_defect(&g) - TAU * chi).abs() < 1e-9,
        "{name}: Gauss–Bonnet"
    );
    println!(
        "{name}: {n_checked} vertices with area finite; {} fallback normals, {} without \
         directions, {} split fans",
        c.normal_fallbacks.len(),
        pc.no_direction.len(),
        tm.report.n_split_vertices
    );
}

#[test]
fn bad_but_readable_meshes_have_curvature_wherever_they_have_area() {
    let cases = [
        ("pinched cones", pinched_cones(1.0, 0.6)),
        ("back to back", back_to_back()),
        ("bowties and needles", bowties_and_needles()),
        ("tetrahedra back to back", tetrahedra_back_to_back()),
    ];
    for (name, soup) in &cases {
        let tm = TriangleMesh::from_soup(soup).unwrap();
        check_finite_where_area(name, &tm);
    }
    // The sheet's area-weighted and angle-weighted normals cancel exactly at every vertex:
    // each takes the largest face's normal.
    let tm = TriangleMesh::from_soup(&cases[1].1).unwrap();
    let c = curvatures(&tm.geometry().unwrap());
    assert!(!c.normal_fallbacks.is_empty());
    assert!(
        c.normal_fallbacks
            .iter()
            .all(|(_, w)| *w == NormalFallback::LargestFace)
    );
    // The flat needle's apex has area but no face with a normal: H = 0, no directions.
    let tm = TriangleMesh::from_soup(&cases[2].1).unwrap();
    let g = tm.geometry().unwrap();
    let apex = g.n_vertices() - 1;
    assert_eq!(
        principal_curvatures(&g).no_direction,
        [VertexId(apex as u32)]
    );
    let c = curvatures(&g);
    assert_eq!(c.mean[apex], 0.0);
    assert!(
        c.normal_fallbacks
            .contains(&(VertexId(apex as u32), NormalFallback::NoFace))
    );
}

#[test]
fn real_meshes_have_curvature_wherever_they_have_area() {
    for name in [
        "cow.obj",
        "suzanne.obj",
        "truck.obj",
        "bowtie.off",
        "spot.obj",
    ] {
        check_finite_where_area(name, &data_mesh(name));
    }
    let Some(dir) = egregium_testkit::shared_meshes() else {
        println!("skipped the meshes of ../shared/meshes: the folder is absent");
        return;
    };
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("");
        if !["obj", "ply", "stl", "off"].contains(&ext) {
            continue;
        }
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        let tm = TriangleMesh::from_soup(&read(&path)).unwrap();
        check_finite_where_area(&name, &tm);
        n += 1;
    }
    assert_eq!(n, 15, "the 15 meshes of ../shared/meshes");
}

/// The apex of two cones is one file vertex whose values combine its two fans: the defects
/// and areas add up, `H` is the area-weighted mean of the fans' (not the first fan's), and
/// `k1`, `k2` likewise.
#[test]
fn a_pinched_vertex_combines_its_fans() {
    let tm = TriangleMesh::from_soup(&pinched_cones(1.0, 0.6)).unwrap();
    assert_eq!(tm.report.n_split_vertices, 1);
    let g = tm.geometry().unwrap();
    let s = g.split();
    let fans = [0usize, g.n_vertices()]; // the apex and its split-off fan
    assert_eq!(tm.mesh.vertex_origin(VertexId(fans[1] as u32)), VertexId(0));
    let (cf, cs) = (curvatures(&g), curvatures(s));
    let (pf, ps) = (principal_curvatures(&g), principal_curvatures(s));
    let a: Vec<f64> = fans.iter().map(|&v| cs.area[v]).collect();
    let sum_a = a[0] + a[1];
    // Same terms, summed in another order: a few ulps.
    let close = |x: f64, y: f64| (x - y).abs() <= 1e-13 * x.abs().max(y.abs()).max(1.0);
    assert!(close(cf.area[0], sum_a));
    assert!(close(
        cf.angle_defect[0],
        cs.angle_defect[0] + cs.angle_defect[fans[1]]
    ));
    assert!(close(cf.gaussian[0], cf.angle_defect[0] / sum_a));
    let h = (a[0] * cs.mean[0] + a[1] * cs.mean[fans[1]]) / sum_a;
    assert!(close(cf.mean[0], h), "{} vs {h}", cf.mean[0]);
    let k1 = (a[0] * ps.k1[0] + a[1] * ps.k1[fans[1]]) / sum_a;
    assert!(close(pf.k1[0], k1), "{} vs {k1}", pf.k1[0]);
    // Both tips are convex (H > 0) and differ, so the mean lies strictly between them.
    let (h0, h1) = (cs.mean[0], cs.mean[fans[1]]);
    assert!(h0 > 0.0 && h1 > 0.0 && h0 != h1, "{h0} {h1}");
    assert!(cf.mean[0] > h0.min(h1) && cf.mean[0] < h0.max(h1));
    // Directions come from the fan with the most area.
    let big = if a[0] >= a[1] { 0 } else { fans[1] };
    assert_eq!(pf.d1[0], ps.d1[big]);
    assert!(cf.undefined.is_empty());
}

/// A face wound against its neighbours is a winding conflict: the half-edge build cuts its
/// sides, which would leave its corners with open fans and one-sided mean and principal
/// curvatures (H ≈ 0.8 instead of 1 on a unit icosphere). The estimators run on the
/// consistently wound triangles instead, so its corners get the values of the mesh
/// without the defect, to rounding, and the outward orientation of the majority.
#[test]
fn a_flipped_face_does_not_change_the_curvatures() {
    let good = egregium_testkit::icosphere(3, 1.0);
    let mut bad = good.clone();
    let f = 17 * 3;
    bad.indices.swap(f + 1, f + 2);
    let (tg, tb) = (
        TriangleMesh::from_soup(&good).unwrap(),
        TriangleMesh::from_soup(&bad).unwrap(),
    );
    assert!(!tb.report.winding_conflicts.is_empty());
    let (gg, gb) = (tg.geometry().unwrap(), tb.geometry().unwrap());
    let (cg, cb) = (curvatures(&gg), curvatures(&gb));
    let (pg, pb) = (principal_curvatures(&gg), principal_curvatures(&gb));
    let mut worst = 0.0f64;
    for v in 0..gg.n_vertices() {
        for (x, y) in [
            (cg.mean[v], cb.mean[v]),
            (cg.gaussian[v], cb.gaussian[v]),
            (pg.k1[v], pb.k1[v]),
            (pg.k2[v], pb.k2[v]),
        ] {
            worst = worst.max((x - y).abs());
        }
    }
    // The same triangles up to the one face's corner order: the values agree to rounding.
    assert!(worst < 1e-12, "worst difference {worst:e}");
    for &v in &bad.indices[f..f + 3] {
        let v = v as usize;
        assert!((cb.mean[v] - 1.0).abs() < 0.05, "H = {}", cb.mean[v]);
    }
}
