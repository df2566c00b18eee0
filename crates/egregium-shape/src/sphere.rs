//! The minimal enclosing sphere of a point set (Welzl 1991), deterministic.

use egregium_core::rng::SplitMix64;

use crate::linalg::{add, cross, dot, norm, scale, sub};

/// A sphere: centre and radius.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Sphere {
    /// Centre.
    pub center: [f64; 3],
    /// Radius (≥ 0).
    pub radius: f64,
}

/// Relative slack of the containment test: a point counts as inside when its distance from
/// the centre is at most `radius·(1 + SLACK)`. Without it rounding in the circumsphere
/// formulas (~1e-15 relative) makes the algorithm chase points that lie on the sphere.
const SLACK: f64 = 1e-12;

impl Sphere {
    fn contains(&self, p: [f64; 3]) -> bool {
        let d = sub(p, self.center);
        dot(d, d) <= self.radius * self.radius * (1.0 + 2.0 * SLACK)
    }

    fn point(a: [f64; 3]) -> Self {
        Self {
            center: a,
            radius: 0.0,
        }
    }

    fn diametral(a: [f64; 3], b: [f64; 3]) -> Self {
        Self {
            center: scale(add(a, b), 0.5),
            radius: 0.5 * norm(sub(a, b)),
        }
    }

    /// The smallest sphere through `a`, `b`, `c`: their circumcircle's. When they are
    /// collinear to rounding, the diametral sphere of the farthest pair (which contains the
    /// third point).
    fn through3(a: [f64; 3], b: [f64; 3], c: [f64; 3]) -> Self {
        let (u, v) = (sub(b, a), sub(c, a));
        let w = cross(u, v);
        let (uu, vv, ww) = (dot(u, u), dot(v, v), dot(w, w));
        // |u × v|² = |u|²|v|² sin²: collinear when sin² is at the rounding level
        if ww <= 1e-24 * uu * vv || ww == 0.0 {
            return farthest_pair([a, b, c]);
        }
        let off = scale(
            add(scale(cross(w, u), vv), scale(cross(v, w), uu)),
            0.5 / ww,
        );
        Self {
            center: add(a, off),
            radius: norm(off),
        }
    }

    /// The sphere through `a`, `b`, `c`, `d`. When they are coplanar to rounding, the
    /// smallest of the spheres through three or two of them that contains all four.
    fn through4(a: [f64; 3], b: [f64; 3], c: [f64; 3], d: [f64; 3]) -> Self {
        let (u, v, t) = (sub(b, a), sub(c, a), sub(d, a));
        let vt = cross(v, t);
        let det = dot(u, vt);
        let scale_ = norm(u) * norm(v) * norm(t);
        if det.abs() > 1e-12 * scale_ {
            let tu = cross(t, u);
            let uv = cross(u, v);
            let num = add(
                add(scale(vt, dot(u, u)), scale(tu, dot(v, v))),
                scale(uv, dot(t, t)),
            );
            let off = scale(num, 0.5 / det);
            return Self {
                center: add(a, off),
                radius: norm(off),
            };
        }
        let p = [a, b, c, d];
        let mut best: Option<Self> = None;
        let mut consider = |s: Self| {
            if p.iter().all(|&q| s.contains(q)) && best.is_none_or(|b| s.radius < b.radius) {
                best = Some(s);
            }
        };
        for i in 0..4 {
            for j in i + 1..4 {
                consider(Self::diametral(p[i], p[j]));
                for k in j + 1..4 {
                    consider(Self::through3(p[i], p[j], p[k]));
                }
            }
        }
        // some pair's or triple's sphere always contains four coplanar points (their
        // planar minimal circle is supported by two or three of them)
        best.unwrap_or_else(|| farthest_pair(p))
    }
}

fn farthest_pair<const N: usize>(p: [[f64; 3]; N]) -> Sphere {
    let mut best = Sphere::point(p[0]);
    for i in 0..N {
        for j in i + 1..N {
            let s = Sphere::diametral(p[i], p[j]);
            if s.radius > best.radius {
                best = s;
            }
        }
    }
    best
}

/// The smallest sphere containing every point, by Welzl's randomised incremental algorithm
/// in its iterative form (Welzl 1991; Gärtner 1999), `None` for an empty set.
///
/// Deterministic: the points are visited in a pseudo-random order drawn from a fixed seed,
/// which gives the expected linear running time without any dependence on a global
/// random state. The sphere itself is unique, so the result does not depend on the input
/// order beyond rounding (~1e-15 relative).
///
/// Degenerate sets are exact cases: identical points give radius 0, collinear points the
/// diametral sphere of the extreme pair, coplanar points the sphere of their minimal circle.
/// Every point lies within `radius·(1 + 1e-12)` of the centre (the containment slack that
/// keeps rounding from being chased).
///
/// Requires finite coordinates: a NaN or infinite point is never contained, so the result
/// is meaningless and the incremental loops degrade to their `O(n⁴)` worst case.
pub fn min_enclosing_sphere(points: &[[f64; 3]]) -> Option<Sphere> {
    let mut p: Vec<[f64; 3]> = points.to_vec();
    if p.is_empty() {
        return None;
    }
    // Fisher–Yates with splitmix64 from a fixed seed
    let mut rng = SplitMix64::new(0x2545_F491_4F6C_DD1D);
    for i in (1..p.len()).rev() {
        let j = (rng.next_u64() % (i as u64 + 1)) as usize;
        p.swap(i, j);
    }
    let mut s = Sphere::point(p[0]);
    for i in 1..p.len() {
        if s.contains(p[i]) {
            continue;
        }
        s = Sphere::point(p[i]);
        for j in 0..i {
            if s.contains(p[j]) {
                continue;
            }
            s = Sphere::diametral(p[i], p[j]);
            for k in 0..j {
                if s.contains(p[k]) {
                    continue;
                }
                s = Sphere::through3(p[i], p[j], p[k]);
                for l in 0..k {
                    if !s.contains(p[l]) {
                        s = Sphere::through4(p[i], p[j], p[k], p[l]);
                    }
                }
            }
        }
    }
    Some(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check_encloses(p: &[[f64; 3]], s: &Sphere) {
        for q in p {
            assert!(
                norm(sub(*q, s.center)) <= s.radius * (1.0 + 1e-12),
                "{q:?} outside {s:?}"
            );
        }
    }

    #[test]
    fn degenerate_sets_are_exact() {
        assert_eq!(min_enclosing_sphere(&[]), None);
        let s = min_enclosing_sphere(&[[1.0, 2.0, 3.0]; 5]).unwrap();
        assert_eq!(s, Sphere::point([1.0, 2.0, 3.0]));
        // collinear: half the extent, centred on the segment
        let p: Vec<[f64; 3]> = (0..50).map(|i| [i as f64, 2.0 * i as f64, 0.0]).collect();
        let s = min_enclosing_sphere(&p).unwrap();
        let half = 0.5 * norm([49.0, 98.0, 0.0]);
        assert!((s.radius - half).abs() <= 1e-15 * half, "{s:?}");
        assert!(norm(sub(s.center, [24.5, 49.0, 0.0])) <= 1e-14 * half);
        // coplanar grid 4 × 3: the rectangle's circumcircle
        let p: Vec<[f64; 3]> = (0..20)
            .map(|i| [(i % 5) as f64, (i / 5) as f64, 0.0])
            .collect();
        let s = min_enclosing_sphere(&p).unwrap();
        assert!((s.radius - 2.5).abs() <= 1e-15 * 2.5, "{s:?}");
        assert!(norm(sub(s.center, [2.0, 1.5, 0.0])) <= 1e-14);
        check_encloses(&p, &s);
    }

    #[test]
    fn cube_and_random_clouds() {
        // cube corners plus interior points: the circumsphere of the cube
        let mut p: Vec<[f64; 3]> = (0..8)
            .map(|i| [(i & 1) as f64, (i >> 1 & 1) as f64, (i >> 2) as f64])
            .collect();
        p.extend((0..100).map(|i| {
            let t = i as f64 / 100.0;
            [t, (3.0 * t) % 1.0, (7.0 * t) % 1.0]
        }));
        let s = min_enclosing_sphere(&p).unwrap();
        assert!((s.radius - 0.75f64.sqrt()).abs() <= 1e-15, "{s:?}");
        check_encloses(&p, &s);
        // random clouds: enclosing, and minimal (no smaller sphere about a nearby centre;
        // the support points lie on it)
        let mut rng = egregium_testkit::Rng(7);
        let mut rnd = || rng.uniform();
        for n in [2usize, 3, 4, 5, 10, 1000] {
            let p: Vec<[f64; 3]> = (0..n).map(|_| [rnd(), rnd(), rnd() * 0.3]).collect();
            let s = min_enclosing_sphere(&p).unwrap();
            check_encloses(&p, &s);
            if n <= 10 {
                // minimal: no sphere through 2, 3 or 4 of the points that encloses all is
                // smaller (the minimal sphere is one of them)
                let mut best = f64::INFINITY;
                let mut try_ = |c: Sphere| {
                    if p.iter().all(|q| c.contains(*q)) {
                        best = best.min(c.radius);
                    }
                };
                for i in 0..n {
                    for j in i + 1..n {
                        try_(Sphere::diametral(p[i], p[j]));
                        for k in j + 1..n {
                            try_(Sphere::through3(p[i], p[j], p[k]));
                            for l in k + 1..n {
                                try_(Sphere::through4(p[i], p[j], p[k], p[l]));
                            }
                        }
                    }
                }
                assert!(
                    (s.radius - best).abs() <= 1e-12 * best,
                    "{n}: {s:?} vs {best}"
                );
            }
            // the sphere is unique: the same set in reverse order gives the same sphere
            let mut r = p.clone();
            r.reverse();
            let t = min_enclosing_sphere(&r).unwrap();
            assert!((t.radius - s.radius).abs() <= 1e-14 && norm(sub(t.center, s.center)) <= 1e-13);
        }
    }
}
