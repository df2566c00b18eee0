//! Bad geometry: zero-area faces, isolated vertices, non-manifold meshes, non-finite
//! positions. Finite values or a reported reason, never a silent NaN, never a panic.

use egregium_core::{PolygonSoup, VertexId};
use egregium_geom::curvature::{euler_characteristic_of_faces, total_angle_defect};
use egregium_geom::{
    Curvatures, Error, Geometry, MAX_COORDINATE, MassKind, NormalWeighting, RobustOptions,
    TriangleMesh, Undefined, curvatures, robust_laplacian,
};

use crate::{data_mesh, shared_mesh};

/// Every NaN of the curvatures is at a listed vertex, every listed vertex has a NaN, and the
/// Laplacian, masses and normals are finite wherever they are defined.
fn check_reported(name: &str, g: &Geometry<'_>, c: &Curvatures) {
    let listed: std::collections::HashMap<u32, Undefined> =
        c.undefined.iter().map(|(v, w)| (v.0, *w)).collect();
    for v in 0..g.n_vertices() {
        let vals = [c.angle_defect[v], c.gaussian[v], c.mean[v]];
        match listed.get(&(v as u32)) {
            None => assert!(vals.iter().all(|x| x.is_finite()), "{name} v{v}: {vals:?}"),
            Some(Undefined::Isolated) => assert!(vals.iter().all(|x| x.is_nan())),
            Some(_) => assert!(vals.iter().any(|x| x.is_nan())),
        }
        assert!(c.area[v].is_finite() && c.area[v] >= 0.0);
    }
    assert!(
        g.cotan_laplacian().val().iter().all(|x| x.is_finite()),
        "{name}"
    );
    for w in [
        NormalWeighting::Uniform,
        NormalWeighting::Area,
        NormalWeighting::Angle,
    ] {
        let n = g.vertex_normals(w);
        let bad: Vec<VertexId> = (0..g.n_vertices())
            .filter(|&v| !n.normals[v].iter().all(|x| x.is_finite()))
            .map(|v| VertexId(v as u32))
            .collect();
        assert_eq!(bad, n.undefined, "{name} {w:?}");
    }
}

/// A unit square (two triangles) plus a collinear triangle on its edge 0–1 (vertex 4 on
/// the segment) and a triangle with two equal positions (5 = 6).
pub fn square_with_slivers() -> PolygonSoup {
    let p = vec![
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [1.0, 1.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.5, 0.0, 0.0],
        [3.0, 3.0, 0.0],
        [3.0, 3.0, 0.0],
    ];
    PolygonSoup::from_triangles(p, &[[0, 1, 2], [0, 2, 3], [1, 0, 4], [2, 5, 6]])
}

#[test]
fn zero_area_faces_contribute_nothing() {
    let soup = square_with_slivers();
    let m = TriangleMesh::from_soup(&soup).unwrap();
    let g = m.geometry().unwrap();
    assert_eq!(
        g.degenerate_faces(),
        vec![egregium_core::FaceId(2), egregium_core::FaceId(3)]
    );
    let c = curvatures(&g);
    check_reported("degenerate", &g, &c);
    // Vertex 2 touches the square and the sliver [2, 5, 6] through a vertex only: the
    // half-edge mesh splits it, and its fan 7 keeps the sliver. Vertices 4, 5, 6 (and the
    // fan 7) have only zero-area faces: no normal, zero area. In the file's vertices,
    // vertex 2 is one vertex with the square's normal.
    assert_eq!(m.mesh.n_vertices(), 8);
    let n = g.vertex_normals(NormalWeighting::Area);
    assert_eq!(n.undefined, vec![VertexId(4), VertexId(5), VertexId(6)]);
    for v in 0..4 {
        assert_eq!(n.normals[v], [0.0, 0.0, 1.0]);
    }
    let split = g.split().vertex_normals(NormalWeighting::Area);
    assert_eq!(
        split.undefined,
        vec![VertexId(4), VertexId(5), VertexId(6), VertexId(7)]
    );
    assert!(c.undefined.contains(&(VertexId(5), Undefined::ZeroArea)));
    // The square's Laplacian is unchanged by the degenerate faces.
    let sq = TriangleMesh::from_soup(&PolygonSoup::from_triangles(
        soup.positions[..4].to_vec(),
        &[[0, 1, 2], [0, 2, 3]],
    ))
    .unwrap();
    let gs = sq.geometry().unwrap();
    for i in 0..4 {
        for j in 0..4 {
            assert_eq!(
                g.cotan_laplacian().get(i, j),
                gs.cotan_laplacian().get(i, j)
            );
        }
    }
    // Masses still sum to the area.
    let s: f64 = g.vertex_areas(MassKind::MixedVoronoi).iter().sum();
    assert!((s - 1.0).abs() < 1e-15);
    // The degenerate faces' angles still sum to π: Gauss–Bonnet holds (two disks, χ = 2).
    assert_eq!(euler_characteristic_of_faces(&g), 2);
    assert!((total_angle_defect(&g) - 2.0 * std::f64::consts::TAU).abs() < 1e-12);
}

#[test]
fn isolated_vertices_are_reported() {
    let mut soup = egregium_testkit::octahedron();
    soup.positions.push([9.0, 9.0, 9.0]);
    soup.positions.push([f64::NAN, 0.0, 0.0]); // unreferenced: never read
    let m = TriangleMesh::from_soup(&soup).unwrap();
    let g = m.geometry().unwrap();
    let c = curvatures(&g);
    assert_eq!(
        c.undefined,
        vec![
            (VertexId(6), Undefined::Isolated),
            (VertexId(7), Undefined::Isolated)
        ]
    );
    check_reported("octahedron+2", &g, &c);
    assert_eq!(c.area[6], 0.0);
    assert_eq!(euler_characteristic_of_faces(&g), 2);
    assert!((total_angle_defect(&g) - 4.0 * std::f64::consts::PI).abs() < 1e-12);
}

/// Coordinates beyond ±MAX_COORDINATE are refused by name, where areas would overflow (and
/// were reported as zero-area faces); the whole f32 range is accepted, and its results are
/// those of the unit mesh scaled.
#[test]
fn coordinates_beyond_the_limit_are_an_error_and_f32_range_works() {
    let soup = egregium_testkit::octahedron();
    let unit_area: f64 = {
        let m = TriangleMesh::from_soup(&soup).unwrap();
        m.geometry().unwrap().face_areas().iter().sum()
    };
    let scaled = |k: f64| {
        let mut s = soup.clone();
        s.positions.iter_mut().flatten().for_each(|c| *c *= k);
        s
    };
    let f32_max = scaled(f64::from(f32::MAX));
    let m = TriangleMesh::from_soup(&f32_max).unwrap();
    let area: f64 = m.geometry().unwrap().face_areas().iter().sum();
    let k2 = f64::from(f32::MAX).powi(2);
    assert!((area / k2 - unit_area).abs() < 1e-12 * unit_area, "{area}");
    let (tris, _) = f32_max.fan_triangles();
    robust_laplacian(&f32_max.positions, &tris, &RobustOptions::default()).unwrap();

    let mut big = scaled(1.0);
    big.positions[4][2] = 2.0 * MAX_COORDINATE;
    let m = TriangleMesh::from_soup(&big).unwrap();
    let want = Error::CoordinateTooLarge {
        vertex: 4,
        value: 2.0 * MAX_COORDINATE,
    };
    assert_eq!(m.geometry().unwrap_err(), want);
    let (tris, _) = big.fan_triangles();
    assert_eq!(
        robust_laplacian(&big.positions, &tris, &RobustOptions::default()).unwrap_err(),
        want
    );
    assert!(want.to_string().contains("vertex 4"), "{want}");
}

#[test]
fn non_finite_positions_are_an_error() {
    let mut soup = egregium_testkit::octahedron();
    soup.positions[3][1] = f64::INFINITY;
    let m = TriangleMesh::from_soup(&soup).unwrap();
    assert_eq!(
        m.geometry().unwrap_err(),
        Error::NonFinitePosition { vertex: 3 }
    );
    let p = vec![[0.0; 3]; 2];
    assert!(matches!(
        Geometry::new(&m, &p),
        Err(Error::PositionCount {
            expected: 6,
            found: 2
        })
    ));
}

#[test]
fn non_manifold_meshes_give_finite_values() {
    for name in ["truck.obj", "suzanne.obj", "bowtie.off", "patch_holes.ply"] {
        let m = data_mesh(name);
        let g = m.geometry().unwrap();
        let c = curvatures(&g);
        check_reported(name, &g, &c);
        // Gauss–Bonnet holds on the repaired mesh (split vertices, cut edges) too.
        let chi = euler_characteristic_of_faces(&g) as f64;
        assert!(
            (total_angle_defect(&g) - std::f64::consts::TAU * chi).abs() < 1e-9,
            "{name}"
        );
        // Per input vertex in loading order, as the CLI writes them.
        assert_eq!(c.mean.len(), m.n_input_vertices());
    }
}

#[test]
fn bunny_isolated_vertices_and_needles() {
    if let Some(m) = shared_mesh("bunny_ascii.ply") {
        let g = m.geometry().unwrap();
        let c = curvatures(&g);
        check_reported("bunny", &g, &c);
        assert_eq!(c.undefined.len(), 1113);
        assert!(c.undefined.iter().all(|(_, w)| *w == Undefined::Isolated));
    }
    if let Some(m) = shared_mesh("adis16480_ascii.stl") {
        let g = m.geometry().unwrap();
        let c = curvatures(&g);
        check_reported("adis16480", &g, &c);
        let chi = euler_characteristic_of_faces(&g) as f64;
        assert!((total_angle_defect(&g) - std::f64::consts::TAU * chi).abs() < 1e-9);
    }
}
