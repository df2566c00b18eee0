//! Tests of the half-edge build: invariant checkers run on shapes with known topology,
//! hand-made non-manifold cases and random (often non-manifold) soups, plus cross-checks of
//! the fast path against the general path and of the report against a naive reference.

use std::collections::{BTreeMap, BTreeSet};

use proptest::prelude::*;

use super::*;

/// Converts a testkit soup (built against the library crate, a different type in unit tests)
/// into this crate's `PolygonSoup`.
macro_rules! tk {
    ($e:expr) => {{
        let s = $e;
        let polys: Vec<Vec<u32>> = s.polygons().map(<[u32]>::to_vec).collect();
        PolygonSoup::from_polygons(s.positions.clone(), &polys)
    }};
}

/// Per undirected input edge (smaller, larger): the kept soup faces using it, with the
/// direction (true if the face goes smaller → larger). A naive reference for the report.
fn edge_table(soup: &PolygonSoup, kept: &[usize]) -> BTreeMap<(u32, u32), Vec<(u32, bool)>> {
    let mut t: BTreeMap<(u32, u32), Vec<(u32, bool)>> = BTreeMap::new();
    for &f in kept {
        let p = soup.polygon(f);
        for i in 0..p.len() {
            let (a, b) = (p[i], p[(i + 1) % p.len()]);
            t.entry((a.min(b), a.max(b)))
                .or_default()
                .push((f as u32, a < b));
        }
    }
    t
}

/// Soup faces the build must keep: at least three corners, no vertex twice.
fn expected_kept(soup: &PolygonSoup) -> Vec<usize> {
    (0..soup.n_faces())
        .filter(|&f| {
            let p = soup.polygon(f);
            p.len() >= 3 && p.iter().collect::<BTreeSet<_>>().len() == p.len()
        })
        .collect()
}

/// Checks the report against the soup alone (shared by both representations).
fn check_report(r: &BuildReport, soup: &PolygonSoup) -> Vec<usize> {
    let kept = expected_kept(soup);
    let skipped: Vec<usize> = r.skipped_faces.iter().map(|s| s.face.idx()).collect();
    let expect_skipped: Vec<usize> = (0..soup.n_faces())
        .filter(|f| kept.binary_search(f).is_err())
        .collect();
    assert_eq!(skipped, expect_skipped, "skipped faces");
    for s in &r.skipped_faces {
        let p = soup.polygon(s.face.idx());
        match s.reason {
            SkipReason::TooFewCorners { corners } => assert!(corners < 3 && corners == p.len()),
            SkipReason::RepeatedVertex { vertex } => {
                assert!(p.iter().filter(|&&v| v == vertex.0).count() >= 2)
            }
        }
    }
    let table = edge_table(soup, &kept);
    let nm: Vec<NonManifoldEdge> = table
        .iter()
        .filter(|(_, fs)| fs.len() > 2)
        .map(|(&(a, b), fs)| NonManifoldEdge {
            vertices: [VertexId(a), VertexId(b)],
            faces: fs.iter().map(|&(f, _)| FaceId(f)).collect(),
        })
        .collect();
    assert_eq!(r.non_manifold_edges, nm, "non-manifold edges");
    let wc: Vec<WindingConflict> = table
        .iter()
        .filter(|(_, fs)| fs.len() == 2 && fs[0].1 == fs[1].1)
        .map(|(&(a, b), fs)| WindingConflict {
            vertices: if fs[0].1 {
                [VertexId(a), VertexId(b)]
            } else {
                [VertexId(b), VertexId(a)]
            },
            faces: [FaceId(fs[0].0), FaceId(fs[1].0)],
        })
        .collect();
    assert_eq!(r.winding_conflicts, wc, "winding conflicts");
    // Cuts: every face beyond a mate pair gets its own edge.
    let cuts: usize = table
        .values()
        .map(|fs| {
            let mate = fs[1..].iter().any(|x| x.1 != fs[0].1);
            fs.len() - 1 - usize::from(mate)
        })
        .sum();
    assert_eq!(r.n_cut_edges, cuts, "cut edges");
    let used: BTreeSet<u32> = kept
        .iter()
        .flat_map(|&f| soup.polygon(f).iter().copied())
        .collect();
    let unref: Vec<VertexId> = (0..soup.n_vertices() as u32)
        .filter(|v| !used.contains(v))
        .map(VertexId)
        .collect();
    assert_eq!(r.unreferenced_vertices, unref, "unreferenced vertices");
    let mut sorted = r.non_manifold_vertices.clone();
    sorted.sort();
    sorted.dedup();
    assert_eq!(
        sorted, r.non_manifold_vertices,
        "non-manifold vertices sorted, unique"
    );
    assert!(
        r.is_manifold()
            == (skipped.is_empty()
                && nm.is_empty()
                && wc.is_empty()
                && r.non_manifold_vertices.is_empty())
    );
    kept
}

/// All invariants of a built [`SurfaceMesh`] against its soup and report.
fn check_surface(m: &SurfaceMesh, r: &BuildReport, soup: &PolygonSoup) {
    let kept = check_report(r, soup);
    let nh = m.n_halfedges();
    assert_eq!(nh % 2, 0);
    assert_eq!(m.n_input_vertices(), soup.n_vertices());
    assert_eq!(m.n_vertices(), soup.n_vertices() + r.n_split_vertices);
    let mut n_boundary = 0;
    for h in m.halfedges() {
        let t = m.twin(h);
        assert_eq!(m.twin(t), h);
        assert_eq!(t.0, h.0 ^ 1);
        assert_eq!(m.edge(h), m.edge(t));
        assert_eq!(m.next(m.prev(h)), h);
        assert_eq!(m.prev(m.next(h)), h);
        assert_eq!(m.head(h), m.tail(m.next(h)));
        assert_eq!(m.tail(h), m.head(t));
        assert_eq!(m.face(m.next(h)), m.face(h));
        assert_ne!(m.head(h), m.tail(h), "loop edge");
        assert!(m.head(h).idx() < m.n_vertices());
        assert!(!m.is_isolated(m.head(h)));
        if m.face(h).is_none() {
            n_boundary += 1;
            assert_eq!(h.0 % 2, 1, "boundary halfedges are odd");
            assert!(m.face(t).is_some(), "an edge without faces");
            assert!(m.is_boundary_vertex(m.head(h)) && m.is_boundary_vertex(m.tail(h)));
        }
    }
    for e in m.edges() {
        let [a, b] = m.edge_halfedges(e);
        assert!(m.face(a).is_some());
        assert_eq!(m.is_boundary_edge(e), m.face(b).is_none());
        assert_eq!(m.edge_vertices(e), [m.tail(a), m.head(a)]);
    }
    // Faces: each kept soup face once, in order, corners equal to the polygon (same start).
    assert_eq!(m.n_faces(), kept.len());
    let mut in_face = vec![false; nh];
    let mut corners = 0;
    for f in m.faces() {
        let sf = m.face_origin(f).idx();
        assert_eq!(sf, kept[f.idx()], "face order");
        let poly = soup.polygon(sf);
        let hs: Vec<HalfedgeId> = m.face_halfedges(f).collect();
        assert_eq!(
            hs.len(),
            poly.len(),
            "face loop closes with the polygon's size"
        );
        assert_eq!(m.face_degree(f), poly.len());
        assert_eq!(m.next(*hs.last().unwrap()), hs[0]);
        for &h in &hs {
            assert_eq!(m.face(h), Some(f));
            assert!(!in_face[h.idx()]);
            in_face[h.idx()] = true;
        }
        corners += hs.len();
        let vs: Vec<u32> = m.face_vertices(f).map(|v| m.vertex_origin(v).0).collect();
        assert_eq!(vs, poly, "corners of face {f}");
        let nb: Vec<FaceId> = m.face_faces(f).collect();
        let expect: Vec<FaceId> = hs.iter().filter_map(|&h| m.face(m.twin(h))).collect();
        assert_eq!(nb, expect);
    }
    assert_eq!(corners + n_boundary, nh);
    // Vertices: the one-ring from the stored halfedge reaches every outgoing halfedge once
    // (one fan per vertex), boundary halfedge first.
    let mut out_seen = vec![false; nh];
    for v in m.vertices() {
        assert!(m.vertex_origin(v).idx() < soup.n_vertices());
        if v.idx() < soup.n_vertices() {
            assert_eq!(m.vertex_origin(v), v);
        }
        let Some(h0) = m.vertex_halfedge(v) else {
            assert!(m.is_isolated(v) && !m.is_boundary_vertex(v));
            assert_eq!(m.outgoing_halfedges(v).count(), 0);
            assert!(r.unreferenced_vertices.binary_search(&v).is_ok());
            continue;
        };
        assert_eq!(m.tail(h0), v);
        let out: Vec<HalfedgeId> = m.outgoing_halfedges(v).collect();
        assert_eq!(out[0], h0);
        let nb = out.iter().filter(|&&h| m.face(h).is_none()).count();
        assert!(nb <= 1, "vertex {v} has {nb} outgoing boundary halfedges");
        assert_eq!(nb == 1, m.is_boundary_vertex(v));
        if nb == 1 {
            assert!(m.face(h0).is_none());
        }
        for (i, &h) in out.iter().enumerate() {
            assert_eq!(m.tail(h), v);
            assert!(!out_seen[h.idx()]);
            out_seen[h.idx()] = true;
            // counter-clockwise: the next outgoing one is twin(prev(h)).
            assert_eq!(out[(i + 1) % out.len()], m.twin(m.prev(h)));
        }
        let heads: Vec<VertexId> = m.vertex_vertices(v).collect();
        assert_eq!(heads, out.iter().map(|&h| m.head(h)).collect::<Vec<_>>());
        assert_eq!(m.valence(v), out.len());
        let faces: Vec<FaceId> = m.vertex_faces(v).collect();
        assert_eq!(faces.len(), out.len() - nb);
        for &h in &out {
            // Cuts can leave two edges between one pair of vertices: any of them will do.
            let g = m.find_halfedge(v, m.head(h)).unwrap();
            assert_eq!((m.tail(g), m.head(g)), (v, m.head(h)));
        }
    }
    assert!(
        out_seen.iter().all(|&s| s),
        "a halfedge outside its tail's one-ring"
    );
    // Boundary loops close and partition the boundary halfedges.
    let loops = m.boundary_loops();
    let mut in_loop = vec![false; nh];
    for l in &loops {
        assert_eq!(m.next(*l.last().unwrap()), l[0], "boundary loop closes");
        assert_eq!(l[0], *l.iter().min().unwrap());
        for &h in l {
            assert!(m.is_boundary_halfedge(h));
            assert!(!in_loop[h.idx()]);
            in_loop[h.idx()] = true;
        }
    }
    assert_eq!(loops.iter().map(Vec::len).sum::<usize>(), n_boundary);
    // V − E + F against the counts taken from the arrays.
    let heads: BTreeSet<u32> = m.halfedges().map(|h| m.head(h).0).collect();
    let isolated = m.vertices().filter(|&v| m.is_isolated(v)).count();
    let faces: BTreeSet<u32> = m
        .halfedges()
        .filter_map(|h| m.face(h))
        .map(|f| f.0)
        .collect();
    assert_eq!(heads.len() + isolated, m.n_vertices());
    assert_eq!(faces.len(), m.n_faces());
    assert_eq!(
        m.euler_characteristic(),
        (heads.len() + isolated) as i64 - (nh / 2) as i64 + faces.len() as i64
    );
    // Edges: the input's undirected edges plus the cuts.
    assert_eq!(
        m.n_edges(),
        edge_table(soup, &kept).len() + r.n_cut_edges,
        "edges = input edges + cuts"
    );
    // Splits: exactly the reported non-manifold vertices got extra copies.
    let split: BTreeSet<VertexId> = (soup.n_vertices()..m.n_vertices())
        .map(|v| m.vertex_origin(VertexId::new(v)))
        .collect();
    assert_eq!(
        split.into_iter().collect::<Vec<_>>(),
        r.non_manifold_vertices
    );
    assert_eq!(
        m.connectivity_bytes(),
        4 * (4 * nh
            + m.n_vertices()
            + m.n_faces()
            + r.n_split_vertices
            + if r.skipped_faces.is_empty() {
                0
            } else {
                m.n_faces()
            })
    );
}

fn build(soup: &PolygonSoup) -> (SurfaceMesh, BuildReport) {
    let (m, r) = SurfaceMesh::from_soup(soup).expect("valid soup");
    check_surface(&m, &r, soup);
    // The manifold-triangle fast path gives exactly what the general path gives.
    let general = SurfaceMesh::from_soup_general(soup).expect("valid soup");
    assert_eq!((&m, &r), (&general.0, &general.1), "fast path differs");
    // The fast path's arrays are exactly as long as they need to be: the room reserved for
    // the boundary halfedges is given back, and nothing grew by doubling.
    let mut prep = prepare(soup).expect("valid soup");
    let fast = prep.all_triangles && match_manifold_triangles(&mut prep).is_some();
    if fast {
        assert_eq!(m.spare_capacity_bytes(), 0, "fast path left spare capacity");
    }
    (m, r)
}

fn soup(n_vertices: usize, faces: &[&[u32]]) -> PolygonSoup {
    PolygonSoup::from_polygons(vec![[0.0; 3]; n_vertices], faces)
}

fn loop_lengths(m: &SurfaceMesh) -> Vec<usize> {
    let mut l: Vec<usize> = m.boundary_loops().iter().map(Vec::len).collect();
    l.sort();
    l
}

// ----- shapes with known topology -----

#[test]
fn cube_quads_is_a_sphere() {
    let s = tk!(egregium_testkit::cube_quads());
    let (m, r) = build(&s);
    assert!(r.is_manifold() && r.unreferenced_vertices.is_empty());
    assert_eq!((m.n_vertices(), m.n_edges(), m.n_faces()), (8, 12, 6));
    assert_eq!(m.euler_characteristic(), 2);
    assert!(m.boundary_loops().is_empty());
    for v in m.vertices() {
        assert_eq!(m.valence(v), 3);
        assert_eq!(m.vertex_faces(v).count(), 3);
    }
    for f in m.faces() {
        assert_eq!(m.face_faces(f).count(), 4);
    }
    // Face 0 is [0, 3, 2, 1]: its halfedge leaves corner 0.
    let h = m.face_halfedge(FaceId(0));
    assert_eq!((m.tail(h), m.head(h)), (VertexId(0), VertexId(3)));
    assert_eq!(m.connectivity_bytes(), 4 * (4 * 24 + 8 + 6));
}

#[test]
fn octahedron_is_a_sphere() {
    let (m, r) = build(&tk!(egregium_testkit::octahedron()));
    assert!(r.is_manifold());
    assert_eq!((m.n_vertices(), m.n_edges(), m.n_faces()), (6, 12, 8));
    assert_eq!(m.euler_characteristic(), 2);
    assert!(
        m.vertices()
            .all(|v| m.valence(v) == 4 && !m.is_boundary_vertex(v))
    );
    // Counter-clockwise one-ring of vertex 4 (the +z apex) seen from outside: 0, 2, 1, 3.
    let ring: Vec<u32> = m.vertex_vertices(VertexId(4)).map(|v| v.0).collect();
    let k = ring.iter().position(|&v| v == 0).unwrap();
    let rot: Vec<u32> = ring[k..].iter().chain(&ring[..k]).copied().collect();
    assert_eq!(rot, vec![0, 2, 1, 3]);
}

#[test]
fn grid_has_one_boundary_loop() {
    let (n, k) = (5, 3);
    let (m, r) = build(&tk!(egregium_testkit::grid(n, k)));
    assert!(r.is_manifold());
    assert_eq!(m.euler_characteristic(), 1);
    assert_eq!(loop_lengths(&m), vec![(2 * (n + k)) as usize]);
    // The corner vertex (n, 0) of the grid: one face, its outgoing boundary halfedge first.
    let v = VertexId(n);
    assert!(m.is_boundary_vertex(v));
    let out: Vec<HalfedgeId> = m.outgoing_halfedges(v).collect();
    assert!(m.is_boundary_halfedge(out[0]));
    assert_eq!(m.vertex_faces(v).count(), 1);
    // The boundary loop runs with the hole on its left: against the faces' winding.
    let l = &m.boundary_loops()[0];
    for &h in l {
        assert!(m.face(m.twin(h)).is_some());
    }
    // Interior vertex (1, 1): valence 6.
    assert_eq!(m.valence(VertexId(n + 2)), 6);
}

#[test]
fn torus_has_euler_characteristic_zero() {
    let (m, r) = build(&tk!(egregium_testkit::torus(7, 5)));
    assert!(r.is_manifold());
    assert_eq!(m.euler_characteristic(), 0);
    assert!(m.boundary_loops().is_empty());
    assert_eq!(m.n_edges(), 3 * 7 * 5);
}

// ----- non-manifold cases -----

#[test]
fn bowtie_vertex_is_split() {
    let s = soup(5, &[&[0, 1, 2], &[0, 3, 4]]);
    let (m, r) = build(&s);
    assert_eq!(r.non_manifold_vertices, vec![VertexId(0)]);
    assert_eq!(r.n_split_vertices, 1);
    assert!(r.non_manifold_edges.is_empty() && r.winding_conflicts.is_empty());
    assert_eq!(m.n_vertices(), 6);
    assert_eq!(m.vertex_origin(VertexId(5)), VertexId(0));
    // The first fan (face 0) keeps id 0, the second gets the new id 5.
    assert_eq!(
        m.face_vertices(FaceId(0)).collect::<Vec<_>>(),
        [0, 1, 2].map(VertexId)
    );
    assert_eq!(
        m.face_vertices(FaceId(1)).collect::<Vec<_>>(),
        [5, 3, 4].map(VertexId)
    );
    assert_eq!(loop_lengths(&m), vec![3, 3]);
    assert_eq!(m.euler_characteristic(), 2);
}

#[test]
fn three_triangles_on_one_edge() {
    let s = soup(5, &[&[0, 1, 2], &[1, 0, 3], &[0, 1, 4]]);
    let (m, r) = build(&s);
    assert_eq!(r.non_manifold_edges.len(), 1);
    assert_eq!(r.non_manifold_edges[0].vertices, [VertexId(0), VertexId(1)]);
    assert_eq!(r.non_manifold_edges[0].faces, [0, 1, 2].map(FaceId));
    assert_eq!(r.n_cut_edges, 1);
    // Faces 0 and 1 keep the edge; face 2 is cut off, and with it copies of 0 and 1.
    let h = m.find_halfedge(VertexId(0), VertexId(1)).unwrap();
    assert_eq!(m.face(h), Some(FaceId(0)));
    assert_eq!(m.face(m.twin(h)), Some(FaceId(1)));
    assert_eq!(r.non_manifold_vertices, vec![VertexId(0), VertexId(1)]);
    assert_eq!(m.n_vertices(), 7);
    assert_eq!(m.n_edges(), 8);
    assert_eq!(m.euler_characteristic(), 2); // a disk of two triangles + a lone triangle
    assert_eq!(loop_lengths(&m), vec![3, 4]);
}

#[test]
fn flipped_neighbour_is_a_winding_conflict() {
    let s = soup(4, &[&[0, 1, 2], &[0, 1, 3]]);
    let (m, r) = build(&s);
    assert_eq!(
        r.winding_conflicts,
        vec![WindingConflict {
            vertices: [VertexId(0), VertexId(1)],
            faces: [FaceId(0), FaceId(1)],
        }]
    );
    assert_eq!(r.n_cut_edges, 1);
    assert_eq!(r.non_manifold_vertices, vec![VertexId(0), VertexId(1)]);
    assert_eq!(m.n_vertices(), 6);
    assert_eq!(loop_lengths(&m), vec![3, 3]);
}

#[test]
fn mobius_strip_is_cut_into_a_disk() {
    // Four quads around a band with a half twist: a_i = i, b_i = 4 + i.
    let s = soup(
        8,
        &[
            &[0, 1, 5, 4],
            &[1, 2, 6, 5],
            &[2, 3, 7, 6],
            &[3, 4, 0, 7], // closes rung 3 to rung 0 flipped
        ],
    );
    let (m, r) = build(&s);
    assert_eq!(
        r.winding_conflicts,
        vec![WindingConflict {
            vertices: [VertexId(4), VertexId(0)],
            faces: [FaceId(0), FaceId(3)],
        }]
    );
    assert_eq!(r.non_manifold_vertices, vec![VertexId(0), VertexId(4)]);
    assert_eq!(m.n_vertices(), 10);
    assert_eq!(m.euler_characteristic(), 1);
    assert_eq!(loop_lengths(&m), vec![10]);
}

#[test]
fn duplicate_face_in_a_closed_mesh_is_cut_off() {
    let mut s = tk!(egregium_testkit::octahedron());
    let p = s.polygon(2).to_vec();
    s.push_polygon(&p);
    let (m, r) = build(&s);
    assert_eq!(r.non_manifold_edges.len(), 3);
    assert_eq!(r.n_cut_edges, 3);
    assert_eq!(r.non_manifold_vertices.len(), 3);
    // The octahedron stays closed; the duplicate becomes a lone triangle.
    assert_eq!(m.euler_characteristic(), 2 + 1);
    assert_eq!(loop_lengths(&m), vec![3]);
}

#[test]
fn double_cone_apex_is_split() {
    // Two closed tetrahedra sharing only vertex 0.
    let s = soup(
        7,
        &[
            &[0, 2, 1],
            &[0, 3, 2],
            &[0, 1, 3],
            &[1, 2, 3],
            &[0, 5, 4],
            &[0, 6, 5],
            &[0, 4, 6],
            &[4, 5, 6],
        ],
    );
    let (m, r) = build(&s);
    assert_eq!(r.non_manifold_vertices, vec![VertexId(0)]);
    assert_eq!(m.n_vertices(), 8);
    assert_eq!(m.euler_characteristic(), 4);
    assert!(m.boundary_loops().is_empty());
}

#[test]
fn edge_twice_in_one_direction_at_a_fan() {
    // Around vertex 0 the corners arrive from distinct vertices but two leave along 0 → 1:
    // the fan links are not one-to-one, which the fast path must refuse (the general path
    // cuts the edge and reports the conflict).
    let closed_plus = soup(5, &[&[0, 1, 2], &[0, 2, 3], &[0, 3, 1], &[0, 1, 4]]);
    let (_, r) = build(&closed_plus);
    // Edge {0, 1} has three faces (two of them 0 → 1).
    assert_eq!(r.non_manifold_edges.len(), 1);
    let mut prep = super::prepare(&closed_plus).unwrap();
    assert!(super::match_manifold_triangles(&mut prep).is_none());
    // The same on an open fan (one corner without clockwise neighbour): 0 → 2 twice.
    let open = soup(6, &[&[0, 1, 2], &[0, 2, 3], &[0, 3, 4], &[0, 2, 5]]);
    let (_, r) = build(&open);
    assert_eq!(r.non_manifold_edges.len(), 1);
    let mut prep = super::prepare(&open).unwrap();
    assert!(super::match_manifold_triangles(&mut prep).is_none());
}

#[test]
fn high_valence_fans() {
    // Vertex 0 has valence n, above the fast path's per-vertex cap (64 corners).
    let n = 100u32;
    let rim = |i: u32| 1 + i % n;
    // Open disk around 0 (faces in a scrambled order), and the closed bipyramid.
    let mut disk: Vec<Vec<u32>> = (0..n - 1).map(|i| vec![0, rim(i), rim(i + 1)]).collect();
    disk.sort_by_key(|f| (f[1] * 37) % n);
    let bipyramid: Vec<Vec<u32>> = (0..n)
        .flat_map(|i| [vec![0, rim(i), rim(i + 1)], vec![n + 1, rim(i + 1), rim(i)]])
        .collect();
    let make = |nv: u32, faces: &[Vec<u32>]| {
        let faces: Vec<&[u32]> = faces.iter().map(Vec::as_slice).collect();
        soup(nv as usize, &faces)
    };
    let (m, r) = build(&make(n + 1, &disk));
    assert!(r.is_manifold());
    assert_eq!(m.valence(VertexId(0)), n as usize);
    let (m, r) = build(&make(n + 2, &bipyramid));
    assert!(r.is_manifold());
    assert_eq!(m.euler_characteristic(), 2);
    // Defects at the big vertex: a second disk on the apex (bowtie), a flipped face, a
    // duplicated face.
    let mut bowtie = bipyramid[..2 * n as usize].to_vec();
    bowtie.extend((0..n).map(|i| vec![0, n + 2 + (i + 1) % n, n + 2 + i]));
    let (_, r) = build(&make(2 * n + 2, &bowtie));
    assert_eq!(r.non_manifold_vertices, vec![VertexId(0)]);
    let mut flipped = bipyramid.clone();
    flipped[4].reverse();
    let (_, r) = build(&make(n + 2, &flipped));
    assert!(!r.winding_conflicts.is_empty());
    let mut doubled = bipyramid.clone();
    doubled.push(bipyramid[6].clone());
    let (_, r) = build(&make(n + 2, &doubled));
    assert!(!r.non_manifold_edges.is_empty());
}

#[test]
fn unreferenced_and_degenerate() {
    let s = soup(
        7,
        &[
            &[0, 1, 2],
            &[1, 1, 2],
            &[0, 2, 3],
            &[3, 4],
            &[0, 3, 5, 2, 6, 3],
        ],
    );
    let (m, r) = build(&s);
    assert_eq!(
        r.skipped_faces,
        vec![
            SkippedFace {
                face: FaceId(1),
                reason: SkipReason::RepeatedVertex {
                    vertex: VertexId(1)
                },
            },
            SkippedFace {
                face: FaceId(3),
                reason: SkipReason::TooFewCorners { corners: 2 },
            },
            SkippedFace {
                face: FaceId(4),
                reason: SkipReason::RepeatedVertex {
                    vertex: VertexId(3)
                },
            },
        ]
    );
    assert_eq!(r.unreferenced_vertices, [4, 5, 6].map(VertexId));
    assert_eq!(m.n_faces(), 2);
    assert_eq!(m.face_origin(FaceId(1)), FaceId(2));
    assert!(m.is_isolated(VertexId(4)) && m.vertex_halfedge(VertexId(6)).is_none());
    assert_eq!(m.n_vertices(), 7);
    assert_eq!(m.euler_characteristic(), 1 + 3);
}

#[test]
fn large_polygon_and_mixed_sizes() {
    // A hexagon fanned by quads and a triangle, sharing edges.
    let s = soup(
        9,
        &[
            &[0, 1, 2, 3, 4, 5],
            &[1, 0, 6, 7],
            &[2, 1, 7],
            &[3, 2, 7, 8],
        ],
    );
    let (m, r) = build(&s);
    assert!(r.is_manifold());
    assert_eq!(m.face_degree(FaceId(0)), 6);
    assert_eq!(m.euler_characteristic(), 1);
    assert_eq!(loop_lengths(&m).len(), 1);
    // Repeated vertex in a long polygon (> 16 corners) is found too.
    let mut big: Vec<u32> = (0..20).collect();
    big[19] = 3;
    let s = PolygonSoup::from_polygons(vec![[0.0; 3]; 20], &[big]);
    let (_, r) = build(&s);
    assert_eq!(
        r.skipped_faces[0].reason,
        SkipReason::RepeatedVertex {
            vertex: VertexId(3)
        }
    );
}

#[test]
fn empty_soup() {
    let (m, r) = build(&PolygonSoup::new());
    assert_eq!((m.n_vertices(), m.n_edges(), m.n_faces()), (0, 0, 0));
    assert!(r.is_manifold());
}

#[test]
fn structural_errors() {
    let s = soup(3, &[&[0, 1, 2], &[0, 1, 3]]);
    assert_eq!(
        SurfaceMesh::from_soup(&s).unwrap_err(),
        Error::IndexOutOfRange {
            face: 1,
            vertex: 3,
            n_vertices: 3
        }
    );
    let mut s = soup(3, &[&[0, 1, 2]]);
    s.offsets = vec![0, 4];
    assert_eq!(
        SurfaceMesh::from_soup(&s).unwrap_err(),
        Error::BadOffsets { face: 0 }
    );
    let mut s = soup(4, &[&[0, 1, 2], &[0, 2, 3]]);
    s.offsets = vec![0, 4, 3, 6];
    assert_eq!(
        SurfaceMesh::from_soup(&s).unwrap_err(),
        Error::BadOffsets { face: 1 }
    );
}

#[test]
fn bowtie_and_a_third_face_on_an_edge() {
    // vertex 0 joins two fans; edge 0-1 has three faces, the third (face 3) is cut off
    let s = soup(6, &[&[0, 1, 2], &[0, 3, 4], &[1, 0, 5], &[0, 1, 4]]);
    let (m, r) = build(&s);
    assert_eq!(r.non_manifold_edges.len(), 1);
    // the halfedge of face `f` from input vertex `a` to input vertex `b`
    let edge = |f: u32, a: u32, b: u32| {
        let o = |v| m.vertex_origin(v).0;
        m.face_halfedges(FaceId(f))
            .find(|&h| (o(m.tail(h)), o(m.head(h))) == (a, b))
            .expect("the face has that edge")
    };
    let h = edge(3, 0, 1);
    assert!(
        m.face(m.twin(h)).is_none(),
        "the third face on edge 0-1 is cut"
    );
    // the first face keeps its twin across 0-1: face 2, which runs from 1 to 0
    assert_eq!(m.twin(edge(0, 0, 1)), edge(2, 1, 0));
}

// ----- manifold input keeps its ids under any face order and vertex numbering -----

fn permuted(s: &PolygonSoup, vperm: &[u32], fperm: &[usize], rot: &[usize]) -> PolygonSoup {
    let polys: Vec<Vec<u32>> = fperm
        .iter()
        .enumerate()
        .map(|(i, &f)| {
            let p = s.polygon(f);
            let k = rot[i % rot.len()] % p.len();
            p[k..]
                .iter()
                .chain(&p[..k])
                .map(|&v| vperm[v as usize])
                .collect()
        })
        .collect();
    PolygonSoup::from_polygons(s.positions.clone(), &polys)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn manifold_shapes_keep_ids(
        seed in 0usize..4,
        vkeys in prop::collection::vec(any::<u32>(), 200),
        fkeys in prop::collection::vec(any::<u32>(), 200),
        rot in prop::collection::vec(0usize..4, 1..8),
    ) {
        let (s, chi, loops) = match seed {
            0 => (tk!(egregium_testkit::torus(6, 5)), 0, 0),
            1 => (tk!(egregium_testkit::grid(5, 4)), 1, 1),
            2 => (tk!(egregium_testkit::cube_quads()), 2, 0),
            _ => (tk!(egregium_testkit::octahedron()), 2, 0),
        };
        let mut vperm: Vec<u32> = (0..s.n_vertices() as u32).collect();
        vperm.sort_by_key(|&v| vkeys[v as usize]);
        let mut fperm: Vec<usize> = (0..s.n_faces()).collect();
        fperm.sort_by_key(|&f| fkeys[f]);
        let p = permuted(&s, &vperm, &fperm, &rot);
        let (m, r) = build(&p);
        prop_assert!(r.is_manifold());
        prop_assert_eq!(m.n_vertices(), s.n_vertices());
        prop_assert_eq!(m.euler_characteristic(), chi);
        prop_assert_eq!(m.boundary_loops().len(), loops);
        for f in m.faces() {
            let vs: Vec<u32> = m.face_vertices(f).map(|v| v.0).collect();
            prop_assert_eq!(&vs[..], p.polygon(f.idx()));
        }
    }

    #[test]
    fn random_soups(
        n_v in 1u32..10,
        faces in prop::collection::vec(prop::collection::vec(0u32..10, 0..7), 0..24),
    ) {
        let faces: Vec<Vec<u32>> = faces
            .into_iter()
            .map(|p| p.into_iter().map(|v| v % n_v).collect())
            .collect();
        let s = PolygonSoup::from_polygons(vec![[0.0; 3]; n_v as usize + 2], &faces);
        build(&s);
    }

    #[test]
    fn random_triangle_soups(
        n_v in 3u32..9,
        faces in prop::collection::vec(prop::array::uniform3(0u32..9), 0..24),
    ) {
        let faces: Vec<[u32; 3]> = faces.into_iter().map(|t| t.map(|v| v % n_v)).collect();
        let s = PolygonSoup::from_triangles(vec![[0.0; 3]; n_v as usize + 1], &faces);
        build(&s);
    }

    #[test]
    fn perturbed_shapes(
        seed in 0usize..4,
        ops in prop::collection::vec((0u8..5, any::<u32>(), any::<u32>()), 0..8),
    ) {
        // A manifold shape, damaged: faces flipped, duplicated, removed, vertices merged
        // (bowties and non-manifold edges), faces given a repeated corner.
        let s = match seed {
            0 => tk!(egregium_testkit::torus(4, 3)),
            1 => tk!(egregium_testkit::grid(3, 3)),
            2 => tk!(egregium_testkit::cube_quads()),
            _ => tk!(egregium_testkit::octahedron()),
        };
        let nv = s.n_vertices() as u32;
        let mut polys: Vec<Vec<u32>> = s.polygons().map(<[u32]>::to_vec).collect();
        for (op, a, b) in ops {
            if polys.is_empty() {
                break;
            }
            let i = a as usize % polys.len();
            match op {
                0 => polys[i].reverse(),
                1 => {
                    let p = polys[i].clone();
                    polys.push(p);
                }
                2 => {
                    polys.remove(i);
                }
                3 => {
                    let (x, y) = (a % nv, b % nv);
                    for p in &mut polys {
                        for v in p.iter_mut() {
                            if *v == x {
                                *v = y;
                            }
                        }
                    }
                }
                _ => {
                    let k = b as usize % polys[i].len();
                    let v0 = polys[i][0];
                    polys[i][k] = v0;
                }
            }
        }
        let s = PolygonSoup::from_polygons(s.positions.clone(), &polys);
        build(&s);
    }
}

/// Minimal OBJ reader: `v x y z` and `f` lines (the first number of each corner, 1-based or
/// negative); everything else is ignored.
fn read_simple_obj(path: &std::path::Path) -> Option<PolygonSoup> {
    let text = std::fs::read_to_string(path).ok()?;
    let mut pos = Vec::new();
    let mut faces: Vec<Vec<u32>> = Vec::new();
    for line in text.lines() {
        let mut it = line.split_whitespace();
        match it.next() {
            Some("v") => {
                let c: Vec<f64> = it.take(3).map(|x| x.parse().unwrap()).collect();
                pos.push([c[0], c[1], c[2]]);
            }
            Some("f") => faces.push(
                it.map(|t| {
                    let i: i64 = t.split('/').next().unwrap().parse().unwrap();
                    (if i < 0 { pos.len() as i64 + i } else { i - 1 }) as u32
                })
                .collect(),
            ),
            _ => {}
        }
    }
    let polys: Vec<&[u32]> = faces.iter().map(|f| &f[..]).collect();
    Some(PolygonSoup::from_polygons(pos, &polys))
}

/// The fast path against the general path (and the full mesh checks) on real meshes: closed
/// ones, one with a boundary, and ones whose defects send the fast path back midway.
#[test]
fn shared_meshes_fast_path_equals_general() {
    let Some(dir) = egregium_testkit::shared_meshes() else {
        return;
    };
    for name in [
        "horse_binary.ply",
        "igea.ply",
        "face.obj",
        "spot.obj",
        "cow.obj",
        "truck.obj",
    ] {
        let path = dir.join(name);
        let soup = if name.ends_with(".ply") {
            read_simple_ply(&path)
        } else {
            read_simple_obj(&path)
        };
        let soup = soup.unwrap_or_else(|| panic!("{name}: unreadable"));
        let (m, r) = build(&soup);
        assert_eq!(m.n_faces(), soup.n_faces(), "{name}");
        // cow has a non-manifold vertex, truck non-manifold edges: the general path's cases.
        let manifold = !matches!(name, "cow.obj" | "truck.obj");
        assert_eq!(r.is_manifold(), manifold, "{name}");
        if soup.is_triangle_mesh() {
            let mut prep = super::prepare(&soup).unwrap();
            let fast = super::match_manifold_triangles(&mut prep).is_some();
            assert_eq!(fast, manifold, "{name}: fast path taken");
        }
    }
}

/// A boundary longer than the room the fast path reserves for it before counting it (a
/// 400 × 1 strip: all 802 vertices on the boundary, room for 288) gets fresh arrays of the
/// exact length once counted: the same mesh as the general path, and no spare capacity
/// (both checked by `build`).
#[test]
fn boundary_longer_than_the_reserved_room() {
    let s = tk!(egregium_testkit::grid(400, 1));
    assert!(s.n_vertices() > super::build::boundary_room(s.n_vertices()));
    let (m, r) = build(&s);
    assert!(r.is_manifold());
    assert_eq!(loop_lengths(&m), vec![802]);
    let mut prep = prepare(&s).unwrap();
    let fast = match_manifold_triangles(&mut prep).unwrap();
    assert_eq!(fast.n_boundary, 802);
}

// ----- speed (release, run with `--ignored --nocapture`) -----

/// Minimal reader of a binary little-endian PLY with `float x y z` vertices (further float
/// properties skipped) and `uchar int vertex_indices` triangles (igea, horse).
fn read_simple_ply(path: &std::path::Path) -> Option<PolygonSoup> {
    let bytes = std::fs::read(path).ok()?;
    let end = bytes.windows(11).position(|w| w == b"end_header\n")? + 11;
    let header = std::str::from_utf8(&bytes[..end]).ok()?;
    let count = |name: &str| -> Option<usize> {
        header
            .lines()
            .find(|l| l.starts_with(&format!("element {name} ")))?
            .split_whitespace()
            .nth(2)?
            .parse()
            .ok()
    };
    let (nv, nf) = (count("vertex")?, count("face")?);
    let vertex_props = header
        .split("element face")
        .next()?
        .lines()
        .filter(|l| l.starts_with("property float"))
        .count();
    let mut pos = Vec::with_capacity(nv);
    let mut at = end;
    let f32_at = |i: usize| f32::from_le_bytes(bytes[i..i + 4].try_into().unwrap());
    for _ in 0..nv {
        pos.push([
            f64::from(f32_at(at)),
            f64::from(f32_at(at + 4)),
            f64::from(f32_at(at + 8)),
        ]);
        at += 4 * vertex_props;
    }
    let mut tris = Vec::with_capacity(nf);
    for _ in 0..nf {
        assert_eq!(bytes[at], 3);
        let i = |k: usize| {
            u32::from_le_bytes(bytes[at + 1 + 4 * k..at + 5 + 4 * k].try_into().unwrap())
        };
        tris.push([i(0), i(1), i(2)]);
        at += 13;
    }
    Some(PolygonSoup::from_triangles(pos, &tris))
}

/// Minor page faults of this process so far (`/proc/self/stat` field 10), if readable.
fn minor_faults() -> Option<u64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    let rest = &stat[stat.rfind(')')? + 2..];
    rest.split_whitespace().nth(7)?.parse().ok()
}

/// Nanoseconds this thread has run on a CPU (`/proc/thread-self/schedstat`), if readable:
/// unlike wall time, it leaves out the waits for a CPU on a loaded machine.
fn cpu_ns() -> Option<u64> {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    s.split_whitespace().next()?.parse().ok()
}

/// Median of `v` (sorted in place).
fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn time_builds(name: &str, s: &PolygonSoup) {
    let reps = 11;
    let (mut t_sm, mut faults) = (Vec::new(), Vec::new());
    let mut cpu_sm = Vec::new();
    let mut out = None;
    for _ in 0..reps {
        let (f0, c0) = (minor_faults(), cpu_ns());
        let t = std::time::Instant::now();
        let built = SurfaceMesh::from_soup(s).unwrap();
        t_sm.push(t.elapsed().as_secs_f64());
        if let (Some(a), Some(b)) = (c0, cpu_ns()) {
            cpu_sm.push((b - a) as f64 * 1e-9);
        }
        if let (Some(a), Some(b)) = (f0, minor_faults()) {
            faults.push((b - a) as f64);
        }
        out = Some(built);
    }
    let best = t_sm.iter().copied().fold(f64::MAX, f64::min);
    let (m, r) = out.unwrap();
    let nf = s.n_faces() as f64;
    println!(
        "{name}: {} faces, {} vertices; SurfaceMesh best {:.1} ms, median {:.1} ms, on CPU median {:.1} ms, {:.0} page faults (median), {:.1} B/face; manifold {}, χ {}",
        s.n_faces(),
        s.n_vertices(),
        best * 1e3,
        median(&mut t_sm) * 1e3,
        if cpu_sm.is_empty() {
            f64::NAN
        } else {
            median(&mut cpu_sm) * 1e3
        },
        if faults.is_empty() {
            f64::NAN
        } else {
            median(&mut faults)
        },
        m.connectivity_bytes() as f64 / nf,
        r.is_manifold(),
        m.euler_characteristic()
    );
    assert!(m.connectivity_bytes() as f64 / nf <= 64.0);
    assert_eq!(m.n_faces(), s.n_faces());
}

fn shuffle_faces(s: &PolygonSoup) -> PolygonSoup {
    // A fixed pseudo-random permutation (random sort keys).
    let mut rng = crate::rng::SplitMix64::new(0x9e37_79b9_7f4a_7c15);
    let mut keys: Vec<(u64, usize)> = (0..s.n_faces()).map(|f| (rng.next_u64(), f)).collect();
    keys.sort_unstable();
    let polys: Vec<&[u32]> = keys.iter().map(|&(_, f)| s.polygon(f)).collect();
    PolygonSoup::from_polygons(s.positions.clone(), &polys)
}

#[test]
#[ignore = "timing: run in release with --ignored --nocapture"]
fn speed_build() {
    let torus = tk!(egregium_testkit::torus(1000, 537));
    time_builds("torus 1000x537", &torus);
    time_builds("torus 1000x537, shuffled faces", &shuffle_faces(&torus));
    let igea = egregium_testkit::shared_meshes()
        .map(|p| p.join("igea_loop1.ply"))
        .and_then(|p| read_simple_ply(&p));
    if let Some(igea) = igea {
        time_builds("igea_loop1", &igea);
        time_builds("igea_loop1, shuffled faces", &shuffle_faces(&igea));
        let (m, r) = SurfaceMesh::from_soup(&igea).unwrap();
        check_surface(&m, &r, &igea);
    }
}

/// One build for instruction counts: `EGREGIUM_BUILD=sm|sm-shuffled` picks it; run under `valgrind --tool=callgrind --toggle-collect='*from_soup*'`. Natively
/// (`--nocapture`) it prints the build's time and minor page faults in a fresh process. The
/// mesh is igea_loop1 unless `EGREGIUM_MESH` names a binary PLY or an OBJ (as the readers
/// above take them) or `grid:N` (the testkit's N × N grid, 2N² triangles, with a boundary).
#[test]
#[ignore]
fn callgrind_build() {
    let mesh = std::env::var("EGREGIUM_MESH").ok();
    let soup = match mesh.as_deref() {
        Some(g) if g.starts_with("grid:") => {
            let n = g[5..].parse().expect("EGREGIUM_MESH=grid:N");
            Some(tk!(egregium_testkit::grid(n, n)))
        }
        Some(p) if p.ends_with(".obj") => read_simple_obj(std::path::Path::new(p)),
        Some(p) => read_simple_ply(std::path::Path::new(p)),
        None => egregium_testkit::shared_meshes()
            .map(|p| p.join("igea_loop1.ply"))
            .and_then(|p| read_simple_ply(&p)),
    };
    let Some(soup) = soup else {
        assert!(mesh.is_none(), "EGREGIUM_MESH={mesh:?}: unreadable");
        return;
    };
    let which = std::env::var("EGREGIUM_BUILD").unwrap_or_else(|_| "sm".into());
    let s = if which.ends_with("shuffled") {
        shuffle_faces(&soup)
    } else {
        soup
    };
    let (f0, c0, t) = (minor_faults(), cpu_ns(), std::time::Instant::now());
    let (m, _) = SurfaceMesh::from_soup(&s).unwrap();
    assert_eq!(m.n_faces(), s.n_faces());
    let spare = m.spare_capacity_bytes();
    // The first build of a process: every array is fresh memory.
    let ms = t.elapsed().as_secs_f64() * 1e3;
    println!(
        "{which}: {} faces, {spare} bytes of spare capacity",
        s.n_faces()
    );
    let cpu = cpu_ns()
        .zip(c0)
        .map_or(f64::NAN, |(b, a)| (b - a) as f64 * 1e-6);
    if let (Some(a), Some(b)) = (f0, minor_faults()) {
        println!(
            "{which}: first build {ms:.1} ms wall, {cpu:.1} ms on CPU, {} minor page faults",
            b - a
        );
    }
    // EGREGIUM_REPS=n: then n builds, each dropped before the next (as `time_ops` does), so
    // the allocator reuses memory the way it does there.
    let reps: usize = std::env::var("EGREGIUM_REPS")
        .ok()
        .and_then(|r| r.parse().ok())
        .unwrap_or(0);
    if reps == 0 {
        return;
    }
    let (mut wall, mut cpu, mut faults) = (Vec::new(), Vec::new(), Vec::new());
    for _ in 0..reps {
        let (f0, c0, t) = (minor_faults(), cpu_ns(), std::time::Instant::now());
        std::hint::black_box(SurfaceMesh::from_soup(&s).unwrap());
        wall.push(t.elapsed().as_secs_f64() * 1e3);
        if let (Some(a), Some(b)) = (c0, cpu_ns()) {
            cpu.push((b - a) as f64 * 1e-6);
        }
        if let (Some(a), Some(b)) = (f0, minor_faults()) {
            faults.push((b - a) as f64);
        }
    }
    let min = |v: &[f64]| v.iter().copied().fold(f64::INFINITY, f64::min);
    println!(
        "{which}: {reps} dropped builds: wall median {:.1} ms (fastest {:.1}), on CPU median {:.1} ms (fastest {:.1}), {:.0} minor page faults (median)",
        median(&mut wall.clone()),
        min(&wall),
        median(&mut cpu.clone()),
        min(&cpu),
        median(&mut faults)
    );
}
