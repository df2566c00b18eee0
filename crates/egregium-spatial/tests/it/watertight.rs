//! Rays aimed exactly at the shared edges and vertices of tessellated grids and spheres
//! always hit: the watertight test and the widened slab test leave no gap, inside a leaf
//! or between two nodes.

use egregium_spatial::{Ray, TriangleBvh};

use crate::Rng;

#[test]
fn rays_at_every_vertex_and_edge_of_a_grid_hit() {
    // A 64 × 64 grid of unit squares in z = 0, split along diagonals: the targets (integer
    // vertices, half-integer edge midpoints, the diagonals' midpoints) are representable, so
    // the rays pass exactly through them.
    let soup = egregium_testkit::grid(64, 64);
    let (tris, _) = soup.fan_triangles();
    let bvh = TriangleBvh::new(&soup.positions, &tris).unwrap();
    let mut rng = Rng(31);
    let mut n = 0;
    for j in 1..128 {
        for i in 1..128 {
            let target = [i as f64 * 0.5, j as f64 * 0.5, 0.0];
            for _ in 0..2 {
                let o = [
                    target[0] + rng.range(-3.0, 3.0),
                    target[1] + rng.range(-3.0, 3.0),
                    rng.range(0.5, 4.0) * if rng.uniform() < 0.5 { 1.0 } else { -1.0 },
                ];
                let d = [target[0] - o[0], target[1] - o[1], target[2] - o[2]];
                let ray = Ray::new(o, d).unwrap();
                let h = bvh.first_hit(&ray);
                assert!(h.is_some(), "{ray:?} slipped through at {target:?}");
                assert!((h.unwrap().t - 1.0).abs() < 1e-12);
                n += 1;
            }
            // straight down along z: the direction has two zero components
            let ray = Ray::new([target[0], target[1], 2.0], [0.0, 0.0, -1.0]).unwrap();
            assert_eq!(bvh.first_hit(&ray).map(|h| h.t), Some(2.0), "{target:?}");
        }
    }
    assert_eq!(n, 127 * 127 * 2);
}

#[test]
fn rays_at_every_vertex_and_edge_midpoint_of_a_sphere_hit() {
    // An icosphere: the targets are vertices and rounded edge midpoints (then within an ulp
    // of the surface); every ray from outside towards the inside must hit, and an even
    // number of crossings is not required (shared edges list both faces), only ≥ 1.
    let soup = egregium_testkit::icosphere(4, 1.0);
    let (tris, _) = soup.fan_triangles();
    let p = &soup.positions;
    let bvh = TriangleBvh::new(p, &tris).unwrap();
    let mut rng = Rng(32);
    let mut targets: Vec<[f64; 3]> = p.clone();
    for t in &tris {
        for k in 0..3 {
            let (a, b) = (p[t[k] as usize], p[t[(k + 1) % 3] as usize]);
            targets.push([0, 1, 2].map(|i| 0.5 * (a[i] + b[i])));
        }
    }
    for target in targets {
        for _ in 0..2 {
            // An origin outside on the target's side, the ray at most ~60° from the inward
            // normal: it crosses into the sphere at the target (a ray grazing the surface may
            // legitimately miss a target rounded an ulp outside).
            let (o, d) = loop {
                let o: [f64; 3] = std::array::from_fn(|i| 2.0 * target[i] + 0.5 * rng.normal());
                let d: [f64; 3] = std::array::from_fn(|i| target[i] - o[i]);
                let cos = -egregium_core::vec3::dot(d, target) / egregium_core::vec3::norm(d);
                if cos > 0.5 {
                    break (o, d);
                }
            };
            let ray = Ray::new(o, d).unwrap();
            let h = bvh.first_hit(&ray);
            assert!(h.is_some(), "{ray:?} slipped through at {target:?}");
            assert!(h.unwrap().t <= 1.0 + 1e-9);
        }
    }
}
