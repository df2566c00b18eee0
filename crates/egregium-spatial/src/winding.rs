//! Generalized winding numbers of triangle soups (Jacobson, Kavan & Sorkine-Hornung 2013,
//! "Robust inside-outside segmentation using generalized winding numbers"): the winding
//! number of a query `q` is the solid angle the triangles subtend at `q` over `4π`, signed
//! by their orientation. It is 1 inside and 0 outside a closed, consistently outward-oriented
//! surface, and degrades gracefully (towards ½ near a hole) on soups with holes,
//! self-intersections and non-manifold pieces, which is why it gives signed distance a
//! sensible inside where ray parity and pseudonormals do not.
//!
//! - Exact: the sum of the triangles' solid angles by van Oosterom & Strackee (1983),
//!   `tan(Ω/2) = a·(b×c) / (|a||b||c| + (a·b)|c| + (b·c)|a| + (c·a)|b|)` with `a, b, c` the
//!   corners relative to `q`: O(n) per query.
//! - Fast: the hierarchical approximation of Barill, Dickson, Schmidt, Levin & Jacobson
//!   (2018), "Fast winding numbers for soups and clouds", over the [`TriangleBvh`]'s own
//!   nodes. Each node carries the second-order Taylor expansion of its triangles' dipole
//!   field about their area-weighted centroid `p̃` (the area-weighted normal `Σ aₜnₜ`, its first
//!   moment `Σ aₜ nₜ ⊗ (x̄ₜ − p̃)` and its second moment with the triangles' own covariance
//!   `(1/12) Σ_c (v_c − x̄ₜ)(v_c − x̄ₜ)ᵀ`, Barill et al. eq. 14–16); a node is evaluated by its
//!   expansion when `|q − p̃| > β r` (`r` the distance from `p̃` to the farthest corner of
//!   the node's box, as in the HDK's `UT_SolidAngle` that libigl uses), else opened, down to the exact sum at the leaves. `β = 2` is libigl's default
//!   (`igl::fast_winding_number`, expansion order 2); larger is more accurate and slower.
//!   The expansions are built on the first fast query (O(n log n) time, 1 088 bytes per packed
//!   node, about 90 bytes per triangle) and kept.

// the moment tensors read as the formulas, with explicit indices
#![allow(clippy::needless_range_loop)]

use egregium_core::vec3::{cross, dot, norm, sub};

use crate::bvh::{STACK, TriangleBvh, WIDTH};
use crate::error::{Error, Result};

/// `1 / 4π`.
const INV_4PI: f64 = 0.25 / std::f64::consts::PI;

/// The signed solid angle subtended at `q` by the triangle `abc`, in `[−2π, 2π]`: positive
/// when `q` sees the triangle's back (`q` behind the plane of the counter-clockwise
/// winding's normal `(b − a) × (c − a)`, where an outward-oriented closed surface's inside
/// is). Van Oosterom & Strackee (1983), by `atan2` so that it is exact to rounding at every
/// angle. A query at a corner or on an edge gets 0, in the triangle's interior `±2π`.
#[inline]
pub fn solid_angle(q: [f64; 3], a: [f64; 3], b: [f64; 3], c: [f64; 3]) -> f64 {
    let (a, b, c) = (sub(a, q), sub(b, q), sub(c, q));
    let (la, lb, lc) = (norm(a), norm(b), norm(c));
    let num = dot(a, cross(b, c));
    let den = la * lb * lc + dot(a, b) * lc + dot(b, c) * la + dot(c, a) * lb;
    2.0 * num.atan2(den)
}

/// How a winding number is computed: exactly, or by the fast hierarchical approximation
/// with accuracy parameter `β` (the default, `β = 2`).
///
/// ```
/// use egregium_spatial::Winding;
///
/// assert_eq!(Winding::default().beta(), Some(2.0));
/// assert_eq!(Winding::EXACT.beta(), None);
/// assert!(Winding::fast(0.5).is_err()); // the expansion diverges within its node's ball
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Winding {
    /// `None`: exact.
    beta: Option<f64>,
}

impl Default for Winding {
    fn default() -> Self {
        Self {
            beta: Some(Self::DEFAULT_BETA),
        }
    }
}

impl Winding {
    /// The exact sum of solid angles, O(n) per query.
    pub const EXACT: Winding = Winding { beta: None };

    /// libigl's default accuracy parameter.
    pub const DEFAULT_BETA: f64 = 2.0;

    /// The fast approximation with accuracy parameter `beta`: a node's expansion is used
    /// when the query is farther than `beta` times the node's radius from its centre. Its
    /// error falls like `β⁻³` (the first neglected term); `β = ∞` opens every node, an
    /// exact sum in tree order.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a NaN `beta` or one below 1 (where the series
    /// does not converge).
    pub fn fast(beta: f64) -> Result<Self> {
        if beta >= 1.0 {
            Ok(Self { beta: Some(beta) })
        } else {
            Err(Error::InvalidParameter {
                name: "beta",
                value: beta,
                reason: "must be at least 1 (the expansion diverges nearer than its radius)",
            })
        }
    }

    /// The accuracy parameter, `None` for the exact sum.
    pub fn beta(&self) -> Option<f64> {
        self.beta
    }

    /// Whether this is the exact sum.
    pub fn is_exact(&self) -> bool {
        self.beta.is_none()
    }
}

/// The second-order expansion of a node's dipole field.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Expansion {
    /// The expansion centre `p̃`.
    center: [f64; 3],
    /// The node's radius: the larger of the distance from `p̃` to the farthest corner of
    /// the node's box and to the farthest corner of its triangles.
    radius: f64,
    /// The triangles' total area.
    area: f64,
    /// `Σ aₜ nₜ` (the area-weighted normal, half the sum of the cross products).
    n: [f64; 3],
    /// `C[i][j] = Σ aₜ nₜᵢ (x̄ₜ − p̃)ⱼ`.
    c: [[f64; 3]; 3],
    /// `T[i][jk] = Σ aₜ nₜᵢ ∫ (x − p̃)ⱼ (x − p̃)ₖ dA / aₜ`, `jk` in the symmetric order
    /// `00, 11, 22, 01, 02, 12`.
    t: [[f64; 6]; 3],
}

/// The symmetric pairs `jk` of [`Expansion::t`] and their index.
const PAIRS: [(usize, usize); 6] = [(0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)];
/// `SYM[j][k]`: where the pair `jk` is in [`PAIRS`].
const SYM: [[usize; 3]; 3] = [[0, 3, 4], [3, 1, 5], [4, 5, 2]];

impl Expansion {
    /// The expansion about `center` of the triangles `tris`, radius included.
    fn of_triangles(tris: &[[[f64; 3]; 3]]) -> Self {
        let mut area = 0.0;
        let mut weighted = [0.0; 3];
        let mut plain = [0.0; 3];
        for t in tris {
            let a = 0.5 * norm(cross(sub(t[1], t[0]), sub(t[2], t[0])));
            for i in 0..3 {
                let x = (t[0][i] + t[1][i] + t[2][i]) / 3.0;
                weighted[i] += a * x;
                plain[i] += x;
            }
            area += a;
        }
        let center: [f64; 3] = if area > 0.0 {
            weighted.map(|w| w / area)
        } else {
            plain.map(|p| p / tris.len().max(1) as f64)
        };
        let mut e = Self {
            center,
            area,
            ..Self::default()
        };
        for t in tris {
            for v in t {
                e.radius = e.radius.max(norm(sub(*v, center)));
            }
            let an = cross(sub(t[1], t[0]), sub(t[2], t[0])).map(|x| 0.5 * x);
            let bar: [f64; 3] = std::array::from_fn(|i| (t[0][i] + t[1][i] + t[2][i]) / 3.0);
            let d = sub(bar, center);
            let corners = [sub(t[0], bar), sub(t[1], bar), sub(t[2], bar)];
            let second: [f64; 6] = PAIRS.map(|(j, k)| {
                d[j] * d[k]
                    + (corners[0][j] * corners[0][k]
                        + corners[1][j] * corners[1][k]
                        + corners[2][j] * corners[2][k])
                        / 12.0
            });
            for i in 0..3 {
                e.n[i] += an[i];
                for j in 0..3 {
                    e.c[i][j] += an[i] * d[j];
                }
                for p in 0..6 {
                    e.t[i][p] += an[i] * second[p];
                }
            }
        }
        e
    }

    /// The expansion of the union of `kids`, about their area-weighted centre: each
    /// child's moments shifted by `d = p̃_child − p̃` (`C' = C + N dᵀ`,
    /// `T'ᵢⱼₖ = Tᵢⱼₖ + Cᵢⱼ dₖ + Cᵢₖ dⱼ + Nᵢ dⱼ dₖ`), radius bounded by `|d| + r_child`.
    fn combine(kids: &[Expansion]) -> Self {
        let area: f64 = kids.iter().map(|k| k.area).sum();
        let center: [f64; 3] = if area > 0.0 {
            std::array::from_fn(|i| kids.iter().map(|k| k.area * k.center[i]).sum::<f64>() / area)
        } else {
            std::array::from_fn(|i| {
                kids.iter().map(|k| k.center[i]).sum::<f64>() / kids.len().max(1) as f64
            })
        };
        let mut e = Self {
            center,
            area,
            ..Self::default()
        };
        for k in kids {
            let d = sub(k.center, center);
            e.radius = e.radius.max(norm(d) + k.radius);
            for i in 0..3 {
                e.n[i] += k.n[i];
                for j in 0..3 {
                    e.c[i][j] += k.c[i][j] + k.n[i] * d[j];
                }
                for (p, &(j, l)) in PAIRS.iter().enumerate() {
                    e.t[i][p] +=
                        k.t[i][p] + k.c[i][j] * d[l] + k.c[i][l] * d[j] + k.n[i] * d[j] * d[l];
                }
            }
        }
        e
    }

    /// The compact form that evaluates the expansion.
    fn far(&self) -> Far {
        let c = &self.c;
        // only the symmetric part of C enters rᵀCr, only the fully symmetric part of T
        // the cubic form Σ Tᵢⱼₖ rᵢrⱼrₖ, and T's contractions only through 2a + b with
        // aₖ = Σᵢ Tᵢᵢₖ (twice: the δᵢⱼ and δᵢₖ terms) and bᵢ = Σⱼ Tᵢⱼⱼ
        let cs = [
            c[0][0],
            c[1][1],
            c[2][2],
            c[0][1] + c[1][0],
            c[0][2] + c[2][0],
            c[1][2] + c[2][1],
        ];
        let mut v = [0.0; 3];
        for i in 0..3 {
            for k in 0..3 {
                v[k] += 2.0 * self.t[i][SYM[i][k]];
            }
            v[i] += self.t[i][0] + self.t[i][1] + self.t[i][2];
        }
        let mut cubic = [0.0; 10];
        for i in 0..3 {
            for (p, &(j, k)) in PAIRS.iter().enumerate() {
                let mult = if j == k { 1.0 } else { 2.0 };
                let mut m = [i, j, k];
                m.sort_unstable();
                cubic[monomial(m)] += mult * self.t[i][p];
            }
        }
        Far {
            center: self.center,
            radius: self.radius,
            n: self.n,
            trace: c[0][0] + c[1][1] + c[2][2],
            cs,
            v,
            cubic,
        }
    }
}

/// Where the monomial `rᵢ rⱼ rₖ` (`i ≤ j ≤ k`) is in [`Far::cubic`]: `000, 111, 222, 001,
/// 002, 011, 022, 112, 122, 012`.
fn monomial(m: [usize; 3]) -> usize {
    match m {
        [0, 0, 0] => 0,
        [1, 1, 1] => 1,
        [2, 2, 2] => 2,
        [0, 0, 1] => 3,
        [0, 0, 2] => 4,
        [0, 1, 1] => 5,
        [0, 2, 2] => 6,
        [1, 1, 2] => 7,
        [1, 2, 2] => 8,
        _ => 9,
    }
}

/// An [`Expansion`] reduced to what its evaluation reads (27 numbers): with `r = p̃ − q`,
/// `d = |r|`, `4π w ≈ r·N/d³ + tr C/d³ − 3 rᵀCr/d⁵ + ½(−3 r·(2a + b)/d⁵ + 15 T[r,r,r]/d⁷)`.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Far {
    center: [f64; 3],
    radius: f64,
    n: [f64; 3],
    trace: f64,
    /// `C`'s symmetric part as the coefficients of `r₀², r₁², r₂², r₀r₁, r₀r₂, r₁r₂`.
    cs: [f64; 6],
    /// `2a + b`.
    v: [f64; 3],
    /// The cubic form's coefficients in [`monomial`]'s order.
    cubic: [f64; 10],
}

impl Far {
    /// Whether `q` is far enough for the expansion: `|q − p̃| > β r`.
    #[inline(always)]
    fn far(&self, q: [f64; 3], beta: f64) -> bool {
        let br = beta * self.radius;
        crate::distance_squared(q, self.center) > br * br
    }

    /// The expansion's winding number at `q` (`q ≠ p̃`).
    #[inline]
    fn eval(&self, q: [f64; 3]) -> f64 {
        let r = sub(self.center, q);
        let (x, y, z) = (r[0], r[1], r[2]);
        let (xx, yy, zz) = (x * x, y * y, z * z);
        let d2 = xx + yy + zz;
        let id2 = 1.0 / d2;
        let id3 = id2 / d2.sqrt();
        let id5 = id3 * id2;
        let id7 = id5 * id2;
        let c = &self.cs;
        let rcr = c[0] * xx + c[1] * yy + c[2] * zz + c[3] * x * y + c[4] * x * z + c[5] * y * z;
        let k = &self.cubic;
        let cubic = x * (k[0] * xx + k[3] * x * y + k[4] * x * z + k[5] * yy + k[6] * zz)
            + y * (k[1] * yy + k[7] * y * z + k[8] * zz)
            + z * k[2] * zz
            + k[9] * x * y * z;
        let w0 = dot(r, self.n) * id3;
        let w1 = self.trace * id3 - 3.0 * rcr * id5;
        let w2 = -1.5 * id5 * dot(r, self.v) + 7.5 * id7 * cubic;
        (w0 + w1 + w2) * INV_4PI
    }
}

/// The distance from `c` to the farthest corner of `b` (0 for an empty box): the radius
/// of the node's ball as the HDK's `UT_SolidAngle` (libigl's fast winding number) takes
/// it, larger than the farthest triangle corner and so more conservative.
fn box_radius(b: &crate::Aabb, c: [f64; 3]) -> f64 {
    if b.is_empty() {
        return 0.0;
    }
    let d: [f64; 3] = std::array::from_fn(|i| (c[i] - b.min[i]).abs().max((b.max[i] - c[i]).abs()));
    norm(d)
}

/// The expansions of every lane of every packed node, and of the root.
#[derive(Clone, Debug)]
pub(crate) struct Moments {
    lanes: Vec<[Far; WIDTH]>,
    root: Far,
}

impl Moments {
    /// Bottom-up over the packed nodes (children follow their parents in the depth-first
    /// order, so a reverse sweep meets every child first).
    fn build(tb: &TriangleBvh) -> Self {
        let bvh = tb.bvh();
        let mut full = vec![[Expansion::default(); WIDTH]; bvh.nodes.len()];
        let mut lanes = vec![[Far::default(); WIDTH]; bvh.nodes.len()];
        for i in (0..bvh.nodes.len()).rev() {
            let w = &bvh.nodes[i];
            for k in 0..w.len() {
                let ch = w.child[k];
                let mut e = if ch.count > 0 {
                    let s = ch.link as usize;
                    Expansion::of_triangles(&tb.corners[s..s + ch.count as usize])
                } else {
                    let l = ch.link as usize;
                    Expansion::combine(&full[l][..bvh.nodes[l].len()])
                };
                e.radius = e.radius.max(box_radius(&w.bounds(k), e.center));
                full[i][k] = e;
                lanes[i][k] = e.far();
            }
        }
        let root = match bvh.root {
            None => Expansion::default(),
            Some((_, ch)) if ch.count > 0 => {
                let s = ch.link as usize;
                Expansion::of_triangles(&tb.corners[s..s + ch.count as usize])
            }
            Some(_) => Expansion::combine(&full[0][..bvh.nodes[0].len()]),
        };
        let mut root = root;
        root.radius = root.radius.max(box_radius(&bvh.bounds(), root.center));
        Self {
            lanes,
            root: root.far(),
        }
    }
}

impl TriangleBvh {
    /// The generalized winding number of the triangles at `q` by the fast hierarchical
    /// approximation with `β = 2` (see [`winding_number_with`](Self::winding_number_with)).
    pub fn winding_number(&self, q: [f64; 3]) -> Option<f64> {
        self.winding_number_with(q, Winding::default())
    }

    /// The generalized winding number of the triangles at `q`: `Σ Ωₜ(q) / 4π` over the
    /// triangles' signed solid angles ([`solid_angle`]), 1 inside and 0 outside a closed
    /// outward-oriented (counter-clockwise seen from outside) surface, between them near
    /// holes; exactly ([`Winding::EXACT`], O(n)) or by the fast approximation of Barill et
    /// al. 2018 ([`Winding::fast`], O(log n) expected; the module's notes). Degenerate
    /// triangles contribute 0. On the surface itself the value is that of the sum there
    /// (a query in a triangle's interior gets its `±½`). `None` for a non-finite query; 0
    /// for an empty mesh.
    ///
    /// ```
    /// use egregium_spatial::{TriangleBvh, Winding};
    ///
    /// // an outward-oriented tetrahedron
    /// let p = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    /// let bvh = TriangleBvh::new(&p, &[[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])?;
    /// let w = bvh.winding_number_with([0.1, 0.1, 0.1], Winding::EXACT).unwrap();
    /// assert!((w - 1.0).abs() < 1e-15);
    /// assert!(bvh.winding_number([2.0, 2.0, 2.0]).unwrap().abs() < 1e-15);
    /// # Ok::<(), egregium_spatial::Error>(())
    /// ```
    pub fn winding_number_with(&self, q: [f64; 3], mode: Winding) -> Option<f64> {
        if !q.iter().all(|c| c.is_finite()) {
            return None;
        }
        let exact = |tris: &[[[f64; 3]; 3]]| {
            tris.iter()
                .map(|t| solid_angle(q, t[0], t[1], t[2]))
                .sum::<f64>()
        };
        let Some(beta) = mode.beta else {
            return Some(exact(&self.corners) * INV_4PI);
        };
        let bvh = self.bvh();
        let Some((_, root)) = bvh.root else {
            return Some(0.0);
        };
        let m = self.moments.get_or_init(|| Moments::build(self));
        if m.root.far(q, beta) {
            return Some(m.root.eval(q));
        }
        if root.count > 0 {
            return Some(exact(&self.corners) * INV_4PI);
        }
        let mut far_sum = 0.0;
        let mut angles = 0.0;
        let mut stack = [0u32; STACK];
        let mut sp = 1;
        while sp > 0 {
            sp -= 1;
            let node = stack[sp] as usize;
            let w = &bvh.nodes[node];
            let lanes = &m.lanes[node];
            for k in 0..w.len() {
                let e = &lanes[k];
                let ch = w.child[k];
                if e.far(q, beta) {
                    far_sum += e.eval(q);
                } else if ch.count > 0 {
                    let s = ch.link as usize;
                    angles += exact(&self.corners[s..s + ch.count as usize]);
                } else {
                    stack[sp] = ch.link;
                    sp += 1;
                }
            }
        }
        Some(far_sum + angles * INV_4PI)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bvh_of(soup: &egregium_core::PolygonSoup) -> TriangleBvh {
        let (tris, _) = soup.fan_triangles();
        TriangleBvh::new(&soup.positions, &tris).unwrap()
    }

    /// Deterministic points in `[-s, s]³` (a fixed LCG: no test depends on a seed's luck).
    fn points(n: usize, s: f64) -> Vec<[f64; 3]> {
        let mut x = 0x2545_f491_4f6c_dd1du64;
        let mut next = move || {
            x = x
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((x >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        };
        (0..n)
            .map(|_| [next() * s, next() * s, next() * s])
            .collect()
    }

    #[test]
    fn inside_is_one_outside_zero_and_fast_is_close() {
        let bvh = bvh_of(&egregium_testkit::icosphere(3, 1.0));
        let mut worst = 0.0f64;
        for q in points(2000, 1.5) {
            let r = norm(q);
            if (r - 1.0).abs() < 0.05 {
                continue; // the polyhedron is within 0.004 of the sphere; stay clear of it
            }
            let exact = bvh.winding_number_with(q, Winding::EXACT).unwrap();
            let want = if r < 1.0 { 1.0 } else { 0.0 };
            assert!((exact - want).abs() < 1e-12, "{q:?}: {exact}");
            let fast = bvh.winding_number(q).unwrap();
            worst = worst.max((fast - exact).abs());
            // β = ∞ opens every node: the exact sum in another order
            let all = bvh.winding_number_with(q, Winding::fast(f64::INFINITY).unwrap());
            assert!((all.unwrap() - exact).abs() < 1e-12);
        }
        // At β = 2 libigl's own fast mode is off by up to 3.7e-3 on the reference meshes
        // (tests/it/winding.rs); on this coarse sphere the queries 0.05 from the surface
        // stay within 2e-3.
        assert!(worst < 2e-3, "{worst}");
        assert!(worst > 0.0, "the expansions were never used");
        assert_eq!(bvh.winding_number([f64::NAN, 0.0, 0.0]), None);
        assert!(Winding::fast(f64::NAN).is_err() && Winding::fast(0.99).is_err());
    }

    #[test]
    fn the_expansion_is_of_second_order() {
        // an open, curved patch: every moment is nonzero. The neglected third-order term
        // makes the error fall like d⁻⁵ (×32 per doubling of d); a wrong first or second
        // moment would leave d⁻³ or d⁻⁴ (×8, ×16).
        let mut soup = egregium_testkit::grid(6, 5);
        for p in &mut soup.positions {
            p[2] = 0.3 * p[0] * p[0] - 0.2 * p[1] + 0.1 * p[0] * p[1];
        }
        let bvh = bvh_of(&soup);
        let m = Moments::build(&bvh);
        let e = m.root;
        let dir = [0.48, -0.6, 0.64];
        let err = |d: f64| {
            let q: [f64; 3] = std::array::from_fn(|i| e.center[i] + d * e.radius * dir[i]);
            (e.eval(q) - bvh.winding_number_with(q, Winding::EXACT).unwrap()).abs()
        };
        let (e4, e8, e16) = (err(4.0), err(8.0), err(16.0));
        assert!(e4 / e8 > 24.0 && e8 / e16 > 28.0, "{e4} {e8} {e16}");
        // and the internal nodes' shifted moments agree with ones built from scratch
        let direct = Expansion::of_triangles(&bvh.corners);
        for i in 0..3 {
            assert!((direct.n[i] - e.n[i]).abs() < 1e-12);
            for j in 0..3 {
                let (a, b) = (direct.c[i][j], Expansion::combine(&[direct]).c[i][j]);
                assert!((a - b).abs() < 1e-12);
            }
        }
        let q = [3.0, -2.0, 4.0];
        let (a, b) = (direct.far().eval(q), e.eval(q));
        assert!((a - b).abs() < 1e-6 * a.abs().max(1e-3), "{a} {b}");
    }

    #[test]
    fn solid_angles_of_an_octant() {
        // the triangle of the unit axes subtends an eighth of the sphere at the origin
        let w = solid_angle([0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]);
        assert!((w - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
        let w = solid_angle([0.0; 3], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0]);
        assert!((w + std::f64::consts::FRAC_PI_2).abs() < 1e-15);
        // at a corner: 0, not NaN
        assert_eq!(
            solid_angle([0.0; 3], [0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]),
            0.0
        );
    }
}
