//! Metaballs, blobby molecules and soft objects (Smith §4.1): the field strength
//! `F(p) = Σ sᵢ k(dᵢ(p) / Rᵢ)` of primitives (points, segments, planar polygons; `dᵢ` the
//! distance to the closest point of the primitive), surfaced at `F = T`. The implicit value
//! is `T − F`, so that it is positive outside. Compact kernels (Wyvill, Nishimura) vanish
//! beyond `Rᵢ`; their primitives' supports sit in an [`egregium_spatial::Bvh`], so each
//! evaluation visits only the primitives whose support holds the point.

use egregium_spatial::{Aabb, Bvh};

use crate::error::{Error, Result, finite, positive};
use crate::vec::{add, cross, dot, norm, scale, sub};
use crate::{Bounds, Implicit};

/// The field function `k(u)` of the normalized distance `u = d / R`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kernel {
    /// `1/u²` (the seed's inverse square; unbounded support, `1/max(u², 1e-300)` at the
    /// primitive itself).
    InverseSquare,
    /// Blinn's blobby exponential `exp(−u²)` (unbounded support).
    Blinn,
    /// Wyvill's soft objects `1 − 4/9 u⁶ + 17/9 u⁴ − 22/9 u²` for `u < 1`, else 0.
    Wyvill,
    /// Nishimura's metaballs `1 − 3u²` for `u ≤ 1/3`, `3/2 (1 − u)²` for `u ≤ 1`, else 0.
    Nishimura,
}

impl Kernel {
    /// Whether `k(u) = 0` for `u ≥ 1`.
    pub fn is_compact(self) -> bool {
        matches!(self, Kernel::Wyvill | Kernel::Nishimura)
    }
    /// `(k(u), k'(u))`.
    pub fn eval(self, u: f64) -> (f64, f64) {
        match self {
            Kernel::InverseSquare => {
                let u2 = (u * u).max(1e-300);
                (1.0 / u2, -2.0 / (u2 * u.max(1e-150)))
            }
            Kernel::Blinn => {
                let e = (-u * u).exp();
                (e, -2.0 * u * e)
            }
            Kernel::Wyvill => {
                if u >= 1.0 {
                    return (0.0, 0.0);
                }
                let u2 = u * u;
                (
                    1.0 + u2 * (-22.0 / 9.0 + u2 * (17.0 / 9.0 - 4.0 / 9.0 * u2)),
                    u * (-44.0 / 9.0 + u2 * (68.0 / 9.0 - 24.0 / 9.0 * u2)),
                )
            }
            Kernel::Nishimura => {
                if u >= 1.0 {
                    (0.0, 0.0)
                } else if u <= 1.0 / 3.0 {
                    (1.0 - 3.0 * u * u, -6.0 * u)
                } else {
                    (1.5 * (1.0 - u) * (1.0 - u), -3.0 * (1.0 - u))
                }
            }
        }
    }
}

/// The structure a primitive's distance is measured to.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// A control point.
    Point([f64; 3]),
    /// A line segment.
    Segment([f64; 3], [f64; 3]),
    /// A planar polygon (its corners in order; the plane is Newell's best fit).
    Polygon(Vec<[f64; 3]>),
}

/// One primitive: a shape, its strength `s` and radius `R`.
#[derive(Clone, Debug, PartialEq)]
pub struct MetaPrimitive {
    /// What the distance is measured to.
    pub shape: Shape,
    /// The strength `s` (a factor on the kernel; negative subtracts).
    pub strength: f64,
    /// The radius `R` that normalizes the distance (the support of compact kernels).
    pub radius: f64,
}

/// A primitive ready to measure distances.
#[derive(Clone, Debug)]
struct Prepared {
    kind: Shape,
    /// For polygons: unit normal and an in-plane basis.
    frame: Option<([f64; 3], [f64; 3], [f64; 3])>,
    strength: f64,
    inv_radius: f64,
}

impl Prepared {
    /// The closest point of the primitive to `p`.
    fn closest(&self, p: [f64; 3]) -> [f64; 3] {
        match &self.kind {
            Shape::Point(c) => *c,
            Shape::Segment(a, b) => closest_on_segment(p, *a, *b),
            Shape::Polygon(corners) => {
                let (n, e1, e2) = self.frame.expect("polygons have a frame");
                let o = corners[0];
                let rel = sub(p, o);
                let proj = sub(p, scale(n, dot(rel, n)));
                let (px, py) = (dot(sub(proj, o), e1), dot(sub(proj, o), e2));
                // crossing test in the plane
                let mut inside = false;
                let k = corners.len();
                for i in 0..k {
                    let a = sub(corners[i], o);
                    let b = sub(corners[(i + 1) % k], o);
                    let (ax, ay, bx, by) = (dot(a, e1), dot(a, e2), dot(b, e1), dot(b, e2));
                    if (ay > py) != (by > py) && px < ax + (py - ay) * (bx - ax) / (by - ay) {
                        inside = !inside;
                    }
                }
                if inside {
                    return proj;
                }
                let mut best = corners[0];
                let mut bd = f64::INFINITY;
                for i in 0..k {
                    let q = closest_on_segment(p, corners[i], corners[(i + 1) % k]);
                    let d = dot(sub(p, q), sub(p, q));
                    if d < bd {
                        bd = d;
                        best = q;
                    }
                }
                best
            }
        }
    }
    /// The box of the shape.
    fn aabb(&self) -> Aabb {
        match &self.kind {
            Shape::Point(c) => Aabb::point(*c),
            Shape::Segment(a, b) => Aabb::from_points(&[*a, *b]),
            Shape::Polygon(c) => Aabb::from_points(c),
        }
    }
}

fn closest_on_segment(p: [f64; 3], a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    let ab = sub(b, a);
    let l2 = dot(ab, ab);
    let t = if l2 > 0.0 {
        (dot(sub(p, a), ab) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    add(a, scale(ab, t))
}

/// A metaball field `T − Σ sᵢ k(dᵢ / Rᵢ)`.
#[derive(Clone, Debug)]
pub struct Metaballs {
    prims: Vec<Prepared>,
    kernel: Kernel,
    threshold: f64,
    /// The supports of compact kernels.
    bvh: Option<Bvh>,
    bounds: Option<Bounds>,
}

impl Metaballs {
    /// The field of `primitives` under `kernel`, surfaced at `threshold`.
    ///
    /// # Errors
    /// [`Error::Empty`] without primitives; [`Error::InvalidParameter`] for a threshold or a
    /// radius not above 0, a non-finite strength or coordinate, a segment of zero length,
    /// a polygon of fewer than 3 corners or of zero area.
    pub fn new(primitives: &[MetaPrimitive], kernel: Kernel, threshold: f64) -> Result<Self> {
        if primitives.is_empty() {
            return Err(Error::Empty {
                what: "metaballs",
                items: "primitives",
            });
        }
        positive("metaballs", "threshold", threshold)?;
        let mut prims = Vec::with_capacity(primitives.len());
        for p in primitives {
            finite("metaballs", "strength", p.strength)?;
            let radius = positive("metaballs", "radius", p.radius)?;
            let pts: Vec<[f64; 3]> = match &p.shape {
                Shape::Point(c) => vec![*c],
                Shape::Segment(a, b) => vec![*a, *b],
                Shape::Polygon(c) => c.clone(),
            };
            for c in pts.iter().flatten() {
                finite("metaballs", "coordinate", *c)?;
            }
            let mut frame = None;
            match &p.shape {
                Shape::Segment(a, b) => {
                    positive("metaballs", "segment length", norm(sub(*b, *a)))?;
                }
                Shape::Polygon(c) => {
                    if c.len() < 3 {
                        return Err(Error::InvalidParameter {
                            what: "metaballs",
                            name: "polygon corners",
                            value: c.len() as f64,
                            reason: "must be ≥ 3",
                        });
                    }
                    let mut n = [0.0; 3];
                    for i in 0..c.len() {
                        n = add(n, cross(c[i], c[(i + 1) % c.len()]));
                    }
                    let len = positive("metaballs", "polygon area", norm(n))?;
                    let n = scale(n, 1.0 / len);
                    let a = if n[0].abs() < 0.9 {
                        [1.0, 0.0, 0.0]
                    } else {
                        [0.0, 1.0, 0.0]
                    };
                    let e1 = cross(n, a);
                    let e1 = scale(e1, 1.0 / norm(e1));
                    frame = Some((n, e1, cross(n, e1)));
                }
                Shape::Point(_) => {}
            }
            prims.push(Prepared {
                kind: p.shape.clone(),
                frame,
                strength: p.strength,
                inv_radius: 1.0 / radius,
            });
        }
        let grown = |pr: &Prepared, by: f64| {
            let b = pr.aabb();
            Aabb::new(
                [b.min[0] - by, b.min[1] - by, b.min[2] - by],
                [b.max[0] + by, b.max[1] + by, b.max[2] + by],
            )
        };
        let total: f64 = prims.iter().map(|p| p.strength.max(0.0)).sum();
        let rmax = prims.iter().map(|p| 1.0 / p.inv_radius).fold(0.0, f64::max);
        // how far from every primitive F < T is certain (positive strengths only add)
        let reach = match kernel {
            Kernel::Wyvill | Kernel::Nishimura => Some(0.0),
            Kernel::InverseSquare => {
                let s: f64 = prims
                    .iter()
                    .map(|p| p.strength.max(0.0) / (p.inv_radius * p.inv_radius))
                    .sum();
                Some((s / threshold).sqrt())
            }
            Kernel::Blinn => (total > threshold).then(|| rmax * (total / threshold).ln().sqrt()),
        };
        let boxes: Vec<Aabb> = prims
            .iter()
            .map(|p| {
                grown(
                    p,
                    if kernel.is_compact() {
                        1.0 / p.inv_radius
                    } else {
                        reach.unwrap_or(0.0)
                    },
                )
            })
            .collect();
        let bounds = reach.map(|_| {
            let mut b = [[f64::INFINITY; 3], [f64::NEG_INFINITY; 3]];
            for x in &boxes {
                for i in 0..3 {
                    b[0][i] = b[0][i].min(x.min[i]);
                    b[1][i] = b[1][i].max(x.max[i]);
                }
            }
            b
        });
        let bvh = if kernel.is_compact() {
            Some(Bvh::new(&boxes)?)
        } else {
            None
        };
        Ok(Self {
            prims,
            kernel,
            threshold,
            bvh,
            bounds: if total > 0.0 { bounds } else { None },
        })
    }

    /// Adds primitive `i`'s strength (and its gradient when `grad` is given) at `p`.
    fn add(&self, i: usize, p: [f64; 3], sum: &mut f64, grad: Option<&mut [f64; 3]>) {
        let pr = &self.prims[i];
        let q = pr.closest(p);
        let d_vec = sub(p, q);
        let d = norm(d_vec);
        let (k, dk) = self.kernel.eval(d * pr.inv_radius);
        *sum += pr.strength * k;
        if let Some(g) = grad
            && d > 0.0
        {
            let c = pr.strength * dk * pr.inv_radius / d;
            *g = add(*g, scale(d_vec, c));
        }
    }

    /// The field strength `F(p)` and its gradient.
    pub fn strength(&self, p: [f64; 3]) -> (f64, [f64; 3]) {
        let (mut s, mut g) = (0.0, [0.0; 3]);
        match &self.bvh {
            Some(bvh) => bvh.for_each_overlapping(&Aabb::point(p), |i| {
                self.add(i as usize, p, &mut s, Some(&mut g))
            }),
            None => (0..self.prims.len()).for_each(|i| self.add(i, p, &mut s, Some(&mut g))),
        }
        (s, g)
    }
}

impl Implicit for Metaballs {
    fn value(&self, p: [f64; 3]) -> f64 {
        let mut s = 0.0;
        match &self.bvh {
            Some(bvh) => {
                bvh.for_each_overlapping(&Aabb::point(p), |i| self.add(i as usize, p, &mut s, None))
            }
            None => (0..self.prims.len()).for_each(|i| self.add(i, p, &mut s, None)),
        }
        self.threshold - s
    }
    fn gradient(&self, p: [f64; 3]) -> [f64; 3] {
        let g = self.strength(p).1;
        [-g[0], -g[1], -g[2]]
    }
    fn bounds(&self) -> Option<Bounds> {
        self.bounds
    }
}
