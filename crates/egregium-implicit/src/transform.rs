//! Affine maps of fields: `g(x) = f(A⁻¹ x)` moves the surface of `f` by `A`.

use crate::error::{Error, Result, finite};
use crate::vec::{add, mat_mul, mat_t_vec, mat_vec, sub, transpose};
use crate::{Bounds, Implicit};

/// An invertible affine map `x ↦ M x + t`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Affine {
    m: [[f64; 3]; 3],
    t: [f64; 3],
    inv: [[f64; 3]; 3],
}

impl Affine {
    /// The map `x ↦ m x + t` (`m` by rows).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a non-finite entry, [`Error::SingularTransform`] when
    /// `|det m|` is not above `1e-300` or the inverse is not finite.
    pub fn new(m: [[f64; 3]; 3], t: [f64; 3]) -> Result<Self> {
        for v in m.iter().flatten().chain(t.iter()) {
            finite("transform", "entry", *v)?;
        }
        let det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
        if det.abs() <= 1e-300 || !det.is_finite() {
            return Err(Error::SingularTransform { det });
        }
        let mut inv = [[0.0; 3]; 3];
        for (i, row) in inv.iter_mut().enumerate() {
            for (j, v) in row.iter_mut().enumerate() {
                // cofactor of m[j][i]
                let (r0, r1) = ((j + 1) % 3, (j + 2) % 3);
                let (c0, c1) = ((i + 1) % 3, (i + 2) % 3);
                *v = (m[r0][c0] * m[r1][c1] - m[r0][c1] * m[r1][c0]) / det;
            }
        }
        if !inv.iter().flatten().all(|v| v.is_finite()) {
            return Err(Error::SingularTransform { det });
        }
        Ok(Self { m, t, inv })
    }
    /// The identity.
    pub fn identity() -> Self {
        let i = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        Self {
            m: i,
            t: [0.0; 3],
            inv: i,
        }
    }
    /// A translation by `t`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a non-finite `t`.
    pub fn translation(t: [f64; 3]) -> Result<Self> {
        Self::new(Self::identity().m, t)
    }
    /// A scaling by `s` along the axes.
    ///
    /// # Errors
    /// As [`Affine::new`] (a zero factor is singular).
    pub fn scaling(s: [f64; 3]) -> Result<Self> {
        Self::new(
            [[s[0], 0.0, 0.0], [0.0, s[1], 0.0], [0.0, 0.0, s[2]]],
            [0.0; 3],
        )
    }
    /// A rotation by `radians` about `axis` (right-handed).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a zero or non-finite axis or angle.
    pub fn rotation(axis: [f64; 3], radians: f64) -> Result<Self> {
        let n = crate::vec::norm(axis);
        crate::error::positive("rotation", "|axis|", n)?;
        finite("rotation", "angle", radians)?;
        let [x, y, z] = crate::vec::scale(axis, 1.0 / n);
        let (s, c) = radians.sin_cos();
        let k = 1.0 - c;
        Self::new(
            [
                [c + x * x * k, x * y * k - z * s, x * z * k + y * s],
                [y * x * k + z * s, c + y * y * k, y * z * k - x * s],
                [z * x * k - y * s, z * y * k + x * s, c + z * z * k],
            ],
            [0.0; 3],
        )
    }
    /// `other ∘ self`: first this map, then `other`.
    ///
    /// # Errors
    /// As [`Affine::new`].
    pub fn then(&self, other: &Affine) -> Result<Self> {
        Self::new(
            mat_mul(&other.m, &self.m),
            add(mat_vec(&other.m, self.t), other.t),
        )
    }
    /// `M x + t`.
    pub fn apply(&self, x: [f64; 3]) -> [f64; 3] {
        add(mat_vec(&self.m, x), self.t)
    }
    /// `M⁻¹ (x − t)`.
    pub fn apply_inverse(&self, x: [f64; 3]) -> [f64; 3] {
        mat_vec(&self.inv, sub(x, self.t))
    }
}

/// `field` moved by `map`: value `f(A⁻¹x)`, gradient `M⁻ᵀ ∇f`, Hessian `M⁻ᵀ ∇²f M⁻¹`.
/// A non-rigid map scales values, so the Lipschitz bound becomes `L · ‖M⁻¹‖` (Frobenius
/// norm, an upper bound of the spectral one).
#[derive(Clone, Debug)]
pub struct Transformed<F> {
    /// The field in its own frame.
    pub field: F,
    /// Its placement.
    pub map: Affine,
}

impl<F: Implicit> Transformed<F> {
    /// `field` moved by `map`.
    pub fn new(field: F, map: Affine) -> Self {
        Self { field, map }
    }
}

impl<F: Implicit> Implicit for Transformed<F> {
    fn value(&self, p: [f64; 3]) -> f64 {
        self.field.value(self.map.apply_inverse(p))
    }
    fn gradient(&self, p: [f64; 3]) -> [f64; 3] {
        mat_t_vec(
            &self.map.inv,
            self.field.gradient(self.map.apply_inverse(p)),
        )
    }
    fn hessian(&self, p: [f64; 3]) -> [[f64; 3]; 3] {
        let h = self.field.hessian(self.map.apply_inverse(p));
        let it = transpose(&self.map.inv);
        mat_mul(&mat_mul(&it, &h), &self.map.inv)
    }
    fn exact_ray(&self, ray: &crate::Ray, t_min: f64) -> Option<Option<crate::RayHit>> {
        // the ray in the field's frame has the same parameter t
        let local = crate::Ray {
            origin: self.map.apply_inverse(ray.origin),
            direction: mat_vec(&self.map.inv, ray.direction),
        };
        Some(self.field.exact_ray(&local, t_min)?.map(|h| crate::RayHit {
            point: ray.at(h.t),
            ..h
        }))
    }
    fn lipschitz(&self) -> Option<f64> {
        let f: f64 = self.map.inv.iter().flatten().map(|v| v * v).sum();
        self.field.lipschitz().map(|l| l * f.sqrt())
    }
    fn bounds(&self) -> Option<Bounds> {
        let [lo, hi] = self.field.bounds()?;
        let mut b = [[f64::INFINITY; 3], [f64::NEG_INFINITY; 3]];
        for c in 0..8 {
            let p = [
                if c & 1 == 0 { lo[0] } else { hi[0] },
                if c & 2 == 0 { lo[1] } else { hi[1] },
                if c & 4 == 0 { lo[2] } else { hi[2] },
            ];
            let q = self.map.apply(p);
            for i in 0..3 {
                b[0][i] = b[0][i].min(q[i]);
                b[1][i] = b[1][i].max(q[i]);
            }
        }
        Some(b)
    }
}
