//! Closest points and ray hits on the shared meshes (`../shared/meshes`, skipped with a
//! message when absent) and on the repository's spot.obj, against brute force.

use egregium_spatial::{KdTree, Ray, TriangleBvh};

use crate::Rng;
use crate::bvh::{brute_closest, brute_hits};

fn check_mesh(path: &std::path::Path, n_queries: usize, seed: u64) {
    let loaded = egregium_io::read(path).unwrap();
    let p = &loaded.soup.positions;
    let (tris, _) = loaded.soup.fan_triangles();
    let bvh = TriangleBvh::new(p, &tris).unwrap();
    let bb = egregium_spatial::Aabb::from_points(p);
    let diag = egregium_core::vec3::norm(bb.extent());
    let mut rng = Rng(seed);
    let mut hits = 0;
    for i in 0..n_queries {
        // half near the surface (a vertex moved by 1 % of the diagonal), half anywhere
        let q: [f64; 3] = if i % 2 == 0 {
            let v = p[rng.below(p.len())];
            std::array::from_fn(|k| v[k] + 0.01 * diag * rng.normal())
        } else {
            std::array::from_fn(|k| rng.range(bb.min[k], bb.max[k]) + 0.2 * diag * rng.normal())
        };
        assert_eq!(
            bvh.closest_point(q),
            brute_closest(p, &tris, q),
            "{}: {q:?}",
            path.display()
        );
        // a corner of a random triangle (some files have unreferenced vertices)
        let target = p[tris[rng.below(tris.len())][rng.below(3)] as usize];
        let d: [f64; 3] = std::array::from_fn(|k| target[k] - q[k]);
        if let Ok(ray) = Ray::new(q, d) {
            let want = brute_hits(p, &tris, &ray);
            assert_eq!(bvh.all_hits(&ray), want, "{}: {ray:?}", path.display());
            assert_eq!(bvh.first_hit(&ray), want.first().copied());
            // Aimed at a used vertex: most rays hit at t ≤ 1. Not all: the rounded direction
            // passes an ulp beside the vertex, and a line grazing a convex vertex from
            // outside may then miss (the grid and sphere tests aim exactly).
            if want.first().is_some_and(|h| h.t <= 1.0 + 1e-9) {
                hits += 1;
            }
        }
    }
    assert!(hits > n_queries * 9 / 10, "{hits} of {n_queries}");
    // the vertices' k-d tree: every vertex is its own nearest (or a duplicate of lower index)
    let tree = KdTree::new(p).unwrap();
    for i in (0..p.len()).step_by(p.len().div_ceil(500)) {
        let n = tree.nearest(p[i]).unwrap();
        assert_eq!(n.distance_squared, 0.0);
        assert!(n.index as usize <= i);
    }
}

#[test]
fn spot_equals_brute_force() {
    check_mesh(&egregium_testkit::spot(), 300, 41);
}

#[test]
fn shared_meshes_equal_brute_force() {
    let Some(dir) = egregium_testkit::shared_meshes() else {
        return;
    };
    for (name, n) in [
        ("bunny_ascii.ply", 200),
        ("truck.obj", 200),
        ("suzanne.obj", 200),
        ("fertility.off", 200),
        ("adis16480_ascii.stl", 200),
    ] {
        check_mesh(&dir.join(name), n, 42);
    }
}
