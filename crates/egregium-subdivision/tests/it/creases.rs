//! Semi-sharp and infinitely sharp creases, corners, Chaikin, the boundary modes, and the
//! tags written back.

use egregium_core::PolygonSoup;
use egregium_subdivision::{
    BoundaryInterpolation, Corner, Crease, CreaseMethod, Scheme, SubdivideOptions, Tags, subdivide,
    subdivide_with_tags,
};
use egregium_testkit::cube_quads;

use crate::dist;

fn levels(levels: u32) -> SubdivideOptions {
    SubdivideOptions {
        levels,
        ..Default::default()
    }
}

fn all_edges(soup: &PolygonSoup, sharpness: f64) -> Tags {
    let mut tags = Tags::default();
    for q in soup.polygons() {
        for k in 0..q.len() {
            tags.creases.push(Crease {
                edge: [q[k], q[(k + 1) % q.len()]],
                sharpness,
            });
        }
    }
    tags
}

#[test]
fn integer_sharpness_is_sharp_for_that_many_levels() {
    let cube = cube_quads();
    let inf = all_edges(&cube, f64::INFINITY);
    let two = all_edges(&cube, 2.0);
    for k in 1..=2 {
        let a = subdivide_with_tags(&cube, &inf, Scheme::CatmullClark, &levels(k)).unwrap();
        let b = subdivide_with_tags(&cube, &two, Scheme::CatmullClark, &levels(k)).unwrap();
        assert_eq!(a.soup.positions, b.soup.positions, "level {k}");
    }
    let a = subdivide_with_tags(&cube, &inf, Scheme::CatmullClark, &levels(3)).unwrap();
    let b = subdivide_with_tags(&cube, &two, Scheme::CatmullClark, &levels(3)).unwrap();
    assert_ne!(a.soup.positions, b.soup.positions);
    // the sharpness left after two levels is 0: no crease tag remains
    let b2 = subdivide_with_tags(&cube, &two, Scheme::CatmullClark, &levels(2)).unwrap();
    assert!(b2.tags.creases.is_empty());
    let b1 = subdivide_with_tags(&cube, &two, Scheme::CatmullClark, &levels(1)).unwrap();
    assert_eq!(b1.tags.creases.len(), 24);
    assert!(b1.tags.creases.iter().all(|c| c.sharpness == 1.0));
}

#[test]
fn fractional_sharpness_blends_smooth_and_sharp() {
    let cube = cube_quads();
    let half = all_edges(&cube, 0.5);
    let s = subdivide_with_tags(&cube, &half, Scheme::CatmullClark, &levels(1)).unwrap();
    // corner: ½·(0,0,0) + ½·(2/9)(1,1,1); edge 1-0: ½ (0.5,0.125,0.125) + ½ (0.5,0,0)
    assert!(dist(s.soup.positions[0], [1.0 / 9.0; 3]) <= 1e-15);
    assert!(dist(s.soup.positions[11], [0.5, 0.0625, 0.0625]) <= 1e-15);
    let smooth = subdivide(&cube, Scheme::CatmullClark, &levels(1)).unwrap();
    assert!(dist(smooth.soup.positions[0], [2.0 / 9.0; 3]) <= 1e-15);
}

#[test]
fn a_crease_follows_the_cubic_b_spline_of_its_polygon() {
    // the top square of the cube as a closed infinitely sharp crease: its vertices have two
    // sharp edges (the crease rule), its edge points are midpoints: B-spline refinement
    let cube = cube_quads();
    let mut tags = Tags::default();
    for k in 0..4u32 {
        tags.creases.push(Crease {
            edge: [4 + k, 4 + (k + 1) % 4],
            sharpness: f64::INFINITY,
        });
    }
    let s = subdivide_with_tags(&cube, &tags, Scheme::CatmullClark, &levels(1)).unwrap();
    let p = &cube.positions;
    for k in 0..4usize {
        let (prev, v, next) = (p[4 + (k + 3) % 4], p[4 + k], p[4 + (k + 1) % 4]);
        let want = [0, 1, 2].map(|i| 0.75 * v[i] + 0.125 * (prev[i] + next[i]));
        assert!(
            dist(s.soup.positions[4 + k], want) <= 1e-15,
            "vertex {}",
            4 + k
        );
    }
    // the crease's children are tagged, in edge order, oriented as the edges
    assert_eq!(s.tags.creases.len(), 8);
    assert!(s.tags.creases.iter().all(|c| c.sharpness.is_infinite()));
}

#[test]
fn chaikin_averages_the_sharpness_along_a_crease() {
    // a chain 4-5-6 across the middle row of a grid (interior edges): sharpness 1 and 3
    let grid = egregium_testkit::grid(3, 2);
    let mut tags = Tags {
        crease_method: CreaseMethod::Chaikin,
        ..Default::default()
    };
    tags.creases.push(Crease {
        edge: [4, 5],
        sharpness: 1.0,
    });
    tags.creases.push(Crease {
        edge: [5, 6],
        sharpness: 3.0,
    });
    let s = subdivide_with_tags(&grid, &tags, Scheme::Loop, &levels(1)).unwrap();
    let mut got: Vec<(u32, f64)> = s
        .tags
        .creases
        .iter()
        .map(|c| (c.edge.into_iter().find(|&v| v < 12).unwrap(), c.sharpness))
        .collect();
    got.sort_by(|a, b| a.0.cmp(&b.0).then(a.1.total_cmp(&b.1)));
    // at 4 the only sharp edge: 1 − 1 = 0 (dropped); at 5: (3·1 + 3)/4 − 1 = ½ and
    // (3·3 + 1)/4 − 1 = 1½; at 6: 3 − 1 = 2
    assert_eq!(got, vec![(5, 0.5), (5, 1.5), (6, 2.0)]);
    let uniform = Tags {
        crease_method: CreaseMethod::Uniform,
        ..tags
    };
    let u = subdivide_with_tags(&grid, &uniform, Scheme::Loop, &levels(1)).unwrap();
    let mut s: Vec<f64> = u.tags.creases.iter().map(|c| c.sharpness).collect();
    s.sort_by(f64::total_cmp);
    assert_eq!(s, vec![2.0, 2.0]);
}

#[test]
fn corners_semi_sharp_and_infinite() {
    let cube = cube_quads();
    let corner = |s| Tags {
        corners: vec![Corner {
            vertex: 0,
            sharpness: s,
        }],
        ..Default::default()
    };
    for (s, want) in [
        (f64::INFINITY, 0.0),
        (1.0, 0.0),
        (3.0, 0.0),
        (0.5, 1.0 / 9.0),
    ] {
        let r = subdivide_with_tags(&cube, &corner(s), Scheme::CatmullClark, &levels(1)).unwrap();
        assert!(
            dist(r.soup.positions[0], [want; 3]) <= 1e-15,
            "sharpness {s}"
        );
        assert_eq!(r.report.n_corners, 1);
    }
    let r = subdivide_with_tags(&cube, &corner(3.0), Scheme::CatmullClark, &levels(1)).unwrap();
    assert_eq!(
        r.tags.corners,
        vec![Corner {
            vertex: 0,
            sharpness: 2.0
        }]
    );
}

#[test]
fn boundary_modes() {
    let quad = PolygonSoup::from_polygons(
        vec![
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
            [0.0, 1.0, 0.0],
        ],
        &[[0u32, 1, 2, 3]],
    );
    let with = |boundary| Tags {
        boundary,
        ..Default::default()
    };
    let edge = subdivide_with_tags(
        &quad,
        &with(BoundaryInterpolation::EdgeOnly),
        Scheme::CatmullClark,
        &levels(1),
    )
    .unwrap();
    // ¾(0,0) + ⅛((1,0) + (0,1))
    assert_eq!(edge.soup.positions[0], [0.125, 0.125, 0.0]);
    assert_eq!(edge.soup.n_faces(), 4);
    let corner = subdivide_with_tags(
        &quad,
        &with(BoundaryInterpolation::EdgeAndCorner),
        Scheme::CatmullClark,
        &levels(1),
    )
    .unwrap();
    assert_eq!(corner.soup.positions[0], [0.0, 0.0, 0.0]);
    let none = subdivide_with_tags(
        &quad,
        &with(BoundaryInterpolation::None),
        Scheme::CatmullClark,
        &levels(1),
    )
    .unwrap();
    assert_eq!((none.soup.n_vertices(), none.soup.n_faces()), (9, 0));
    assert_eq!(none.report.n_holes, 1);
}

#[test]
fn holes_shape_their_neighbours_but_are_left_out() {
    let cube = cube_quads();
    let tags = Tags {
        holes: vec![1],
        ..Default::default()
    };
    let h = subdivide_with_tags(&cube, &tags, Scheme::CatmullClark, &levels(2)).unwrap();
    let full = subdivide(&cube, Scheme::CatmullClark, &levels(2)).unwrap();
    assert_eq!(h.soup.positions, full.soup.positions);
    assert_eq!(h.soup.n_faces(), 96 - 16);
    assert_eq!(h.report.n_holes, 1);
}

#[test]
fn two_levels_equal_one_level_written_read_and_refined() {
    // semi-sharp creases and a corner survive the OBJ round trip of the first level
    let cube = cube_quads();
    let mut soup = cube.clone();
    let t = &mut soup.attributes.subdivision_tags;
    t.push("crease", &[4, 5, 6], &[2.5], &[]);
    t.push("crease", &[0, 1], &[0.75], &[]);
    t.push("corner", &[3], &[1.5], &[]);
    t.push("interpolateboundary", &[1], &[], &[]);
    let two = subdivide(&soup, Scheme::CatmullClark, &levels(2)).unwrap();
    let one = subdivide(&soup, Scheme::CatmullClark, &levels(1)).unwrap();
    let mut obj = Vec::new();
    egregium_io::write_to(
        &mut obj,
        &one.soup,
        egregium_io::Format::Obj,
        &Default::default(),
    )
    .unwrap();
    let back = egregium_io::read_bytes(&obj, egregium_io::Format::Obj, &Default::default())
        .unwrap()
        .soup;
    assert!(!back.attributes.subdivision_tags.is_empty());
    let again = subdivide(&back, Scheme::CatmullClark, &levels(1)).unwrap();
    assert_eq!(again.soup.positions, two.soup.positions);
    assert_eq!(again.soup.indices, two.soup.indices);
    // and the tags mattered (the test can fail)
    let plain = subdivide(&cube, Scheme::CatmullClark, &levels(2)).unwrap();
    assert_ne!(plain.soup.positions, two.soup.positions);
}

#[test]
fn loop_crease_and_semi_sharp_rules_by_hand() {
    // the octahedron with the equator 0-2-1-3 infinitely sharp and edge 0-4 at sharpness ½
    let oct = egregium_testkit::octahedron();
    let mut tags = Tags::default();
    for (a, b) in [(0, 2), (2, 1), (1, 3), (3, 0)] {
        tags.creases.push(Crease {
            edge: [a, b],
            sharpness: f64::INFINITY,
        });
    }
    tags.creases.push(Crease {
        edge: [0, 4],
        sharpness: 0.5,
    });
    let s = subdivide_with_tags(&oct, &tags, Scheme::Loop, &levels(1)).unwrap();
    let p = &oct.positions;
    // vertex 2: two sharp edges, the crease rule ¾v + ⅛(p0 + p1) = ¾(0,1,0) + ⅛·0
    assert_eq!(s.soup.positions[2], [0.0, 0.75, 0.0]);
    // vertex 0: three sharp edges (two infinite, one ½): the corner rule, and at the next
    // level two (0-4 is smooth), the crease rule: ½ corner + ½ crease
    let crease0 = [0, 1, 2].map(|i| 0.75 * p[0][i] + 0.125 * (p[2][i] + p[3][i]));
    let want = [0, 1, 2].map(|i| 0.5 * p[0][i] + 0.5 * crease0[i]);
    assert!(
        dist(s.soup.positions[0], want) <= 1e-15,
        "{:?}",
        s.soup.positions[0]
    );
    // edge 0-2 (edge 0, vertex 6) is sharp: the midpoint; edge 0-4 (the third side of the
    // first face (0,2,4), edge 2, vertex 8): ½ smooth + ½ midpoint, the smooth point
    // ⅜(p0 + p4) + ⅛(p2 + p3)
    assert_eq!(s.soup.positions[6], [0.5, 0.5, 0.0]);
    let smooth = [0, 1, 2].map(|i| 0.375 * (p[0][i] + p[4][i]) + 0.125 * (p[2][i] + p[3][i]));
    let mid = [0.5, 0.0, 0.5];
    let want = [0, 1, 2].map(|i| 0.5 * smooth[i] + 0.5 * mid[i]);
    assert!(
        dist(s.soup.positions[8], want) <= 1e-15,
        "{:?}",
        s.soup.positions[8]
    );
}

#[test]
fn zero_levels_return_the_input() {
    let cube = cube_quads();
    let tags = Tags {
        creases: vec![
            Crease {
                edge: [0, 1],
                sharpness: 3.0,
            },
            Crease {
                edge: [0, 6],
                sharpness: 1.0,
            },
        ],
        ..Default::default()
    };
    let s = subdivide_with_tags(&cube, &tags, Scheme::CatmullClark, &levels(0)).unwrap();
    assert_eq!(s.soup.positions, cube.positions);
    assert_eq!(s.soup.indices, cube.indices);
    // the crease on an edge, oriented as the edge (first met as face 0's side 1 → 0); the
    // pair that is no edge left out
    assert_eq!(
        s.tags.creases,
        vec![Crease {
            edge: [1, 0],
            sharpness: 3.0
        }]
    );
    assert_eq!((s.report.n_creases, s.report.n_unmatched_creases), (1, 1));
}

#[test]
fn faces_keep_their_groups_and_materials() {
    let obj = b"v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n\
        g bottom\nusemtl red\nf 1 4 3 2\ng top\nf 5 6 7 8\nusemtl blue\nf 1 2 6 5\nf 4 8 7 3\nf 1 5 8 4\nf 2 3 7 6\n\
        t hole 1/0/0 2\n";
    let soup = egregium_io::read_bytes(obj, egregium_io::Format::Obj, &Default::default())
        .unwrap()
        .soup;
    let s = subdivide(&soup, Scheme::CatmullClark, &levels(2)).unwrap();
    // 6 faces less the hole, 16 children each
    assert_eq!(s.soup.n_faces(), 80);
    let g = s.soup.attributes.face_groups.as_ref().unwrap();
    let m = s.soup.attributes.face_materials.as_ref().unwrap();
    assert_eq!(g.labels.len(), 80);
    assert!((0..16).all(|f| g.name(f) == Some("bottom") && m.name(f) == Some("red")));
    assert!((16..32).all(|f| g.name(f) == Some("top") && m.name(f) == Some("red")));
    // the hole (face 2) is left out: face 3's children follow face 1's
    assert!((32..80).all(|f| g.name(f) == Some("top") && m.name(f) == Some("blue")));
    assert!(s.soup.validate().is_ok());
}
