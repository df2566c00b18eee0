//! Constructive solid geometry on fields: union `min`, intersection `max`, difference
//! `max(a, −b)`, exact or smoothed with the polynomial smooth minimum of radius `k`
//! (Quilez): `h = clamp(½ + ½(b − a)/k, 0, 1)`, `smin = b(1 − h) + a h − k h (1 − h)`, whose
//! gradient is exactly `h ∇a + (1 − h) ∇b`. Exact operations take the gradient of the active
//! child (ties to the first).

use crate::error::{Error, Result, finite};
use crate::{Bounds, Implicit};

/// A CSG operation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CsgOp {
    /// Inside any child.
    Union,
    /// Inside every child.
    Intersection,
    /// Inside the first child and outside all the others.
    Difference,
}

/// A CSG combination of children, folded left to right.
pub struct Csg {
    op: CsgOp,
    children: Vec<Box<dyn Implicit + Send + Sync>>,
    smooth: f64,
}

impl std::fmt::Debug for Csg {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Csg")
            .field("op", &self.op)
            .field("children", &self.children.len())
            .field("smooth", &self.smooth)
            .finish()
    }
}

/// The polynomial smooth minimum of `(a, ga)` and `(b, gb)` with radius `k > 0`.
fn smin(a: f64, ga: [f64; 3], b: f64, gb: [f64; 3], k: f64) -> (f64, [f64; 3]) {
    let h = (0.5 + 0.5 * (b - a) / k).clamp(0.0, 1.0);
    let v = b * (1.0 - h) + a * h - k * h * (1.0 - h);
    let g = [
        h * ga[0] + (1.0 - h) * gb[0],
        h * ga[1] + (1.0 - h) * gb[1],
        h * ga[2] + (1.0 - h) * gb[2],
    ];
    (v, g)
}

impl Csg {
    /// `op` over `children` with smoothing radius `smooth` (0: exact `min`/`max`).
    ///
    /// # Errors
    /// [`Error::Empty`] without children; [`Error::InvalidParameter`] for a negative or
    /// non-finite radius.
    pub fn new(
        op: CsgOp,
        children: Vec<Box<dyn Implicit + Send + Sync>>,
        smooth: f64,
    ) -> Result<Self> {
        if children.is_empty() {
            return Err(Error::Empty {
                what: "csg",
                items: "children",
            });
        }
        if finite("csg", "smooth", smooth)? < 0.0 {
            return Err(Error::InvalidParameter {
                what: "csg",
                name: "smooth",
                value: smooth,
                reason: "must be ≥ 0",
            });
        }
        Ok(Self {
            op,
            children,
            smooth,
        })
    }

    /// Value and gradient together.
    pub fn eval(&self, p: [f64; 3]) -> (f64, [f64; 3]) {
        let mut it = self.children.iter();
        let first = it.next().expect("at least one child");
        let (mut v, mut g) = (first.value(p), first.gradient(p));
        for c in it {
            let (mut b, mut gb) = (c.value(p), c.gradient(p));
            // max(a, b) = −min(−a, −b); difference = max(a, −b)
            let negate_in = matches!(self.op, CsgOp::Intersection | CsgOp::Difference);
            if self.op == CsgOp::Difference {
                b = -b;
                gb = [-gb[0], -gb[1], -gb[2]];
            }
            let (a, ga) = if negate_in {
                (-v, [-g[0], -g[1], -g[2]])
            } else {
                (v, g)
            };
            let (bb, gbb) = if negate_in {
                (-b, [-gb[0], -gb[1], -gb[2]])
            } else {
                (b, gb)
            };
            let (m, gm) = if self.smooth > 0.0 {
                smin(a, ga, bb, gbb, self.smooth)
            } else if bb < a {
                (bb, gbb)
            } else {
                (a, ga)
            };
            (v, g) = if negate_in {
                (-m, [-gm[0], -gm[1], -gm[2]])
            } else {
                (m, gm)
            };
        }
        (v, g)
    }
}

impl Implicit for Csg {
    fn value(&self, p: [f64; 3]) -> f64 {
        let mut it = self.children.iter();
        let mut v = it.next().expect("at least one child").value(p);
        for c in it {
            let b = c.value(p);
            v = match (self.op, self.smooth > 0.0) {
                (CsgOp::Union, false) => v.min(b),
                (CsgOp::Intersection, false) => v.max(b),
                (CsgOp::Difference, false) => v.max(-b),
                (CsgOp::Union, true) => smin(v, [0.0; 3], b, [0.0; 3], self.smooth).0,
                (CsgOp::Intersection, true) => -smin(-v, [0.0; 3], -b, [0.0; 3], self.smooth).0,
                (CsgOp::Difference, true) => -smin(-v, [0.0; 3], b, [0.0; 3], self.smooth).0,
            };
        }
        v
    }
    fn gradient(&self, p: [f64; 3]) -> [f64; 3] {
        self.eval(p).1
    }
    fn lipschitz(&self) -> Option<f64> {
        // min, max and the smooth minimum's convex combination of gradients keep the largest
        let mut l = 0.0f64;
        for c in &self.children {
            l = l.max(c.lipschitz()?);
        }
        Some(l)
    }
    fn bounds(&self) -> Option<Bounds> {
        match self.op {
            CsgOp::Difference => self.children[0].bounds(),
            CsgOp::Union => {
                let mut b = [[f64::INFINITY; 3], [f64::NEG_INFINITY; 3]];
                for c in &self.children {
                    let cb = c.bounds()?;
                    for i in 0..3 {
                        b[0][i] = b[0][i].min(cb[0][i]);
                        b[1][i] = b[1][i].max(cb[1][i]);
                    }
                }
                // the smooth union bulges by at most k/4 in value, i.e. k/4 · (1/|∇|) in space
                // for unit-gradient children
                let pad = self.smooth * 0.25;
                for i in 0..3 {
                    b[0][i] -= pad;
                    b[1][i] += pad;
                }
                Some(b)
            }
            CsgOp::Intersection => {
                let mut b = [[f64::NEG_INFINITY; 3], [f64::INFINITY; 3]];
                let mut any = false;
                for c in &self.children {
                    if let Some(cb) = c.bounds() {
                        any = true;
                        for i in 0..3 {
                            b[0][i] = b[0][i].max(cb[0][i]);
                            b[1][i] = b[1][i].min(cb[1][i]);
                        }
                    }
                }
                any.then_some(b)
            }
        }
    }
}
