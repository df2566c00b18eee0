//! The robust Laplacian (Sharp and Crane 2020): operator identities on clean and dirty
//! meshes, equality with the cotangent Laplacian on Delaunay meshes, the tufted cover of a
//! non-manifold edge.

use egregium_core::PolygonSoup;
use egregium_geom::robust::robust_laplacian_soup;
use egregium_geom::{MassKind, RobustLaplacian, RobustOptions, TriangleMesh, robust_laplacian};

use crate::{Rng, read};

fn robust(soup: &PolygonSoup) -> RobustLaplacian {
    robust_laplacian_soup(soup, &RobustOptions::default()).unwrap()
}

/// L·1 = 0, symmetry, every off-diagonal ≤ 0 (so PSD by Gershgorin), xᵀLx ≥ 0 on random
/// vectors, ΣM = the report's area, M ≥ 0 and zero exactly on unreferenced vertices.
fn check_identities(name: &str, soup: &PolygonSoup, r: &RobustLaplacian) {
    let (l, m) = (&r.laplacian, &r.mass);
    assert!(r.report.delaunay, "{name}");
    let n = soup.n_vertices();
    assert_eq!((l.n(), m.n()), (n, n));
    let scale = l.diagonal().iter().fold(0.0f64, |a, b| a.max(b.abs()));
    // Row sums cancel up to rounding of each row's few terms: 1e-12 of the largest entry.
    assert!(
        l.matvec(&vec![1.0; n])
            .iter()
            .all(|x| x.abs() <= 1e-12 * scale),
        "{name}"
    );
    assert_eq!(l.max_asymmetry(), 0.0, "{name}");
    // Delaunay: cot weights ≥ −1e-10, i.e. entries ≤ 0.5e-10 in the halved cover.
    for (i, j, v) in l.to_triplets() {
        assert!(i == j || v <= 1e-10, "{name} L[{i}][{j}] = {v}");
    }
    let mut rng = Rng(7);
    for _ in 0..5 {
        let x: Vec<f64> = (0..n).map(|_| rng.range(-1.0, 1.0)).collect();
        assert!(l.quadratic_form(&x) >= -1e-12 * scale * n as f64, "{name}");
    }
    let used: Vec<bool> = {
        let mut u = vec![false; n];
        soup.polygons()
            .flatten()
            .for_each(|&v| u[v as usize] = true);
        u
    };
    for (i, &mi) in m.diagonal().iter().enumerate() {
        assert!(mi >= 0.0 && (mi > 0.0) == used[i], "{name} M[{i}] = {mi}");
    }
    assert!(
        (m.sum() - r.report.area).abs() <= 1e-12 * r.report.area,
        "{name}"
    );
}

#[test]
fn identities_on_clean_and_dirty_meshes() {
    let mut files: Vec<std::path::PathBuf> = ["spot.obj", "bowtie.off", "truck.obj", "suzanne.obj"]
        .iter()
        .map(|f| egregium_testkit::data(f))
        .collect();
    if let Some(dir) = egregium_testkit::shared_meshes() {
        files.extend(["adis16480_ascii.stl", "bunny_ascii.ply"].map(|f| dir.join(f)));
    }
    for path in files.iter().filter(|p| p.is_file()) {
        let soup = read(path);
        let r = robust(&soup);
        check_identities(&path.display().to_string(), &soup, &r);
    }
}

#[test]
fn delaunay_mesh_gives_the_cotan_laplacian() {
    // An icosphere's triangles are all acute: no flip, no mollification (every triangle has
    // far more than the margin δ), so L is the cotangent Laplacian and M the barycentric mass.
    let soup = egregium_testkit::icosphere(3, 2.0);
    let r = robust(&soup);
    assert_eq!((r.report.flips, r.report.mollify_shift), (0, 0.0));
    let tm = TriangleMesh::from_soup(&soup).unwrap();
    let g = tm.geometry().unwrap();
    let c = g.cotan_laplacian();
    let scale = c.diagonal().iter().fold(0.0f64, |a, b| a.max(*b));
    assert_eq!(c.col(), r.laplacian.col());
    for (a, b) in c.val().iter().zip(r.laplacian.val()) {
        // Heron versus cross products: rounding only.
        assert!((a - b).abs() <= 1e-12 * scale, "{a} vs {b}");
    }
    for (a, b) in g
        .vertex_areas(MassKind::Barycentric)
        .iter()
        .zip(r.mass.diagonal())
    {
        assert!((a - b).abs() <= 1e-14 * a, "{a} vs {b}");
    }
}

#[test]
fn flips_make_an_obtuse_mesh_delaunay() {
    // A thin rhombus split along its long diagonal: the opposite angles are obtuse, the cotan
    // weight of the diagonal is negative; one flip gives the short diagonal.
    let p = vec![
        [0.0, 0.0, 0.0],
        [4.0, 0.0, 0.0],
        [2.0, 0.5, 0.0],
        [2.0, -0.5, 0.0],
    ];
    let soup = PolygonSoup::from_triangles(p, &[[0, 1, 2], [1, 0, 3]]);
    let r = robust(&soup);
    assert!(r.report.flips >= 1);
    check_identities("rhombus", &soup, &r);
    // The short diagonal 2–3 (length 1) is now an edge; the long one is gone.
    assert!(r.laplacian.get(2, 3) < 0.0 && r.laplacian.get(0, 1) == 0.0);
    // Area is preserved by flips: ΣM = 2 (mollification adds nothing: margins are large).
    assert!((r.mass.sum() - 2.0).abs() < 1e-14);
}

#[test]
fn tufted_cover_of_a_nonmanifold_edge() {
    // Three triangles on the edge 0–1 (a "book" of three pages) plus an unreferenced vertex.
    let p = vec![
        [0.0, 0.0, 0.0],
        [0.0, 0.0, 1.0],
        [1.0, 0.0, 0.5],
        [-0.5, 0.8, 0.5],
        [-0.5, -0.8, 0.5],
        [9.0, 9.0, 9.0],
    ];
    let soup = PolygonSoup::from_triangles(p, &[[0, 1, 2], [0, 1, 3], [1, 0, 4]]);
    let r = robust(&soup);
    assert_eq!(r.report.nonmanifold_edges, 1);
    assert_eq!(r.report.boundary_edges, 6);
    check_identities("book", &soup, &r);
    // The vertex of no triangle has an empty row.
    assert!(r.laplacian.row(5).1.iter().all(|&v| v == 0.0));
    // Each page is an acute triangle, so the tufted Laplacian is each page's own cotan
    // Laplacian summed (the cover glues pages only along 0–1, and Delaunay needs no flip).
    assert_eq!(r.report.flips, 0);
}

#[test]
fn bad_input_is_an_error() {
    let p = vec![[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, f64::NAN]];
    let o = RobustOptions::default();
    assert!(matches!(
        robust_laplacian(&p, &[[0, 1, 3]], &o),
        Err(egregium_geom::Error::VertexIndex {
            face: 0,
            vertex: 3,
            ..
        })
    ));
    assert!(matches!(
        robust_laplacian(&p, &[[0, 1, 2]], &o),
        Err(egregium_geom::Error::NonFinitePosition { vertex: 2 })
    ));
    // A triangle with a repeated corner is skipped, not an error.
    let r = robust_laplacian(&p[..2], &[[0, 1, 1]], &o).unwrap();
    assert_eq!(r.report.skipped_triangles, 1);
    assert_eq!(r.mass.sum(), 0.0);
}
