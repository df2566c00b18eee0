//! Rays, with what the slab test and the watertight triangle test precompute once per ray.

use crate::error::{Error, Result};

/// A ray `origin + t · direction`, `t ≥ 0` by convention of the queries that take one.
/// `t` is measured in units of `direction` (it is not normalised), so a hit's `t` is the
/// distance only for a unit direction.
///
/// Built by [`Ray::new`], which precomputes the inverse direction for the slab test and the
/// shear of the watertight ray–triangle test (Woop, Benthin & Wald 2013): the axis `kz` of
/// the direction's largest magnitude, the two others `kx`, `ky` (swapped when `d[kz] < 0`
/// to keep the winding), and `S = (d[kx]/d[kz], d[ky]/d[kz], 1/d[kz])`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ray {
    /// Where the ray starts (`t = 0`).
    pub origin: [f64; 3],
    /// Its direction, subnormal components flushed to zero.
    pub direction: [f64; 3],
    /// `1 / direction`, `±∞` on the axes where the direction is zero.
    pub inv_direction: [f64; 3],
    /// Per axis: the direction is zero there (the slab test asks only whether the origin
    /// is in the slab).
    pub(crate) parallel: [bool; 3],
    /// Per axis: the direction is negative there (the slab is entered at its max).
    pub(crate) negative: [bool; 3],
    /// The watertight test's axes `[kx, ky, kz]`.
    pub(crate) k: [usize; 3],
    /// The watertight test's shear `[Sx, Sy, Sz]`.
    pub(crate) shear: [f64; 3],
}

impl Ray {
    /// The ray from `origin` along `direction`.
    ///
    /// Direction components of magnitude below `f64::MIN_POSITIVE` (subnormals) are flushed
    /// to zero, so that every inverse component is finite or `±∞` and both tests see the
    /// same direction.
    ///
    /// # Errors
    /// [`Error::NonFinite`] (`what = "ray"`, index 0) when the origin or the direction has a
    /// NaN or infinite component (the origin's coordinates are reported first);
    /// [`Error::ZeroDirection`] when every component of the direction is zero after the flush.
    pub fn new(origin: [f64; 3], direction: [f64; 3]) -> Result<Self> {
        for v in [origin, direction] {
            if !v.iter().all(|c| c.is_finite()) {
                return Err(Error::NonFinite {
                    what: "ray",
                    index: 0,
                    value: v,
                });
            }
        }
        let d = direction.map(|c| if c.abs() < f64::MIN_POSITIVE { 0.0 } else { c });
        if d == [0.0; 3] {
            return Err(Error::ZeroDirection { direction });
        }
        let kz = (0..3)
            .max_by(|&i, &j| d[i].abs().total_cmp(&d[j].abs()).then(j.cmp(&i)))
            .unwrap_or(2);
        let mut kx = (kz + 1) % 3;
        let mut ky = (kx + 1) % 3;
        if d[kz] < 0.0 {
            std::mem::swap(&mut kx, &mut ky);
        }
        Ok(Self {
            origin,
            direction: d,
            inv_direction: d.map(|c| 1.0 / c),
            parallel: d.map(|c| c == 0.0),
            negative: d.map(|c| c < 0.0),
            k: [kx, ky, kz],
            shear: [d[kx] / d[kz], d[ky] / d[kz], 1.0 / d[kz]],
        })
    }

    /// The point `origin + t · direction`.
    pub fn at(&self, t: f64) -> [f64; 3] {
        std::array::from_fn(|i| self.origin[i] + t * self.direction[i])
    }
}
