//! Signed distance to meshes: distances and closest points against libigl's
//! `signed_distance` (`bench/sdf_peers.py` → `tests/data/reference/sdf/*.csv`), signs
//! against libigl's pseudonormal sign on a closed mesh, the winding sign on meshes with
//! holes, and the field through marching cubes and sphere tracing.

use egregium_core::diagnose;
use egregium_implicit::{
    GridOptions, Implicit, MeshSdf, Ray, Sign, Winding, polygonize, sphere_trace,
};

struct Reference {
    header: Vec<String>,
    rows: Vec<Vec<f64>>,
}

impl Reference {
    fn read(name: &str) -> Reference {
        let path =
            egregium_testkit::repo_root().join(format!("tests/data/reference/sdf/{name}.csv"));
        let text = std::fs::read_to_string(&path).unwrap();
        let mut lines = text.lines();
        let header = lines
            .next()
            .unwrap()
            .split(',')
            .map(str::to_owned)
            .collect();
        let rows = lines
            .map(|l| l.split(',').map(|x| x.parse::<f64>().unwrap()).collect())
            .collect();
        Reference { header, rows }
    }
    fn col(&self, name: &str) -> usize {
        self.header.iter().position(|h| h == name).unwrap()
    }
}

fn soup(name: &str) -> Option<egregium_core::PolygonSoup> {
    let path = match name {
        "bunny" => egregium_testkit::shared_meshes()?.join("bunny_ascii.ply"),
        "fertility" => egregium_testkit::data("fertility.off"),
        _ => egregium_testkit::data(&format!("{name}.obj")),
    };
    if !path.exists() {
        eprintln!("skipped: {} is missing", path.display());
        return None;
    }
    Some(egregium_io::read(&path).unwrap().soup)
}

/// The diagonal of the box of the referenced vertices (the tolerances' scale).
fn diagonal(s: &egregium_core::PolygonSoup) -> f64 {
    let (tris, _) = s.fan_triangles();
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for t in &tris {
        for &v in t {
            for i in 0..3 {
                lo[i] = lo[i].min(s.positions[v as usize][i]);
                hi[i] = hi[i].max(s.positions[v as usize][i]);
            }
        }
    }
    (0..3).map(|i| (hi[i] - lo[i]).powi(2)).sum::<f64>().sqrt()
}

/// Distances, closest points and faces against libigl; returns the meshes' queries with
/// our fast-winding and pseudonormal signed distances and the reference's columns.
fn check_distances(name: &str) -> Option<(Reference, Vec<f64>, Vec<f64>)> {
    let s = soup(name)?;
    let diag = diagonal(&s);
    let sdf = MeshSdf::from_soup(&s, Sign::default()).unwrap();
    let pn = MeshSdf::from_soup(&s, Sign::Pseudonormal).unwrap();
    let r = Reference::read(name);
    let (d, cx, f) = (r.col("distance"), r.col("closest_x"), r.col("face"));
    let (mut worst_d, mut worst_c, mut other_face) = (0.0f64, 0.0f64, 0);
    let (mut fast, mut pseudo) = (Vec::new(), Vec::new());
    for row in &r.rows {
        let q = sdf.query([row[0], row[1], row[2]]).unwrap();
        worst_d = worst_d.max((q.distance.abs() - row[d]).abs());
        for i in 0..3 {
            worst_c = worst_c.max((q.closest[i] - row[cx + i]).abs());
        }
        if q.face as f64 != row[f] {
            other_face += 1;
        }
        fast.push(q.distance);
        pseudo.push(pn.value([row[0], row[1], row[2]]));
    }
    eprintln!(
        "{name}: distance {:.2e}, closest point {:.2e} of the diagonal; {other_face} of {} \
         closest faces differ from libigl's",
        worst_d / diag,
        worst_c / diag,
        r.rows.len()
    );
    // the tolerance: libigl's magnitudes to 1e-9 of the bounding-box diagonal
    assert!(worst_d < 1e-9 * diag, "{name}: distance {worst_d}");
    // the same closest point (a tie between faces at one point, an edge, may pick another
    // face: the point is what must agree)
    assert!(worst_c < 1e-9 * diag, "{name}: closest point {worst_c}");
    Some((r, fast, pseudo))
}

#[test]
fn fertility_equals_libigl_and_every_sign_agrees() {
    let Some((r, fast, pseudo)) = check_distances("fertility") else {
        return;
    };
    let ps = r.col("pseudonormal_sign");
    for (k, row) in r.rows.iter().enumerate() {
        if fast[k].abs() < 1e-9 {
            continue; // on the surface the sign is immaterial
        }
        // a closed, oriented mesh: libigl's pseudonormal sign, ours and the winding sign
        assert_eq!(pseudo[k].signum(), row[ps], "query {k}: pseudonormal");
        assert_eq!(fast[k].signum(), row[ps], "query {k}: winding");
    }
}

/// On a mesh with holes the sign follows the exact winding number (inside where `|w| > ½`),
/// wherever the fast approximation's error cannot flip it.
fn winding_sign_follows_libigl(name: &str) {
    let Some((r, fast, _)) = check_distances(name) else {
        return;
    };
    let we = r.col("winding_exact");
    let mut inside = 0;
    for (k, row) in r.rows.iter().enumerate() {
        let w = row[we].abs();
        if (w - 0.5).abs() < 0.01 {
            continue; // within 10× the fast mode's error of the threshold
        }
        assert_eq!(fast[k] < 0.0, w > 0.5, "query {k}: w = {}", row[we]);
        inside += usize::from(w > 0.5);
    }
    assert!(inside > 50, "{name}: only {inside} queries inside");
}

#[test]
fn suzanne_with_holes_gets_the_winding_sign() {
    winding_sign_follows_libigl("suzanne");
}

#[test]
fn the_bunny_with_five_holes_gets_the_winding_sign() {
    winding_sign_follows_libigl("bunny");
}

#[test]
fn a_sphere_with_holes_keeps_its_inside() {
    // an icosphere with 12 triangles removed: the winding sign still puts every point well
    // inside the sphere inside and every point well outside outside
    let s = egregium_testkit::icosphere(3, 1.0);
    let (mut tris, _) = s.fan_triangles();
    for k in (0..12).rev() {
        tris.remove(k * 97);
    }
    for (sign, tol) in [(Sign::default(), 0.0), (Sign::Winding(Winding::EXACT), 0.0)] {
        let sdf = MeshSdf::new(&s.positions, &tris, sign).unwrap();
        let mut rng = 0x9e37_79b9_7f4a_7c15u64;
        for _ in 0..2000 {
            let p: [f64; 3] = std::array::from_fn(|_| {
                rng ^= rng << 13;
                rng ^= rng >> 7;
                rng ^= rng << 17;
                ((rng >> 11) as f64 / (1u64 << 53) as f64) * 4.0 - 2.0
            });
            let r = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
            if (0.9..=1.1).contains(&r) {
                continue;
            }
            let v = sdf.value(p);
            assert_eq!(v < tol, r < 1.0, "{sign:?} at r = {r}: {v}");
        }
    }
}

#[test]
fn a_mesh_sdf_polygonizes_and_sphere_traces() {
    let s = egregium_testkit::icosphere(4, 1.0);
    let sdf = MeshSdf::from_soup(&s, Sign::default()).unwrap();
    assert_eq!(sdf.lipschitz(), Some(1.0));
    let b = sdf.bounds().unwrap();
    let grown = [b[0].map(|x| x - 0.1), b[1].map(|x| x + 0.1)];
    let mesh = polygonize(&sdf, grown, [40; 3], &GridOptions::default()).unwrap();
    let d = diagnose(&mesh);
    assert!(d.is_watertight && d.is_edge_manifold, "{d:?}");
    assert_eq!(d.genus, Some(0));
    // the icosphere's volume is within 1 % of the ball's; the grid's cells are 0.055
    let want = 4.0 / 3.0 * std::f64::consts::PI;
    assert!((d.volume - want).abs() < 0.03 * want, "{}", d.volume);
    // sphere tracing from outside along -x meets the mesh where the BVH's ray does
    let ray = Ray::new([3.0, 0.013, 0.021], [-1.0, 0.0, 0.0]).unwrap();
    let hit = sphere_trace(&sdf, &ray, 10.0, 1e-10, 1000).unwrap();
    let exact = sdf
        .bvh()
        .first_hit(&egregium_spatial::Ray::new(ray.origin, ray.direction).unwrap())
        .unwrap();
    assert!((hit.t - exact.t).abs() < 1e-9, "{} {}", hit.t, exact.t);
    // the gradient is the unit direction away from the closest point
    let g = sdf.gradient([0.0, 0.0, 2.0]);
    assert!((g[2] - 1.0).abs() < 1e-12 && g[0].abs() < 1e-12, "{g:?}");
    let g = sdf.gradient([0.01, 0.02, 0.3]);
    // inside, f = −d grows towards the surface: the gradient points outward here too
    assert!(g[2] > 0.99, "{g:?}");
    // batches: the same answers in the points' order, whatever the threads
    let pts: Vec<[f64; 3]> = (0..500)
        .map(|i| {
            let t = i as f64 * 0.37;
            [1.5 * t.sin(), 1.3 * (0.7 * t).cos(), 0.01 * i as f64 - 2.5]
        })
        .collect();
    let one: Vec<_> = pts.iter().map(|&p| sdf.query(p).unwrap()).collect();
    assert_eq!(sdf.query_batch(&pts, 1).unwrap(), one);
    assert_eq!(sdf.query_batch(&pts, 3).unwrap(), one);
    let d: Vec<f64> = one.iter().map(|q| q.distance).collect();
    assert_eq!(sdf.signed_distances(&pts, 2).unwrap(), d);
    let w = sdf.winding_numbers(&pts, Winding::EXACT, 0).unwrap();
    for (k, p) in pts.iter().enumerate() {
        assert_eq!(w[k], sdf.winding_number(*p, Winding::EXACT).unwrap());
    }
    let mut bad = pts.clone();
    bad[7][1] = f64::NAN;
    let e = sdf.query_batch(&bad, 0).unwrap_err().to_string();
    assert!(e.contains("= 7"), "{e}");
    assert!(sdf.query_batch(&[], 0).unwrap().is_empty());
    // the grid holds the values
    let grid = sdf
        .grid(grown, [5, 6, 7], &GridOptions::default(), 2)
        .unwrap();
    let [nx, ny, _] = grid.dims();
    let sp = grid.spacing();
    let (i, j, k) = (3, 4, 5);
    let p = [0, 1, 2].map(|a| grown[0][a] + [i, j, k][a] as f64 * sp[a]);
    assert_eq!(grid.values()[i + nx * (j + ny * k)], sdf.value(p));
}

#[test]
fn bad_meshes_are_errors_and_bad_points_have_no_answer() {
    let p = [[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];
    assert!(MeshSdf::new(&p, &[], Sign::default()).is_err());
    let e = MeshSdf::new(&p, &[[0, 1, 3]], Sign::default()).unwrap_err();
    assert!(e.to_string().contains("vertex 3"), "{e}");
    let nan = [[0.0; 3], [f64::NAN, 0.0, 0.0], [0.0, 1.0, 0.0]];
    assert!(MeshSdf::new(&nan, &[[0, 1, 2]], Sign::Pseudonormal).is_err());
    let sdf = MeshSdf::new(&p, &[[0, 1, 2], [0, 0, 1]], Sign::Pseudonormal).unwrap();
    assert!(sdf.query([f64::NAN, 0.0, 0.0]).is_none());
    assert!(sdf.value([f64::INFINITY, 0.0, 0.0]).is_nan());
    // a single triangle: the side its normal points to is outside
    assert_eq!(sdf.value([0.25, 0.25, 1.0]), 1.0);
    assert_eq!(sdf.value([0.25, 0.25, -1.0]), -1.0);
    // a mesh of degenerate triangles only (collinear corners, a repeated index): the
    // distance is to their segments, the winding number 0, every point outside
    let line = [[0.0; 3], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0]];
    for sign in [
        Sign::default(),
        Sign::Winding(Winding::EXACT),
        Sign::Pseudonormal,
    ] {
        let d = MeshSdf::new(&line, &[[0, 1, 2], [1, 1, 2]], sign).unwrap();
        let q = d.query([1.5, 2.0, 0.0]).unwrap();
        assert_eq!(
            (q.distance, q.closest, q.winding_number),
            (2.0, [1.5, 0.0, 0.0], 0.0)
        );
        assert_eq!(d.value([1.0, 0.0, -3.0]), 3.0, "{sign:?}");
    }
    // a grid over the cap is refused before allocating
    let huge = sdf.grid(
        [[0.0; 3], [1.0; 3]],
        [1 << 20; 3],
        &GridOptions::default(),
        0,
    );
    assert!(huge.is_err());
}
