//! `.bpt` networks: reading and writing (with the bad-input corpus), the teapot's edge
//! structure and continuity, and its welded tessellation.

use egregium_core::diagnose;
use egregium_parametric::{
    BezierPatch, CubicBasis, DomainEdge, Error, NetworkOptions, PatchNetwork, Regularity,
    VertexAttributes, read_bpt, read_bpt_file, write_bpt,
};

fn teapot_text() -> String {
    let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/teapot.bpt");
    std::fs::read_to_string(p).unwrap()
}

fn teapot() -> PatchNetwork {
    PatchNetwork::new(read_bpt(&teapot_text()).unwrap(), NetworkOptions::default()).unwrap()
}

/// Reading and writing round-trips the teapot exactly (the shortest round-trip decimal
/// form writes the file's own numbers back).
#[test]
fn bpt_round_trips() {
    let text = teapot_text();
    let patches = read_bpt(&text).unwrap();
    assert_eq!(patches.len(), 32);
    assert!(patches.iter().all(|p| p.degree() == [3, 3]));
    assert_eq!(write_bpt(&patches), text);
    assert_eq!(read_bpt(&write_bpt(&patches)).unwrap(), patches);
    // Degrees other than 3 and blank lines.
    let q = BezierPatch::new(
        [2, 1],
        (0..6).map(|k| [k as f64 * 0.1, -1e-300, 1e300]).collect(),
    )
    .unwrap();
    let t = write_bpt(std::slice::from_ref(&q));
    assert_eq!(read_bpt(&t.replace('\n', "\n\n")).unwrap(), vec![q]);
}

/// The error of `text`, as its display line.
fn error(text: &str) -> String {
    match read_bpt(text) {
        Err(e @ Error::Bpt { .. }) => e.to_string(),
        other => panic!("expected a bpt error, got {other:?}"),
    }
}

/// Bad input: one error naming the line, never a panic; a huge declared count allocates
/// nothing (it fails at the end of the data).
#[test]
fn bad_bpt_files_name_the_line() {
    let text = teapot_text();
    let lines: Vec<&str> = text.lines().collect();
    let with = |k: usize, line: &str| {
        let mut l = lines.clone();
        l[k] = line;
        l.join("\n")
    };
    assert_eq!(
        error(&with(0, "33")),
        "bpt line 546: unexpected end of file: expected the degrees of patch 33 of 33"
    );
    assert_eq!(
        error(&with(0, "31")),
        "bpt line 529: trailing data after the last of the 31 patches"
    );
    assert_eq!(
        error(&with(0, "18446744073709551615")),
        "bpt line 546: unexpected end of file: expected the degrees of patch 33 of 18446744073709551615"
    );
    assert!(
        error(&with(0, "99999999999999999999999"))
            .starts_with("bpt line 1: `99999999999999999999999` is not a patch count")
    );
    assert!(error(&with(0, "-1")).starts_with("bpt line 1:"));
    assert_eq!(
        error(&with(1, "40 3")),
        "bpt line 2: degree `40` is not an integer in 1..=32"
    );
    assert_eq!(
        error(&with(1, "0 3")),
        "bpt line 2: degree `0` is not an integer in 1..=32"
    );
    assert_eq!(
        error(&with(4, "1 nan 2")),
        "bpt line 5: coordinate `nan` is not finite"
    );
    assert_eq!(
        error(&with(4, "1 1e999 2")),
        "bpt line 5: coordinate `1e999` is not finite"
    );
    assert_eq!(error(&with(4, "1 x 2")), "bpt line 5: `x` is not a number");
    assert_eq!(
        error(&with(4, "1 2")),
        "bpt line 5: expected control point 3 of 16 of patch 1 (3 values), found 2 values"
    );
    assert_eq!(
        error(&format!("{text}garbage\n")),
        "bpt line 546: trailing data after the last of the 32 patches"
    );
    assert_eq!(
        error(""),
        "bpt line 1: unexpected end of file: expected the number of patches"
    );
    assert_eq!(
        error("1\n3 3\n0 0 0\n"),
        "bpt line 4: unexpected end of file: expected control point 2 of 16 of patch 1"
    );
    assert!(read_bpt_file(std::path::Path::new("/nonexistent/teapot.bpt")).is_err());
}

/// The teapot's structure (Newell's 32 patches: rim 0–3, body 4–11, handle 12–15, spout
/// 16–19, lid 20–27, bottom 28–31): 52 shared edges, 8 collapsed ones at the lid's and the
/// bottom's centres, and 16 open ones — the rim's top, the lid's lower edge and the two ends
/// of the handle and of the spout. The shared edges meet exactly (C⁰ gap at rounding),
/// with tangent planes within 2e-6° (G¹ to the data's precision) but not C¹ (the cross
/// derivatives jump by up to 2.19).
#[test]
fn teapot_continuity_matches_its_known_structure() {
    let c = teapot().continuity();
    assert_eq!(
        (
            c.shared.len(),
            c.open.len(),
            c.collapsed.len(),
            c.ambiguous.len()
        ),
        (52, 16, 8, 0)
    );
    let open: Vec<(usize, DomainEdge)> = c.open.iter().map(|e| (e.patch, e.edge)).collect();
    use DomainEdge::{UMax, UMin};
    let want = [
        (0, UMin),
        (1, UMin),
        (2, UMin),
        (3, UMin),
        (12, UMin),
        (13, UMin),
        (14, UMax),
        (15, UMax),
        (16, UMin),
        (17, UMin),
        (18, UMax),
        (19, UMax),
        (24, UMax),
        (25, UMax),
        (26, UMax),
        (27, UMax),
    ];
    assert_eq!(open, want);
    let collapsed: Vec<usize> = c.collapsed.iter().map(|e| e.patch).collect();
    assert_eq!(collapsed, vec![20, 21, 22, 23, 28, 29, 30, 31]);
    assert!(c.collapsed.iter().all(|e| e.edge == UMin));
    assert!(c.c0_max_gap < 1e-15, "{}", c.c0_max_gap);
    assert!(c.g1_max_angle_deg < 2e-6, "{}", c.g1_max_angle_deg);
    assert!((c.c1_max_jump - 2.19375).abs() < 1e-12, "{}", c.c1_max_jump);
    assert!(c.shared.iter().all(|s| !s.orientation_flipped));
    // Some joins are C¹ (the body's quadrants), some only G¹ (the rim to the body).
    assert!(c.shared.iter().any(|s| s.c1_relative_jump < 1e-12));
    assert!(c.shared.iter().any(|s| s.c1_relative_jump > 0.1));
}

/// The welded tessellation: three.js's triangle count 32·2n² − 8n (the degenerate triangles
/// at the two centres dropped), no zero-area face, edge-manifold, consistently wound, and
/// crack-free: its only boundary edges are the 16 open patch edges' n segments each, in 6
/// loops. The lid's and the bottom's centres are one vertex each, with a vertical limit
/// normal.
#[test]
fn teapot_tessellates_into_one_crack_free_mesh() {
    let net = teapot();
    for n in [2usize, 7, 24] {
        let m = net.tessellate(n).unwrap();
        let d = diagnose(&m.soup);
        assert_eq!(m.soup.n_faces(), 32 * 2 * n * n - 8 * n, "n = {n}");
        assert_eq!(
            (
                d.n_faces_zero_area,
                d.n_faces_repeated_index,
                d.n_duplicate_vertex_positions
            ),
            (0, 0, 0)
        );
        assert!(d.is_edge_manifold && d.is_winding_consistent, "{d:?}");
        assert_eq!((d.n_boundary_edges, d.n_boundary_loops), (16 * n, 6));
        // The triangles patch by patch: 2n² a patch, n fewer where an edge collapses (the
        // lid's and the bottom's four each); an interior vertex lies on its faces' patch.
        let fp = m.face_patch();
        assert_eq!(fp.len(), m.soup.n_faces());
        assert!(fp.windows(2).all(|w| w[0] <= w[1]));
        let counts: Vec<usize> = (0..32)
            .map(|k| fp.iter().filter(|&&p| p == k).count())
            .collect();
        assert!(
            counts.iter().all(|&c| c == 2 * n * n || c == 2 * n * n - n),
            "{counts:?}"
        );
        assert_eq!(counts.iter().filter(|&&c| c < 2 * n * n).count(), 8);
        assert_eq!(m.origin().len(), m.soup.n_vertices());
        for (f, p) in m.soup.polygons().enumerate() {
            for &v in p {
                let (k, [u, w]) = m.origin()[v as usize];
                if u > 0.0 && u < 1.0 && w > 0.0 && w < 1.0 {
                    assert_eq!(k, fp[f], "face {f}, vertex {v}");
                }
            }
        }
        assert_eq!(m.irregular.len(), 2);
        for &(v, why) in &m.irregular {
            assert_eq!(why, Regularity::ApproachLimit);
            let p = m.soup.positions[v as usize];
            assert!(
                p[0] == 0.0 && p[1] == 0.0 && (p[2] == 0.0 || p[2] == 3.15),
                "{p:?}"
            );
            let nz = m.soup.attributes.vertex_normals.as_ref().unwrap()[v as usize][2];
            assert!((nz.abs() - 1.0).abs() < 1e-12, "{nz}");
        }
    }
    assert!(net.tessellate(0).is_err());
    assert!(net.tessellate(usize::MAX).is_err());
    assert!(net.tessellate(1 << 12).is_err());
}

/// The B-spline reading of the nets is a different surface (its patches do not meet) and
/// needs bicubic patches.
#[test]
fn bspline_networks() {
    let patches = read_bpt(&teapot_text()).unwrap();
    let opts = NetworkOptions {
        basis: CubicBasis::BSpline,
        ..Default::default()
    };
    let net = PatchNetwork::new(patches, opts).unwrap();
    assert!(net.tessellate(4).unwrap().soup.n_faces() > 0);
    let q = BezierPatch::new([2, 3], vec![[0.0; 3]; 12]).unwrap();
    assert!(matches!(
        PatchNetwork::new(vec![q], opts),
        Err(Error::InvalidControl { .. })
    ));
    let bad = NetworkOptions {
        tolerance: f64::NAN,
        ..Default::default()
    };
    assert!(PatchNetwork::new(vec![], bad).is_err());
}

/// `../shared/data/patches/teapot.bpt` holds the same numbers as tests/data/teapot.bpt up to
/// their signs: it lost every minus sign (three.js writes `- 0.784`), so its quadrants all
/// lie in x, y ≥ 0 and its patches coincide in pairs. Ours is regenerated from three.js's
/// table with the signs (tests/data/README.md).
#[test]
fn shared_teapot_is_ours_without_signs() {
    let Some(shared) = egregium_testkit::shared_data() else {
        return;
    };
    let path = shared.join("patches/teapot.bpt");
    let Ok(theirs) = read_bpt_file(&path) else {
        eprintln!(
            "SKIPPED (shared_teapot_is_ours_without_signs): {} is absent",
            path.display()
        );
        return;
    };
    let ours = read_bpt(&teapot_text()).unwrap();
    assert_eq!(theirs.len(), ours.len());
    let mut negative = 0;
    for (a, b) in theirs.iter().zip(&ours) {
        for (p, q) in a.control().iter().zip(b.control()) {
            assert_eq!(p.map(f64::abs), q.map(f64::abs));
            negative += q.iter().filter(|x| **x < 0.0).count();
            if p.iter().any(|x| *x < 0.0) {
                eprintln!(
                    "note: the shared teapot has negative coordinates now; compare it as it is"
                );
                return;
            }
        }
    }
    assert!(negative > 0);
    let c = PatchNetwork::new(theirs, NetworkOptions::default())
        .unwrap()
        .continuity();
    assert!(
        !c.ambiguous.is_empty(),
        "the sign-less teapot's patches coincide in pairs"
    );
}

/// The tessellation's attributes are each vertex's exact geometry, bit for bit what
/// `PatchNetwork::geometry` gives at its patch and parameters (the grid evaluation sums the
/// same products in the same order as the pointwise one), and interior vertices lie at the
/// evaluated point: for the teapot in both bases and for a network of other degrees.
#[test]
fn tessellation_attributes_are_the_pointwise_geometry() {
    let patches = read_bpt(&teapot_text()).unwrap();
    // Two patches of degrees (2, 3) and (4, 1), sharing no edge.
    let mut rng = egregium_testkit::Rng(14);
    let mut net_of = |deg: [usize; 2], dx: f64| {
        let n = (deg[0] + 1) * (deg[1] + 1);
        let control = (0..n)
            .map(|k| {
                let (i, j) = (k / (deg[1] + 1), k % (deg[1] + 1));
                [i as f64 + dx, j as f64, rng.range(-1.0, 1.0)]
            })
            .collect();
        BezierPatch::new(deg, control).unwrap()
    };
    let general = vec![net_of([2, 3], 0.0), net_of([4, 1], 10.0)];
    let bspline = NetworkOptions {
        basis: CubicBasis::BSpline,
        ..Default::default()
    };
    for (net, steps) in [
        (teapot(), 9),
        (PatchNetwork::new(patches, bspline).unwrap(), 5),
        (
            PatchNetwork::new(general, NetworkOptions::default()).unwrap(),
            7,
        ),
    ] {
        let m = net.tessellate(steps).unwrap();
        let normals = m.normals();
        let scalar = |name: &str| m.scalar(name).unwrap();
        let (k1, k2, h, k) = (
            scalar("k1"),
            scalar("k2"),
            scalar("mean"),
            scalar("gaussian"),
        );
        let mut interior = 0;
        for (v, &(patch, [u, w])) in m.origin().iter().enumerate() {
            let g = net.geometry(patch as usize, u, w);
            let same = |a: f64, b: f64| a.to_bits() == b.to_bits();
            assert_eq!(normals[v], g.normal, "vertex {v}");
            assert!(
                same(k1[v], g.k1)
                    && same(k2[v], g.k2)
                    && same(h[v], g.mean)
                    && same(k[v], g.gaussian),
                "vertex {v}: {} {} {} {} against {g:?}",
                k1[v],
                k2[v],
                h[v],
                k[v]
            );
            if u > 0.0 && u < 1.0 && w > 0.0 && w < 1.0 {
                assert_eq!(m.soup.positions[v], g.point, "vertex {v}");
                interior += 1;
            }
        }
        assert!(interior >= (steps - 1) * (steps - 1), "{interior}");
        // Fewer attributes: the same mesh.
        for (attrs, with_normals) in [
            (VertexAttributes::Normals, true),
            (VertexAttributes::None, false),
        ] {
            let n = net.tessellate_with(steps, attrs).unwrap();
            assert_eq!(n.soup.positions, m.soup.positions, "{attrs:?}");
            assert_eq!(
                (&n.soup.indices, &n.soup.offsets),
                (&m.soup.indices, &m.soup.offsets)
            );
            assert_eq!((n.origin(), n.face_patch()), (m.origin(), m.face_patch()));
            assert!(n.soup.attributes.extra_vertex.is_empty());
            let want = with_normals.then(|| normals.to_vec());
            assert_eq!(n.soup.attributes.vertex_normals, want, "{attrs:?}");
        }
    }
}

/// The teapot's patches face inwards (negative signed volume, negative mean curvature on the
/// convex body); the flipped network is the same surface facing outwards, with the same
/// edge structure and continuity and the opposite mean curvature at the same points.
#[test]
fn flipping_turns_the_teapot_outward() {
    let net = teapot();
    let flipped = net.flipped();
    let (a, b) = (net.tessellate(8).unwrap(), flipped.tessellate(8).unwrap());
    // Signed volume about the origin: the same triangles, wound the other way (the mesh is
    // open, so a diagnosis's volume, taken about another point, would differ).
    let volume = |m: &egregium_parametric::NetworkMesh| -> f64 {
        m.soup
            .polygons()
            .map(|t| {
                let [p, q, r] = [0, 1, 2].map(|k| m.soup.positions[t[k] as usize]);
                let cross = [
                    q[1] * r[2] - q[2] * r[1],
                    q[2] * r[0] - q[0] * r[2],
                    q[0] * r[1] - q[1] * r[0],
                ];
                (p[0] * cross[0] + p[1] * cross[1] + p[2] * cross[2]) / 6.0
            })
            .sum()
    };
    let (va, vb) = (volume(&a), volume(&b));
    assert!(
        va < -20.0 && (va + vb).abs() < 1e-12 * va.abs(),
        "{va} {vb}"
    );
    let (ca, cb) = (net.continuity(), flipped.continuity());
    assert_eq!(
        (ca.shared.len(), ca.open.len(), ca.collapsed.len()),
        (cb.shared.len(), cb.open.len(), cb.collapsed.len())
    );
    assert_eq!(ca.c0_max_gap, cb.c0_max_gap);
    // A point of the body (patch 4) at (u, v) is the flipped patch's (v, u).
    let (g, h) = (net.geometry(4, 0.3, 0.6), flipped.geometry(4, 0.6, 0.3));
    // Summed in the other order: equal to rounding.
    assert!(
        (0..3).all(|k| (g.point[k] - h.point[k]).abs() < 1e-14),
        "{g:?} {h:?}"
    );
    assert!(g.mean < 0.0 && (g.mean + h.mean).abs() < 1e-12 * g.mean.abs());
    assert!((g.gaussian - h.gaussian).abs() < 1e-12 * g.gaussian.abs());
}

/// Piles of coincident patches (a small file repeating one patch, or patches collapsed to a
/// point) weld and report in time linear in their size: before, every pair of coincident
/// boundary points was listed (an 84 kB file of 3000 point patches took > 13 GB and did not
/// finish in 30 s; 2000 copies of one patch 2 GB and 5 s). Identical boundary points are
/// merged before the near-pair search; an edge midpoint with more than 64 others within
/// the tolerance is ambiguous without being compared further.
#[test]
fn piles_of_coincident_patches_are_linear() {
    let mut text = String::from("3000\n");
    for _ in 0..3000 {
        text.push_str("1 1\n0 0 0\n0 0 0\n0 0 0\n0 0 0\n");
    }
    let net = PatchNetwork::new(read_bpt(&text).unwrap(), NetworkOptions::default()).unwrap();
    let start = std::time::Instant::now();
    let mesh = net.tessellate(16).unwrap();
    // The boundaries merge into one point; the interiors stay each patch's own.
    assert_eq!(mesh.soup.n_vertices(), 1 + 3000 * 15 * 15);
    let c = net.continuity();
    assert_eq!((c.collapsed.len(), c.shared.len()), (12_000, 0));

    let one = teapot().patches()[0].clone();
    let copies = vec![one; 2000];
    let net = PatchNetwork::new(copies, NetworkOptions::default()).unwrap();
    let mesh = net.tessellate(16).unwrap();
    // One patch's grid: the copies' boundary points merge, their interiors are their own.
    assert_eq!(mesh.soup.n_vertices(), 17 * 17 + 1999 * 15 * 15);
    let c = net.continuity();
    // Every edge matches 1999 others: all ambiguous, none paired, so all open.
    assert_eq!(
        (c.ambiguous.len(), c.open.len(), c.shared.len()),
        (8000, 8000, 0)
    );
    // Both cases take well under a second in release builds; 10 s leaves room for a debug
    // build on a loaded machine while still failing the quadratic version by far.
    let t = start.elapsed().as_secs_f64();
    assert!(t < 10.0, "{t} s");
}

/// `report::patch_samples`: n² rows per patch in order, u outer and v inner, ending at 1
/// exactly, each the network's exact geometry; n < 2 and oversized grids are errors.
#[test]
fn patch_samples_walk_each_patch_grid() {
    use egregium_parametric::report::patch_samples;
    let net = teapot();
    let rows: Vec<[f64; 11]> = patch_samples(&net, 3).unwrap().collect();
    assert_eq!(rows.len(), 32 * 9);
    let corner = net.geometry(0, 0.0, 0.0).point;
    assert_eq!(
        rows[0][..6],
        [0.0, 0.0, 0.0, corner[0], corner[1], corner[2]]
    );
    let r = rows[9 * 7 + 5]; // patch 7, i = 1, j = 2
    assert_eq!(r[..3], [7.0, 0.5, 1.0]);
    let g = net.geometry(7, 0.5, 1.0);
    assert_eq!(
        r[3..],
        [
            g.point[0],
            g.point[1],
            g.point[2],
            g.normal[0],
            g.normal[1],
            g.normal[2],
            g.mean,
            g.gaussian
        ]
    );
    for n in [0, 1, 1 << 12] {
        assert!(patch_samples(&net, n).is_err(), "{n}");
    }
}
