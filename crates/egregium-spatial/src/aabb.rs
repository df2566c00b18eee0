//! Axis-aligned bounding boxes: union, growth, overlap, point distance and the ray slab test.

use crate::ray::Ray;

/// `2γ₃` with `γₙ = nε/(1 − nε)` (Pharr, Jakob & Humphreys, *PBRT* 3rd ed. §3.9.2;
/// Ize 2013): the relative amount by which the slab test widens a box's exit distance so
/// that rounding in `(bound − origin) · (1/direction)` never loses a point on the box's
/// surface.
pub(crate) const EXIT_SLACK: f64 =
    2.0 * (3.0 * f64::EPSILON * 0.5) / (1.0 - 3.0 * f64::EPSILON * 0.5);

/// `a` when it is below `b`, else `b` (so a NaN `a` gives `b`): one `minsd`, where
/// `f64::min`'s NaN rule costs several instructions in the build's and the rays' inner loops.
#[inline(always)]
fn min(a: f64, b: f64) -> f64 {
    if a < b { a } else { b }
}

/// `a` when it is above `b`, else `b` (so a NaN `a` gives `b`).
#[inline(always)]
fn max(a: f64, b: f64) -> f64 {
    if a > b { a } else { b }
}

/// A closed axis-aligned box `{x : min ≤ x ≤ max}` (componentwise). [`Aabb::EMPTY`] (min
/// `+∞`, max `−∞`) contains nothing and is the identity of [`Aabb::union`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb {
    /// The lower corner.
    pub min: [f64; 3],
    /// The upper corner.
    pub max: [f64; 3],
}

impl Default for Aabb {
    fn default() -> Self {
        Self::EMPTY
    }
}

impl Aabb {
    /// The empty box: `min = +∞`, `max = −∞` on every axis.
    pub const EMPTY: Aabb = Aabb {
        min: [f64::INFINITY; 3],
        max: [f64::NEG_INFINITY; 3],
    };

    /// The box `[min, max]` as given (no check: an inverted box is empty).
    pub fn new(min: [f64; 3], max: [f64; 3]) -> Self {
        Self { min, max }
    }

    /// The box of one point (zero volume).
    pub fn point(p: [f64; 3]) -> Self {
        Self { min: p, max: p }
    }

    /// The smallest box holding every point of `points` ([`Aabb::EMPTY`] for none). O(n).
    /// NaN coordinates are ignored (`f64::min`/`max` skip them).
    pub fn from_points(points: &[[f64; 3]]) -> Self {
        let mut b = Self::EMPTY;
        for &p in points {
            b.grow(p);
        }
        b
    }

    /// The cube of half-side `radius` around `center`: the box of a ball (a metaball's
    /// compact support, a radius query).
    pub fn around(center: [f64; 3], radius: f64) -> Self {
        Self {
            min: [center[0] - radius, center[1] - radius, center[2] - radius],
            max: [center[0] + radius, center[1] + radius, center[2] + radius],
        }
    }

    /// Enlarges the box to hold `p` (a NaN coordinate of `p` is skipped).
    #[inline]
    pub fn grow(&mut self, p: [f64; 3]) {
        for (i, &c) in p.iter().enumerate() {
            self.min[i] = min(c, self.min[i]);
            self.max[i] = max(c, self.max[i]);
        }
    }

    /// The smallest box holding both (the union of an empty box and `b` is `b`; a NaN
    /// bound of `b` is skipped).
    #[inline]
    pub fn union(&self, b: &Aabb) -> Aabb {
        Aabb {
            min: std::array::from_fn(|i| min(b.min[i], self.min[i])),
            max: std::array::from_fn(|i| max(b.max[i], self.max[i])),
        }
    }

    /// Whether the box holds no point (`min > max` on some axis, or a NaN bound).
    pub fn is_empty(&self) -> bool {
        !(0..3).all(|i| self.min[i] <= self.max[i])
    }

    /// `max − min` per axis (negative for an empty box).
    pub fn extent(&self) -> [f64; 3] {
        std::array::from_fn(|i| self.max[i] - self.min[i])
    }

    /// The centre `(min + max) / 2`.
    pub fn center(&self) -> [f64; 3] {
        std::array::from_fn(|i| 0.5 * (self.min[i] + self.max[i]))
    }

    /// Half the surface area, `xy + yz + zx` of the extents (what the SAH compares; 0 for a
    /// flat or empty box).
    pub fn half_area(&self) -> f64 {
        let [x, y, z] = self.extent();
        if x < 0.0 || y < 0.0 || z < 0.0 {
            return 0.0;
        }
        x * y + y * z + z * x
    }

    /// Whether `p` is in the closed box.
    pub fn contains(&self, p: [f64; 3]) -> bool {
        (0..3).all(|i| self.min[i] <= p[i] && p[i] <= self.max[i])
    }

    /// Whether the two closed boxes share a point (touching counts).
    #[inline]
    pub fn overlaps(&self, b: &Aabb) -> bool {
        (0..3).all(|i| self.min[i] <= b.max[i] && b.min[i] <= self.max[i])
    }

    /// The squared Euclidean distance from `p` to the closest point of the box, 0 inside.
    /// Summed in the order `(x² + y²) + z²`, as [`distance_squared`](crate::distance_squared)
    /// sums, so that it never exceeds the computed squared distance to any point of the box
    /// (rounding is monotone): the indices prune with it and stay exact. Infinite for an
    /// empty box.
    #[inline]
    pub fn distance_squared(&self, p: [f64; 3]) -> f64 {
        let d = |i: usize| {
            if p[i] < self.min[i] {
                self.min[i] - p[i]
            } else if p[i] > self.max[i] {
                p[i] - self.max[i]
            } else {
                0.0
            }
        };
        if self.is_empty() {
            return f64::INFINITY;
        }
        let (x, y, z) = (d(0), d(1), d(2));
        x * x + y * y + z * z
    }

    /// The parameter interval `[t0, t1] ⊆ [t_min, t_max]` over which `ray.at(t)` is in the
    /// box, or `None` when the ray misses it there (slab test, Kay & Kajiya 1986).
    ///
    /// Robust by construction: an axis along which the direction is zero (the [`Ray`] flushes
    /// subnormal components to zero) only asks whether the origin lies in that slab, so no
    /// `0 · ∞` and no NaN arises; the exit distance is widened by `2γ₃` of its magnitude so that a point
    /// on the box's surface (a triangle's edge lying on its node's face) is never lost to
    /// rounding. Touching counts as a hit (`t0 = t1`). O(1).
    #[inline]
    pub fn ray_interval(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<(f64, f64)> {
        let (mut t0, mut t1) = (t_min, t_max);
        for i in 0..3 {
            let o = ray.origin[i];
            if ray.parallel[i] {
                if o < self.min[i] || o > self.max[i] {
                    return None;
                }
                continue;
            }
            // the slab's entry and exit planes, by the sign of the direction
            let (enter, exit) = if ray.negative[i] {
                (self.max[i], self.min[i])
            } else {
                (self.min[i], self.max[i])
            };
            let inv = ray.inv_direction[i];
            let far = (exit - o) * inv;
            t0 = max((enter - o) * inv, t0);
            t1 = min(far + far.abs() * EXIT_SLACK, t1);
        }
        (t0 <= t1).then_some((t0, t1))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn union_distance_and_slabs() {
        let a = Aabb::new([0.0; 3], [1.0; 3]);
        let b = Aabb::point([2.0, 0.5, 0.5]);
        assert_eq!(Aabb::EMPTY.union(&a), a);
        assert_eq!(a.union(&b).max, [2.0, 1.0, 1.0]);
        assert!(Aabb::EMPTY.is_empty() && !a.is_empty());
        assert_eq!(a.distance_squared([0.5; 3]), 0.0);
        assert_eq!(a.distance_squared([3.0, 3.0, 0.5]), 8.0);
        assert_eq!(Aabb::EMPTY.distance_squared([0.0; 3]), f64::INFINITY);
        // an axis-parallel ray: inverse directions ±∞ on two axes, never NaN
        let r = Ray::new([-1.0, 0.5, 0.5], [1.0, 0.0, 0.0]).unwrap();
        let (t0, t1) = a.ray_interval(&r, 0.0, f64::INFINITY).unwrap();
        assert_eq!(t0, 1.0);
        assert!(t1 >= 2.0 && t1 - 2.0 < 1e-14); // widened by 2γ₃, never narrowed
        // the origin exactly on a slab boundary of a zero-direction axis: inside
        let r = Ray::new([-1.0, 1.0, 0.0], [1.0, 0.0, -0.0]).unwrap();
        assert!(a.ray_interval(&r, 0.0, f64::INFINITY).is_some());
        let r = Ray::new([-1.0, 1.0 + 1e-15, 0.0], [1.0, 0.0, 0.0]).unwrap();
        assert!(a.ray_interval(&r, 0.0, f64::INFINITY).is_none());
        // behind the origin, and outside [t_min, t_max]
        let r = Ray::new([2.0, 0.5, 0.5], [1.0, 0.0, 0.0]).unwrap();
        assert!(a.ray_interval(&r, 0.0, f64::INFINITY).is_none());
        let r = Ray::new([-1.0, 0.5, 0.5], [1.0, 0.0, 0.0]).unwrap();
        assert!(a.ray_interval(&r, 0.0, 0.5).is_none());
        // a flat box (a triangle in z = 0) is hit by a ray along z
        let flat = Aabb::new([0.0, 0.0, 0.0], [1.0, 1.0, 0.0]);
        let r = Ray::new([1.0, 1.0, 5.0], [0.0, 0.0, -1.0]).unwrap();
        assert!(flat.ray_interval(&r, 0.0, f64::INFINITY).is_some());
        assert!(flat.overlaps(&Aabb::point([1.0, 1.0, 0.0])));
        assert_eq!(flat.half_area(), 1.0);
    }
}
