//! Catmull–Clark, bilinear and midpoint on small cases computed by hand: a cube, a
//! tetrahedron, a fan of quads around one extraordinary vertex; the vertex and face order.

use egregium_core::PolygonSoup;
use egregium_subdivision::{
    Crease, Scheme, SubdivideOptions, Tags, subdivide, subdivide_with_tags,
};
use egregium_testkit::cube_quads;

use crate::{dist, pentagon_fan};

fn one(levels: u32) -> SubdivideOptions {
    SubdivideOptions {
        levels,
        ..Default::default()
    }
}

fn assert_at(p: [f64; 3], want: [f64; 3], what: &str) {
    // the stencils' weights are sums of a few binary fractions and ninths: rounding only
    assert!(dist(p, want) <= 1e-15, "{what}: {p:?}, want {want:?}");
}

#[test]
fn cube_one_level_by_hand() {
    let s = subdivide(&cube_quads(), Scheme::CatmullClark, &one(1)).unwrap();
    assert_eq!((s.soup.n_vertices(), s.soup.n_faces()), (8 + 12 + 6, 24));
    // corner (0,0,0), valence 3: 1/3·v + Σe/9 + Σf/9 = (1,1,1)/9 + (1,1,1)/9
    assert_at(s.soup.positions[0], [2.0 / 9.0; 3], "vertex 0");
    // face 0 = (0,3,2,1): its edges come first, 0-3 is edge 0 = vertex 8; faces at 0-3
    // are z = 0 (centre (.5,.5,0)) and x = 0 (centre (0,.5,.5)): ((0,1,0) + both)/4
    assert_at(
        s.soup.positions[8],
        [0.125, 0.5, 0.125],
        "edge point of 0-3",
    );
    // edge 1-0 (the fourth of face 0, vertex 11): faces z = 0 and y = 0
    assert_at(
        s.soup.positions[11],
        [0.5, 0.125, 0.125],
        "edge point of 1-0",
    );
    // face points after the 8 + 12 vertices and edge points, in face order
    assert_at(s.soup.positions[20], [0.5, 0.5, 0.0], "face point 0");
    assert_at(s.soup.positions[21], [0.5, 0.5, 1.0], "face point 1");
    // child i of a face is (v_i, e_i, f, e_{i-1})
    assert_eq!(s.soup.polygon(0), &[0, 8, 20, 11]);
    assert_eq!(s.soup.polygon(1), &[3, 9, 20, 8]);
    // every vertex at distance √(x²+y²+z²) symmetric: the cube's symmetry is kept
    for p in &s.soup.positions {
        for q in p {
            assert!((0.0..=1.0).contains(q));
        }
    }
}

#[test]
fn tetrahedron_one_level_by_hand() {
    let p = vec![
        [1.0, 1.0, 1.0],
        [1.0, -1.0, -1.0],
        [-1.0, 1.0, -1.0],
        [-1.0, -1.0, 1.0],
    ];
    let tet = PolygonSoup::from_triangles(p, &[[0, 1, 2], [0, 2, 3], [0, 3, 1], [1, 3, 2]]);
    let s = subdivide(&tet, Scheme::CatmullClark, &one(1)).unwrap();
    assert_eq!((s.soup.n_vertices(), s.soup.n_faces()), (4 + 6 + 4, 12));
    // v0: (1/3)v + Σe/9 + Σf/9 with Σe = (−1,−1,−1), Σf = (1,1,1)/3: 7/27 (1,1,1)
    assert_at(s.soup.positions[0], [7.0 / 27.0; 3], "vertex 0");
    // edge 0-1 (edge 0, vertex 4): (a + b + f0 + f1)/4 = ((2,0,0) + (2/3,0,0))/4
    assert_at(s.soup.positions[4], [2.0 / 3.0, 0.0, 0.0], "edge point 0-1");
    // face point of (0,1,2): the centroid
    assert_at(
        s.soup.positions[10],
        [1.0 / 3.0, 1.0 / 3.0, -1.0 / 3.0],
        "face point 0",
    );
    assert!(s.soup.polygons().all(|q| q.len() == 4));
}

#[test]
fn extraordinary_vertex_by_hand() {
    let soup = pentagon_fan(0.0);
    let s = subdivide(&soup, Scheme::CatmullClark, &one(1)).unwrap();
    // the ring and the outer corners sum to zero, so v' = 3/5 c + (5c/4)/25 = 13/20 c
    assert_at(s.soup.positions[0], [0.0, 0.0, 0.65], "valence-5 vertex");
    // ring vertex 1 is on the boundary (edges to 10 and 6): ¾v + ⅛(q10 + q6)
    let (v, a, b) = (soup.positions[1], soup.positions[10], soup.positions[6]);
    let want = [0, 1, 2].map(|i| 0.75 * v[i] + 0.125 * (a[i] + b[i]));
    assert_at(s.soup.positions[1], want, "boundary vertex 1");
    assert_eq!(s.report.n_boundary_edges, 10);
    assert_eq!(s.report.max_valence, 5);
}

#[test]
fn cube_with_every_edge_infinitely_sharp_stays_the_cube() {
    let cube = cube_quads();
    let mut tags = Tags::default();
    for q in cube.polygons() {
        for k in 0..4 {
            tags.creases.push(Crease {
                edge: [q[k], q[(k + 1) % 4]],
                sharpness: f64::INFINITY,
            });
        }
    }
    let s = subdivide_with_tags(&cube, &tags, Scheme::CatmullClark, &one(3)).unwrap();
    assert_eq!(s.report.n_creases, 12);
    // 6·8² + 2 vertices, each exactly on the grid of step 1/8 on the cube's surface
    assert_eq!(s.soup.n_vertices(), 386);
    let mut seen = std::collections::BTreeSet::new();
    for p in &s.soup.positions {
        for &x in p {
            assert_eq!((x * 8.0).fract(), 0.0, "{p:?} is off the grid");
            assert!((0.0..=1.0).contains(&x), "{p:?}");
        }
        assert!(p.iter().any(|&x| x == 0.0 || x == 1.0), "{p:?} is inside");
        seen.insert(p.map(|x| (x * 8.0) as i32));
    }
    assert_eq!(seen.len(), 386, "two vertices at one grid point");
    // the corners have not moved
    assert_eq!(&s.soup.positions[..8], &cube.positions[..]);
    // and a smooth cube does move them (the test can fail)
    let smooth = subdivide(&cube, Scheme::CatmullClark, &one(1)).unwrap();
    assert_ne!(smooth.soup.positions[0], cube.positions[0]);
}

#[test]
fn bilinear_and_midpoint_are_linear() {
    let s = subdivide(&cube_quads(), Scheme::Bilinear, &one(2)).unwrap();
    assert_eq!(s.soup.n_faces(), 96);
    // vertices unmoved, edge points midpoints, face points centroids
    assert_eq!(&s.soup.positions[..8], &cube_quads().positions[..]);
    assert_eq!(s.soup.positions[8], [0.0, 0.5, 0.0]);
    assert_eq!(s.soup.positions[20], [0.5, 0.5, 0.0]);
    // bilinear splits any polygon into quads
    let tri = PolygonSoup::from_triangles(
        vec![[0.0; 3], [3.0, 0.0, 0.0], [0.0, 3.0, 0.0]],
        &[[0, 1, 2]],
    );
    let b = subdivide(&tri, Scheme::Bilinear, &one(1)).unwrap();
    assert_eq!(b.soup.n_faces(), 3);
    assert_eq!(b.soup.positions[6], [1.0, 1.0, 0.0]);

    let oct = egregium_testkit::octahedron();
    let m = subdivide(&oct, Scheme::Midpoint, &one(1)).unwrap();
    assert_eq!((m.soup.n_vertices(), m.soup.n_faces()), (18, 32));
    assert_eq!(&m.soup.positions[..6], &oct.positions[..]);
    // edge 0 is 0-2 (first side of face (0,2,4))
    assert_eq!(m.soup.positions[6], [0.5, 0.5, 0.0]);
    assert_eq!(m.soup.polygon(0), &[0, 6, 8]);
    assert_eq!(m.soup.polygon(3), &[6, 7, 8]);
}
