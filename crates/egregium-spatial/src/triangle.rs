//! Exact-as-floating-point primitives on one triangle: the closest point (Ericson's Voronoi
//! regions, with a fallback for degenerate triangles) and the watertight ray–triangle
//! intersection of Woop, Benthin & Wald (2013).

use egregium_core::vec3::{add, dot, scale, sub};

use crate::distance_squared;
use crate::ray::Ray;

/// The closest point of a triangle to a query.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrianglePoint {
    /// The closest point.
    pub point: [f64; 3],
    /// Its barycentric coordinates: the weights of the corners `a, b, c`, non-negative,
    /// summing to 1 up to rounding.
    pub barycentric: [f64; 3],
    /// The squared distance from the query to `point`.
    pub distance_squared: f64,
}

/// `n / d` clamped to `[0, 1]`, and 0 where `d` is not positive (a zero-length edge).
#[inline]
fn ratio(n: f64, d: f64) -> f64 {
    if d > 0.0 {
        (n / d).clamp(0.0, 1.0)
    } else {
        0.0
    }
}

/// The closest point of segment `ab` to `p`: `(point, t)` with `point = a + t (b − a)`.
#[inline]
fn on_segment(p: [f64; 3], a: [f64; 3], b: [f64; 3]) -> ([f64; 3], f64) {
    let ab = sub(b, a);
    let t = ratio(dot(sub(p, a), ab), dot(ab, ab));
    (add(a, scale(ab, t)), t)
}

/// The point of the closed segment `[a, b]` closest to `p` and its squared distance
/// (`b = a` is a point). For segment primitives (metaball skeletons, polylines).
pub fn closest_point_on_segment(p: [f64; 3], a: [f64; 3], b: [f64; 3]) -> ([f64; 3], f64) {
    let (q, _) = on_segment(p, a, b);
    (q, distance_squared(p, q))
}

/// The point of the closed triangle `abc` closest to `p`.
///
/// Ericson, *Real-Time Collision Detection* §5.1.5: the Voronoi regions of the vertices,
/// edges and face in turn, O(1). Degenerate triangles (zero area: collinear or repeated
/// corners) never divide by zero: a zero-length edge gives its first corner, and where the
/// face region's determinant is not positive or the region tests disagree through rounding
/// (a sliver), the closest of the three edges is returned. Inputs must be finite; the
/// result then is finite.
pub fn closest_point_on_triangle(
    p: [f64; 3],
    a: [f64; 3],
    b: [f64; 3],
    c: [f64; 3],
) -> TrianglePoint {
    let done = |point: [f64; 3], barycentric: [f64; 3]| TrianglePoint {
        point,
        barycentric,
        distance_squared: distance_squared(p, point),
    };
    let ab = sub(b, a);
    let ac = sub(c, a);
    let ap = sub(p, a);
    let d1 = dot(ab, ap);
    let d2 = dot(ac, ap);
    if d1 <= 0.0 && d2 <= 0.0 {
        return done(a, [1.0, 0.0, 0.0]);
    }
    let bp = sub(p, b);
    let d3 = dot(ab, bp);
    let d4 = dot(ac, bp);
    if d3 >= 0.0 && d4 <= d3 {
        return done(b, [0.0, 1.0, 0.0]);
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        let v = ratio(d1, d1 - d3);
        return done(add(a, scale(ab, v)), [1.0 - v, v, 0.0]);
    }
    let cp = sub(p, c);
    let d5 = dot(ab, cp);
    let d6 = dot(ac, cp);
    if d6 >= 0.0 && d5 <= d6 {
        return done(c, [0.0, 0.0, 1.0]);
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        let w = ratio(d2, d2 - d6);
        return done(add(a, scale(ac, w)), [1.0 - w, 0.0, w]);
    }
    let va = d3 * d6 - d5 * d4;
    let (e, f) = (d4 - d3, d5 - d6);
    if va <= 0.0 && e >= 0.0 && f >= 0.0 {
        let w = ratio(e, e + f);
        return done(add(b, scale(sub(c, b), w)), [0.0, 1.0 - w, w]);
    }
    let sum = va + vb + vc;
    if sum > 0.0 && sum.is_finite() && va >= 0.0 && vb >= 0.0 && vc >= 0.0 {
        let v = vb / sum;
        let w = vc / sum;
        return done(add(a, add(scale(ab, v), scale(ac, w))), [1.0 - v - w, v, w]);
    }
    // Degenerate or a sliver whose region tests disagree: the closest edge.
    let mut best = {
        let (q, t) = on_segment(p, a, b);
        done(q, [1.0 - t, t, 0.0])
    };
    for (q, bary) in [
        {
            let (q, t) = on_segment(p, b, c);
            (q, [0.0, 1.0 - t, t])
        },
        {
            let (q, t) = on_segment(p, c, a);
            (q, [t, 0.0, 1.0 - t])
        },
    ] {
        let d = distance_squared(p, q);
        if d < best.distance_squared {
            best = TrianglePoint {
                point: q,
                barycentric: bary,
                distance_squared: d,
            };
        }
    }
    best
}

/// A ray's hit on one triangle: the parameter and the barycentric coordinates (weights of
/// the corners `a, b, c`) of the hit point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TriangleHit {
    /// The ray parameter of the hit.
    pub t: f64,
    /// Weights of `a, b, c`, non-negative, summing to 1 up to rounding.
    pub barycentric: [f64; 3],
}

/// The intersection of `ray` with the closed triangle `abc` for `t_min ≤ t ≤ t_max`,
/// two-sided (either winding hits).
///
/// The watertight test of Woop, Benthin & Wald (2013), "Watertight Ray/Triangle
/// Intersection", JCGT 2(1): the corners are translated to the origin and sheared so that
/// the ray is the +z axis; the three edge functions `U, V, W` (2D cross products) then
/// depend on the edge's two endpoints only and change sign exactly when their order is
/// swapped, so a ray through an edge shared by two triangles sees the same value, negated,
/// in both. A zero edge function counts as inside, so such a ray hits both triangles (and
/// every triangle around a vertex it passes through); it never slips between them. A ray
/// in the triangle's plane (`U + V + W = 0`, degenerate triangles included) misses; where
/// `U + V + W` is within rounding of zero (below 1e-9 of the sum of its terms' magnitudes:
/// the ray nearly in the plane), a hit is kept only if its point lies in the triangle's box,
/// so that rounding noise never makes a hit beside the triangle. O(1),
/// NaN-free for finite inputs (overflow at |coordinates| near 1e308 gives a miss).
#[inline]
pub fn ray_triangle(
    ray: &Ray,
    a: [f64; 3],
    b: [f64; 3],
    c: [f64; 3],
    t_min: f64,
    t_max: f64,
) -> Option<TriangleHit> {
    let [kx, ky, kz] = ray.k;
    let [sx, sy, sz] = ray.shear;
    let o = ray.origin;
    let (pa, pb, pc) = (sub(a, o), sub(b, o), sub(c, o));
    let ax = pa[kx] - sx * pa[kz];
    let ay = pa[ky] - sy * pa[kz];
    let bx = pb[kx] - sx * pb[kz];
    let by = pb[ky] - sy * pb[kz];
    let cx = pc[kx] - sx * pc[kz];
    let cy = pc[ky] - sy * pc[kz];
    let u = cx * by - cy * bx;
    let v = ax * cy - ay * cx;
    let w = bx * ay - by * ax;
    if (u < 0.0 || v < 0.0 || w < 0.0) && (u > 0.0 || v > 0.0 || w > 0.0) {
        return None;
    }
    let det = u + v + w;
    if det == 0.0 || det.is_nan() {
        return None;
    }
    // `+ 0.0` turns a −0 into +0, so that equal hits compare equal under any order
    let t = (u * (sz * pa[kz]) + v * (sz * pb[kz]) + w * (sz * pc[kz])) / det + 0.0;
    if !(t >= t_min && t <= t_max) {
        return None;
    }
    // A determinant within rounding of zero: the ray lies (nearly) in the triangle's
    // plane, where the projection collapses the triangle to a segment through the ray and
    // U, V, W are noise. Keep the hit only if its point is in the triangle's box (up to
    // 1e-9 of the magnitudes): a ray in the plane that passes beside the triangle misses.
    let mag = (cx * by).abs()
        + (cy * bx).abs()
        + (ax * cy).abs()
        + (ay * cx).abs()
        + (bx * ay).abs()
        + (by * ax).abs();
    if det.abs() <= 1e-9 * mag {
        let p = ray.at(t);
        for i in 0..3 {
            let lo = a[i].min(b[i]).min(c[i]);
            let hi = a[i].max(b[i]).max(c[i]);
            let pad = 1e-9 * ((hi - lo) + p[i].abs() + o[i].abs());
            if p[i] < lo - pad || p[i] > hi + pad {
                return None;
            }
        }
    }
    Some(TriangleHit {
        t,
        barycentric: [u / det, v / det, w / det],
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn regions_of_a_right_triangle() {
        let (a, b, c) = ([0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]);
        let r = closest_point_on_triangle([0.25, 0.25, 2.0], a, b, c);
        assert_eq!(r.point, [0.25, 0.25, 0.0]);
        assert_eq!(r.distance_squared, 4.0);
        assert_eq!(r.barycentric, [0.5, 0.25, 0.25]);
        assert_eq!(
            closest_point_on_triangle([-1.0, -1.0, 0.0], a, b, c).point,
            a
        );
        assert_eq!(
            closest_point_on_triangle([2.0, -1.0, 0.0], a, b, c).point,
            b
        );
        assert_eq!(
            closest_point_on_triangle([-1.0, 3.0, 0.0], a, b, c).point,
            c
        );
        let e = closest_point_on_triangle([1.0, 1.0, 0.0], a, b, c);
        assert_eq!(e.point, [0.5, 0.5, 0.0]);
        assert_eq!(e.barycentric, [0.0, 0.5, 0.5]);
        // degenerate: all corners equal, collinear, two equal
        let p = [0.3, 0.7, 0.1];
        assert_eq!(closest_point_on_triangle(p, a, a, a).point, a);
        let line = closest_point_on_triangle(p, a, b, [2.0, 0.0, 0.0]);
        assert_eq!(line.point, [0.3, 0.0, 0.0]);
        assert!(line.distance_squared.is_finite());
        let two = closest_point_on_triangle([0.5, -1.0, 0.0], a, b, b);
        assert_eq!(two.point, [0.5, 0.0, 0.0]);
    }

    #[test]
    fn the_watertight_test_hits_edges_and_vertices_of_both_triangles() {
        let (a, b, c, d) = (
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
            [0.0, 1.0, 0.0],
        );
        // Through the shared diagonal a–c and the shared corner a, exactly (the points are
        // representable and the ray passes through them): both triangles are hit.
        for target in [[0.5, 0.5, 0.0], [0.0, 0.0, 0.0], [0.25, 0.25, 0.0]] {
            let o = [target[0] + 0.125, target[1] - 0.375, 1.0];
            let r = Ray::new(o, sub(target, o)).unwrap();
            let h1 = ray_triangle(&r, a, b, c, 0.0, f64::INFINITY);
            let h2 = ray_triangle(&r, a, c, d, 0.0, f64::INFINITY);
            assert!(h1.is_some() && h2.is_some(), "{target:?}: {h1:?} {h2:?}");
            assert!((h1.unwrap().t - 1.0).abs() < 1e-15);
        }
        // Aimed at a point of the diagonal that the ray's rounded line misses by an ulp:
        // one of the two is hit, never neither.
        for i in 1..200 {
            let s = i as f64 / 200.0 * 0.999;
            let o = [s + 0.1, s - 0.37, 1.0];
            let r = Ray::new(o, sub([s, s, 0.0], o)).unwrap();
            let h1 = ray_triangle(&r, a, b, c, 0.0, f64::INFINITY);
            let h2 = ray_triangle(&r, a, c, d, 0.0, f64::INFINITY);
            assert!(h1.is_some() || h2.is_some(), "{s}");
        }
        // a ray in the plane, a degenerate triangle, and a ray pointing away: misses
        let r = Ray::new([-1.0, 0.5, 0.0], [1.0, 0.0, 0.0]).unwrap();
        assert!(ray_triangle(&r, a, b, c, 0.0, f64::INFINITY).is_none());
        let r = Ray::new([0.5, 0.2, 1.0], [0.0, 0.0, -1.0]).unwrap();
        assert!(ray_triangle(&r, a, b, [2.0, 0.0, 0.0], 0.0, f64::INFINITY).is_none());
        let h = ray_triangle(&r, a, b, c, 0.0, f64::INFINITY).unwrap();
        assert_eq!(h.t, 1.0);
        let p: [f64; 3] = std::array::from_fn(|i| {
            h.barycentric[0] * a[i] + h.barycentric[1] * b[i] + h.barycentric[2] * c[i]
        });
        assert!(distance_squared(p, [0.5, 0.2, 0.0]) < 1e-30);
        let away = Ray::new([0.5, 0.2, 1.0], [0.0, 0.0, 1.0]).unwrap();
        assert!(ray_triangle(&away, a, b, c, 0.0, f64::INFINITY).is_none());
        // the back side hits too (two-sided)
        let below = Ray::new([0.5, 0.2, -1.0], [0.0, 0.0, 1.0]).unwrap();
        assert_eq!(
            ray_triangle(&below, a, b, c, 0.0, f64::INFINITY).unwrap().t,
            1.0
        );
    }
}
