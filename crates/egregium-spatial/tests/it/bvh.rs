//! The BVHs against brute force: closest points, first and all ray hits, box and ball
//! queries, on random soups with degenerate triangles, on procedural meshes, and on boxes
//! built to make the SAH degenerate.

use egregium_spatial::{
    Aabb, Bvh, ClosestPoint, Error, Hit, Ray, TriangleBvh, closest_point_on_segment,
    closest_point_on_triangle, distance_squared, ray_triangle,
};

use crate::{Rng, uniform};

/// The closest point by scanning every face: least squared distance, ties to the lower face.
pub fn brute_closest(p: &[[f64; 3]], tris: &[[u32; 3]], q: [f64; 3]) -> Option<ClosestPoint> {
    let mut best: Option<ClosestPoint> = None;
    for (f, t) in tris.iter().enumerate() {
        let [a, b, c] = t.map(|v| p[v as usize]);
        let r = closest_point_on_triangle(q, a, b, c);
        if best.is_none_or(|b| r.distance_squared < b.distance_squared) {
            best = Some(ClosestPoint {
                face: f as u32,
                point: r.point,
                barycentric: r.barycentric,
                distance_squared: r.distance_squared,
            });
        }
    }
    best
}

/// Every hit by scanning every face, sorted by (t, face).
pub fn brute_hits(p: &[[f64; 3]], tris: &[[u32; 3]], ray: &Ray) -> Vec<Hit> {
    let mut v: Vec<Hit> = tris
        .iter()
        .enumerate()
        .filter_map(|(f, t)| {
            let [a, b, c] = t.map(|v| p[v as usize]);
            ray_triangle(ray, a, b, c, 0.0, f64::INFINITY).map(|h| Hit {
                t: h.t,
                face: f as u32,
                barycentric: h.barycentric,
            })
        })
        .collect();
    v.sort_by(|a, b| a.t.total_cmp(&b.t).then(a.face.cmp(&b.face)));
    v
}

/// A random soup: triangles of mixed sizes, with zero-area ones (repeated corners,
/// collinear corners) and slivers mixed in.
pub fn random_soup(rng: &mut Rng, n: usize) -> (Vec<[f64; 3]>, Vec<[u32; 3]>) {
    let mut p = Vec::new();
    let mut t = Vec::new();
    for i in 0..n {
        let c = [
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0),
        ];
        let s = 10f64.powf(rng.range(-3.0, -0.5));
        let mut corner = || [0, 1, 2].map(|k| c[k] + s * rng.normal());
        let (a, b) = (corner(), corner());
        let cc = match i % 7 {
            0 => a,                                                 // repeated corner
            1 => [0, 1, 2].map(|k| 0.5 * (a[k] + b[k])),            // collinear
            2 => [0, 1, 2].map(|k| 0.5 * (a[k] + b[k]) + 1e-9 * s), // sliver
            _ => corner(),
        };
        let base = p.len() as u32;
        p.extend([a, b, cc]);
        t.push([base, base + 1, base + 2]);
    }
    // a triangle whose three indices are one vertex
    t.push([0, 0, 0]);
    (p, t)
}

fn random_ray(rng: &mut Rng) -> Ray {
    let o = [
        rng.range(-2.0, 2.0),
        rng.range(-2.0, 2.0),
        rng.range(-2.0, 2.0),
    ];
    let target = [
        rng.range(-1.0, 1.0),
        rng.range(-1.0, 1.0),
        rng.range(-1.0, 1.0),
    ];
    let mut d: [f64; 3] = std::array::from_fn(|k| target[k] - o[k]);
    if rng.uniform() < 0.2 {
        d[rng.below(3)] = 0.0; // axis-parallel components: infinite inverse directions
    }
    if d == [0.0; 3] {
        d = [0.0, 0.0, 1.0];
    }
    Ray::new(o, d).unwrap()
}

#[test]
fn closest_points_and_hits_equal_brute_force_on_soups_with_degenerate_triangles() {
    let mut rng = Rng(21);
    for &n in &[1usize, 2, 5, 50, 2000] {
        let (p, t) = random_soup(&mut rng, n);
        let bvh = TriangleBvh::new(&p, &t).unwrap();
        assert_eq!(bvh.len(), t.len());
        for _ in 0..300 {
            let q = [
                rng.range(-2.0, 2.0),
                rng.range(-2.0, 2.0),
                rng.range(-2.0, 2.0),
            ];
            let got = bvh.closest_point(q);
            assert_eq!(got, brute_closest(&p, &t, q), "n = {n}, q = {q:?}");
            let g = got.unwrap();
            assert!(g.distance_squared.is_finite());
            assert!(
                g.barycentric
                    .iter()
                    .all(|w| (-1e-12..=1.0 + 1e-12).contains(w))
            );
            // a band narrower than the distance finds nothing, a wider one the same point
            let d = g.distance();
            assert_eq!(bvh.closest_point_within(q, d * 1.000001), got);
            if d > 0.0 {
                assert_eq!(bvh.closest_point_within(q, d * 0.999999), None);
            }
            let ray = random_ray(&mut rng);
            let want = brute_hits(&p, &t, &ray);
            assert_eq!(bvh.all_hits(&ray), want, "n = {n}, {ray:?}");
            assert_eq!(bvh.first_hit(&ray), want.first().copied());
            // an interval that starts past the first hit
            if let Some(h) = want.first() {
                let later: Vec<Hit> = want.iter().copied().filter(|x| x.t >= h.t * 1.5).collect();
                assert_eq!(
                    bvh.first_hit_in(&ray, h.t * 1.5, f64::INFINITY),
                    later.first().copied()
                );
            }
        }
    }
}

#[test]
fn ball_and_box_queries_equal_brute_force() {
    let mut rng = Rng(22);
    let (p, t) = random_soup(&mut rng, 3000);
    let bvh = TriangleBvh::new(&p, &t).unwrap();
    let boxes: Vec<Aabb> = t
        .iter()
        .map(|tri| Aabb::from_points(&tri.map(|v| p[v as usize])))
        .collect();
    for _ in 0..200 {
        let c = [
            rng.range(-1.5, 1.5),
            rng.range(-1.5, 1.5),
            rng.range(-1.5, 1.5),
        ];
        let r = rng.range(0.0, 0.3);
        let want: Vec<u32> = (0..t.len() as u32)
            .filter(|&f| {
                let [a, b, cc] = t[f as usize].map(|v| p[v as usize]);
                closest_point_on_triangle(c, a, b, cc).distance_squared <= r * r
            })
            .collect();
        assert_eq!(bvh.faces_within(c, r), want);
        let q = Aabb::around(c, r);
        let want: Vec<u32> = (0..t.len() as u32)
            .filter(|&f| boxes[f as usize].overlaps(&q))
            .collect();
        assert_eq!(bvh.faces_overlapping(&q), want);
        let want: Vec<u32> = (0..t.len() as u32)
            .filter(|&f| boxes[f as usize].distance_squared(c) <= r * r)
            .collect();
        assert_eq!(bvh.bvh().within_distance(c, r), want);
    }
    assert!(bvh.faces_within([0.0; 3], -1.0).is_empty());
    assert!(bvh.faces_within([f64::NAN; 3], 1.0).is_empty());
}

#[test]
fn nearest_segment_through_the_generic_hierarchy() {
    // Metaball skeletons: segments, found by their own distance through their boxes.
    let mut rng = Rng(23);
    let segs: Vec<[[f64; 3]; 2]> = (0..5000)
        .map(|i| {
            let a = [
                rng.range(-1.0, 1.0),
                rng.range(-1.0, 1.0),
                rng.range(-1.0, 1.0),
            ];
            let b = if i % 10 == 0 {
                a // a point
            } else {
                [0, 1, 2].map(|k| a[k] + 0.05 * rng.normal())
            };
            [a, b]
        })
        .collect();
    let boxes: Vec<Aabb> = segs.iter().map(|s| Aabb::from_points(s)).collect();
    let bvh = Bvh::new(&boxes).unwrap();
    for _ in 0..300 {
        let q = [
            rng.range(-1.5, 1.5),
            rng.range(-1.5, 1.5),
            rng.range(-1.5, 1.5),
        ];
        let d = |i: u32| closest_point_on_segment(q, segs[i as usize][0], segs[i as usize][1]).1;
        let want = (0..segs.len() as u32)
            .map(|i| (i, d(i)))
            .reduce(|b, x| if x.1 < b.1 { x } else { b });
        assert_eq!(bvh.nearest_by(q, d), want);
    }
}

#[test]
fn degenerate_box_sets_keep_the_depth_bounded() {
    // Exponentially spaced centroids: a greedy SAH would peel one box per level.
    let expo: Vec<Aabb> = (0..3000)
        .map(|i| {
            Aabb::point([
                1.5f64.powi(i % 1500) * if i < 1500 { 1.0 } else { -1.0 },
                0.0,
                0.0,
            ])
        })
        .collect();
    let equal = vec![Aabb::new([0.0; 3], [1.0; 3]); 100_000];
    let line: Vec<Aabb> = (0..50_000)
        .map(|i| Aabb::point([i as f64, 0.0, 0.0]))
        .collect();
    for boxes in [expo, equal, line] {
        let bvh = Bvh::new(&boxes).unwrap();
        assert!(
            bvh.depth() <= egregium_spatial::bvh::MAX_DEPTH + 33,
            "depth {}",
            bvh.depth()
        );
        assert!(bvh.n_nodes() < 2 * boxes.len());
        let q = boxes[boxes.len() / 3].center();
        let want = (0..boxes.len() as u32)
            .map(|i| (i, boxes[i as usize].distance_squared(q)))
            .reduce(|b, x| if x.1 < b.1 { x } else { b });
        assert_eq!(
            bvh.nearest_by(q, |i| boxes[i as usize].distance_squared(q)),
            want
        );
        let ids = bvh.overlapping(&boxes[0]);
        assert!(ids.contains(&0));
    }
}

#[test]
fn bad_input_is_an_error_naming_the_element() {
    let p = [
        [0.0; 3],
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [f64::NAN, 0.0, 0.0],
    ];
    let e = TriangleBvh::new(&p, &[[0, 1, 2], [0, 1, 4]]).unwrap_err();
    assert_eq!(
        e,
        Error::IndexOutOfRange {
            triangle: 1,
            vertex: 4,
            n_vertices: 4
        }
    );
    assert!(e.to_string().contains("triangle 1"));
    let e = TriangleBvh::new(&p, &[[0, 1, 2], [3, 1, 2]]).unwrap_err();
    assert!(
        matches!(
            e,
            Error::NonFinite {
                what: "vertex",
                index: 3,
                ..
            }
        ),
        "{e}"
    );
    // an unused non-finite vertex is not looked at
    assert!(TriangleBvh::new(&p, &[[0, 1, 2]]).is_ok());
    let e = Bvh::new(&[Aabb::point([0.0; 3]), Aabb::EMPTY]).unwrap_err();
    assert!(
        matches!(
            e,
            Error::NonFinite {
                what: "box",
                index: 1,
                ..
            }
        ),
        "{e}"
    );
    let e = Bvh::new(&[Aabb::new([1.0; 3], [0.0; 3])]).unwrap_err();
    assert!(matches!(e, Error::EmptyBox { index: 0, .. }), "{e}");
    assert!(matches!(
        Ray::new([0.0; 3], [0.0; 3]),
        Err(Error::ZeroDirection { .. })
    ));
    assert!(matches!(
        Ray::new([0.0; 3], [1e-320, 0.0, 0.0]),
        Err(Error::ZeroDirection { .. })
    ));
    assert!(matches!(
        Ray::new([f64::NAN; 3], [1.0; 3]),
        Err(Error::NonFinite { what: "ray", .. })
    ));
    assert!(matches!(
        Ray::new([0.0; 3], [f64::INFINITY, 0.0, 0.0]),
        Err(Error::NonFinite { .. })
    ));
    // empty mesh, non-finite queries, reversed intervals: no answer, no panic
    let empty = TriangleBvh::new(&p, &[]).unwrap();
    assert!(empty.is_empty() && empty.closest_point([0.0; 3]).is_none());
    let ray = Ray::new([0.2, 0.2, 1.0], [0.0, 0.0, -1.0]).unwrap();
    assert!(empty.first_hit(&ray).is_none() && empty.all_hits(&ray).is_empty());
    let bvh = TriangleBvh::new(&p, &[[0, 1, 2]]).unwrap();
    assert!(bvh.closest_point([f64::NAN, 0.0, 0.0]).is_none());
    assert!(bvh.closest_point_within([0.0; 3], -1.0).is_none());
    assert!(bvh.first_hit_in(&ray, 2.0, 1.0).is_none());
    assert_eq!(bvh.first_hit(&ray).unwrap().t, 1.0);
    assert_eq!(bvh.distance_squared([0.0, 0.0, 3.0]), 9.0);
}

#[test]
fn random_point_clouds_of_tiny_triangles() {
    // Many triangles far smaller than their spacing: the pruning bound decides everything.
    let mut rng = Rng(24);
    let centres = uniform(&mut rng, 20_000, -100.0, 100.0);
    let mut p = Vec::new();
    let mut t = Vec::new();
    for c in &centres {
        let b = p.len() as u32;
        p.push(*c);
        p.push([c[0] + 1e-3, c[1], c[2]]);
        p.push([c[0], c[1] + 1e-3, c[2] + 1e-3]);
        t.push([b, b + 1, b + 2]);
    }
    let bvh = TriangleBvh::new(&p, &t).unwrap();
    for _ in 0..100 {
        let q = [
            rng.range(-120.0, 120.0),
            rng.range(-120.0, 120.0),
            rng.range(-120.0, 120.0),
        ];
        assert_eq!(bvh.closest_point(q), brute_closest(&p, &t, q));
    }
    assert!(distance_squared(p[0], p[1]) > 0.0);
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(300))]

    /// Small soups on a coarse lattice: shared vertices and edges, coplanar and degenerate
    /// triangles, queries on the lattice too, so distances tie all the time.
    #[test]
    fn any_lattice_soup_equals_brute_force(
        pts in proptest::collection::vec(proptest::array::uniform3(-2i8..=2), 3..40),
        tris in proptest::collection::vec(proptest::array::uniform3(0u32..40), 1..60),
        q in proptest::array::uniform3(-6i8..=6),
        d in proptest::array::uniform3(-3i8..=3),
    ) {
        let p: Vec<[f64; 3]> = pts.iter().map(|x| x.map(f64::from)).collect();
        let t: Vec<[u32; 3]> = tris.iter().map(|x| x.map(|v| v % p.len() as u32)).collect();
        let q = q.map(|c| f64::from(c) * 0.5);
        let bvh = TriangleBvh::new(&p, &t).unwrap();
        proptest::prop_assert_eq!(bvh.closest_point(q), brute_closest(&p, &t, q));
        if let Ok(ray) = Ray::new(q, d.map(f64::from)) {
            let want = brute_hits(&p, &t, &ray);
            proptest::prop_assert_eq!(bvh.first_hit(&ray), want.first().copied());
            proptest::prop_assert_eq!(bvh.all_hits(&ray), want);
        }
    }
}
