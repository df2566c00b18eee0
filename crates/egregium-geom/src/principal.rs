//! Principal curvatures `k1 ≥ k2`, principal directions and point classification, from
//! Rusinkiewicz's per-face shape-operator estimator ("Estimating curvatures and their
//! derivatives on triangle meshes", 3DPVT 2004).
//!
//! # Why this estimator
//!
//! Each non-degenerate face fits its own second fundamental form from the differences of the
//! vertex normals along its three edges (3 unknowns, 6 equations, least squares); every
//! vertex averages the tensors of its faces, rotated into its tangent plane, with the faces'
//! mixed Voronoi corner areas as weights. It needs nothing but one face and the normals at
//! its corners, so it is defined at every vertex that has a normal: valence 3, boundary
//! vertices, lone triangles and tiny components, where libigl's quadric fit (which needs a
//! k-ring of enough points) fails. It is one sequential pass over the faces and one over the
//! vertices, O(F) with no neighbourhood search, which is what makes it fast.
//!
//! # Conventions
//!
//! - The vertex normals are Max's ("Weights for computing vertex normals from facet
//!   normals", 1999): the sum of `e1 × e2 / (|e1|² |e2|²)` over the vertex's faces (`e1`, `e2`
//!   its two edges there), as in Rusinkiewicz's paper. They are exact for a closed fan of
//!   vertices on a sphere, where the area-weighted normals are off by O(h) *relative to h*,
//!   which would leave an O(1) error in every curvature (measured: 6.7 % on icospheres at
//!   any resolution). With outward normals a sphere of radius r has `k1 = k2 = +1/r`
//!   (DESIGN.md), so `(k1 + k2) / 2` has the sign of the mean curvature `H`.
//! - `d1`, `d2` are unit tangent vectors with `(d1, d2, n)` a right-handed orthonormal
//!   frame, `n` the Max normal (it differs from the area-weighted normal of `H` by O(h) in
//!   angle); `d1` is the direction of `k1`. A direction is defined up to sign; at an umbilic
//!   (`k1 = k2`) any tangent frame is principal and the one returned is arbitrary (but
//!   deterministic).
//! - Where Max's normal cancels (faces back to back) the vertex takes the normal of the
//!   curvature module's fallback chain (area-weighted, angle-weighted, largest face; see
//!   [`crate::curvature`]). A vertex with area but no non-degenerate face has no tensor:
//!   its `k1, k2 = H ± √max(H² − K, 0)` with `H = 0` (its Laplacian row is zero) and `K`
//!   its pointwise Gaussian curvature, and no directions ([`PrincipalCurvatures::no_direction`]).
//!   Where nothing can be defined (no face, or zero area) every component is NaN and the
//!   vertex is listed in [`PrincipalCurvatures::undefined`] with its [`Undefined`] reason.
//! - Values are computed per fan on [`Geometry::split`]; in the file's vertex space a
//!   non-manifold vertex's fans are combined: `k1` and `k2` are the means over its fans
//!   weighted by their mixed Voronoi areas, `d1` and `d2` those of its fan with the most area
//!   among the fans that have directions (a fan without a non-degenerate face has none); the
//!   vertex is listed in [`PrincipalCurvatures::no_direction`] only when none of its fans
//!   has directions. So `k1 ≥ k2` still holds, but at such a vertex `d1` is the direction of
//!   one fan's `k1`, not of the combined value.
//!
//! # Boundary vertices: jet normals
//!
//! Max's normals are exact only for closed fans; at a boundary vertex the fan is one-sided
//! and its normal is tilted by O(h), which the face fit divides by h: an O(1) error at the
//! boundary and one ring in (measured 50 % and 27 % on a sphere cap at every resolution).
//! So every boundary vertex (of the half-edge mesh: split non-manifold fans included) takes
//! the normal of a cubic height-field fit over its 2- or 3-ring instead (`principal/jet.rs`:
//! gradient error O(h³), falling back to a quadratic, O(h²), when the cubic is ill
//! conditioned or has too few points, and to Max's normal when neither fits, e.g. lone
//! triangles and small fans). The per-face fit then runs unchanged: with normals to
//! O(h³) the faces at the boundary have tensors to O(h²). The vertex's own operator is
//! chosen by [`BoundaryOperator`]: the one-sided face average (default) or the jet's second
//! fundamental form. Interior vertices keep Max's normals, so a closed mesh gets exactly
//! the values it had before, and so does every vertex more than one ring from a boundary.
//! The jets never create or remove a NaN: `undefined` is as without them.
//!
//! # Accuracy (tests/it/principal.rs)
//!
//! Exact to rounding on spheres (regular or jittered vertices); second order on tori
//! (error of k and of the direction angle ∝ h², measured slopes 1.99–2.00). With a
//! boundary, fitted slopes of the max error over 3–4 resolutions:
//!
//! | surface, zone | face average (default) | jet |
//! |---|---|---|
//! | sphere cap (icosphere z > −0.2, levels 3–6), boundary k | 1.96 | 1.86 |
//! | sphere cap, one ring in | 1.88 | 1.88 |
//! | torus cut through its axis (m = 48–192), boundary k / direction | 1.77 / 1.11 | 1.88 / 1.96 |
//! | torus cut by x = 0.7 (m = 24–192), boundary k / direction | 1.51 / 1.37 | 1.46 / 1.70 |
//! | both tori, one ring in, k / direction | 1.66–1.93 / 1.68–2.06 | same |
//!
//! Expected: second order one ring in and with the jet (where the boundary's stencils
//! repeat; see the oblique cut below); first order for the one-sided face
//! average in general (its faces' centroids lie on one side, so a curvature gradient
//! across the boundary biases it by O(h); on the sphere there is none, on the axial cut it
//! runs along the boundary). The oblique cut's staircase boundary has different stencils
//! at each resolution, so its slopes scatter (level to level 1.2–2.2). On the scanned
//! `face.obj` the face average agrees better with libigl's quadric fit at the boundary
//! (median relative difference 0.12, correlation 0.95; with Max's normals it was 0.15,
//! 0.95) than the jet (0.17, 0.90), whose second derivatives amplify the scan's noise; hence
//! the default.

use egregium_core::VertexId;
use egregium_core::vec3::{cross, dot, norm, sub};

use crate::curvature::Undefined;
use crate::geometry::Geometry;
use crate::laplacian::{MassKind, mixed_voronoi_corners};
use crate::normals::CANCELLED;

mod jet;

/// Principal curvatures and directions of every vertex of the geometry's space (see the
/// module's conventions).
#[derive(Clone, Debug, PartialEq)]
pub struct PrincipalCurvatures {
    /// The larger principal curvature.
    pub k1: Vec<f64>,
    /// The smaller principal curvature (`k2 ≤ k1`).
    pub k2: Vec<f64>,
    /// Unit direction of `k1`, tangent to the vertex normal.
    pub d1: Vec<[f64; 3]>,
    /// Unit direction of `k2`: `n × d1`.
    pub d2: Vec<[f64; 3]>,
    /// The vertices whose values are NaN, ascending, with the reason: `Isolated` (no face),
    /// `ZeroArea` (every face has zero area). No value outside this list and
    /// [`no_direction`](Self::no_direction) is NaN.
    pub undefined: Vec<(VertexId, Undefined)>,
    /// The vertices with area but no non-degenerate face, ascending: `k1`, `k2` from
    /// `H ± √max(H² − K, 0)`, `d1`, `d2` NaN.
    pub no_direction: Vec<VertexId>,
}

impl PrincipalCurvatures {
    /// Empty, with room for `n` vertices.
    fn with_capacity(n: usize) -> Self {
        Self {
            k1: Vec::with_capacity(n),
            k2: Vec::with_capacity(n),
            d1: Vec::with_capacity(n),
            d2: Vec::with_capacity(n),
            undefined: Vec::new(),
            no_direction: Vec::new(),
        }
    }
}

/// Per-vertex accumulator: the weighted shape operator in the vertex frame and the weight.
#[derive(Clone, Copy, Default)]
struct Acc {
    ku: f64,
    kuv: f64,
    kv: f64,
    w: f64,
}

/// A right-handed orthonormal tangent frame `(u, v)` of the unit normal `n` (Duff et al.,
/// "Building an orthonormal basis, revisited", 2017): continuous away from `n_z = −1`,
/// branch-free, deterministic.
#[inline]
fn tangent_frame(n: [f64; 3]) -> ([f64; 3], [f64; 3]) {
    let s = 1f64.copysign(n[2]);
    let a = -1.0 / (s + n[2]);
    let b = n[0] * n[1] * a;
    (
        [1.0 + s * n[0] * n[0] * a, s * b, -s * n[0]],
        [b, s + n[1] * n[1] * a, -n[1]],
    )
}

/// The second fundamental form `(a, b, c)` (matrix `[[a, b], [b, c]]` in the face frame
/// `(fu, fv)`) that best maps the face's edges to the differences of its corner normals,
/// `II · e ≈ Δn`, in least squares over the three edges.
///
/// The normal equations are `[[A, B, 0], [B, A+C, B], [0, B, C]] x = r` with `A = Σ e_u²`,
/// `B = Σ e_u e_v`, `C = Σ e_v²`; their determinant is `(A + C)(AC − B²)` and `AC − B²`
/// equals `12 · area²` exactly for the three edges of a triangle, which is used instead of
/// the cancelling difference (`two_area` = |e × e'|).
#[inline]
fn fit_face(
    e: [[f64; 3]; 3],
    dn: [[f64; 3]; 3],
    fu: [f64; 3],
    fv: [f64; 3],
    two_area: f64,
) -> [f64; 3] {
    let (mut a, mut b, mut c) = (0.0, 0.0, 0.0);
    let mut r = [0.0; 3];
    for k in 0..3 {
        let (eu, ev) = (dot(e[k], fu), dot(e[k], fv));
        let (nu, nv) = (dot(dn[k], fu), dot(dn[k], fv));
        a += eu * eu;
        b += eu * ev;
        c += ev * ev;
        r[0] += eu * nu;
        r[1] += ev * nu + eu * nv;
        r[2] += ev * nv;
    }
    let d = 3.0 * two_area * two_area;
    let inv = 1.0 / ((a + c) * d);
    // The adjugate of the normal matrix, its diagonal written without cancellation.
    let (c00, c11, c22) = (d + c * c, a * c, d + a * a);
    let (c01, c02, c12) = (-b * c, b * b, -a * b);
    [
        inv * (c00 * r[0] + c01 * r[1] + c02 * r[2]),
        inv * (c01 * r[0] + c11 * r[1] + c12 * r[2]),
        inv * (c02 * r[0] + c12 * r[1] + c22 * r[2]),
    ]
}

/// Principal curvatures and directions of every vertex (Rusinkiewicz 2004, see the
/// module documentation for the estimator, its conventions and why it was chosen), with the
/// default [`PrincipalOptions`].
///
/// Degenerate faces (see [`Geometry`]) contribute nothing; a corner without a vertex normal
/// uses its face's normal in the fit. Cost: two passes over the faces (Max's normals, then
/// the fit; after the face cache) and one over the vertices, plus one jet fit of at most
/// 64 neighbours per boundary vertex.
pub fn principal_curvatures(geom: &Geometry<'_>) -> PrincipalCurvatures {
    principal_curvatures_with(geom, &PrincipalOptions::default())
}

/// Where a boundary vertex's own shape operator comes from (its normal is the jet's in
/// both cases; interior vertices are not affected).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum BoundaryOperator {
    /// The average of its faces' tensors, as at interior vertices: one-sided, so first order
    /// in general (its faces' centroids lie on one side of the vertex), but it uses only
    /// normals, which makes it the robust choice on scanned and noisy boundaries.
    #[default]
    FaceAverage,
    /// The second fundamental form of its cubic jet (where the cubic fit succeeded, else
    /// the face average): second order where the boundary's stencils repeat under
    /// refinement (sphere cap, axial torus cut; slopes 1.46–1.70 on an oblique cut), but
    /// the cubic's second derivatives amplify noise (on the scanned `face.obj` its boundary values are less
    /// continuous with their neighbours' and agree less with libigl's quadric fit).
    Jet,
}

/// Options of [`principal_curvatures_with`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct PrincipalOptions {
    /// The boundary vertices' shape operator (default [`BoundaryOperator::FaceAverage`]).
    pub boundary: BoundaryOperator,
}

/// [`principal_curvatures`] with explicit options (see [`BoundaryOperator`] for the
/// choice at boundary vertices). Same conventions, cost and `undefined` list.
pub fn principal_curvatures_with(
    geom: &Geometry<'_>,
    opts: &PrincipalOptions,
) -> PrincipalCurvatures {
    crate::curvature::consistently_wound(geom, |g| combined_principal(g, opts))
}

/// [`principal_curvatures_with`] on `geom`'s own fans.
pub(crate) fn combined_principal(
    geom: &Geometry<'_>,
    opts: &PrincipalOptions,
) -> PrincipalCurvatures {
    let split = geom.split();
    let fans = fan_principal(split, opts);
    if std::ptr::eq(split, geom) {
        fans
    } else {
        combine_fans(geom, split, &fans)
    }
}

/// The file-space values from the fans' (see the module conventions).
fn combine_fans(
    geom: &Geometry<'_>,
    split: &Geometry<'_>,
    fans: &PrincipalCurvatures,
) -> PrincipalCurvatures {
    let n = geom.n_vertices();
    let fan_area = split.vertex_areas(MassKind::MixedVoronoi);
    let mut sum = vec![[0.0f64; 3]; n]; // Σ A k1, Σ A k2, Σ A
    let mut best: Vec<Option<(f64, usize)>> = vec![None; n];
    for (v, &a) in fan_area.iter().enumerate() {
        if !(a > 0.0 && fans.k1[v].is_finite()) {
            continue;
        }
        let o = geom.vertex_of(VertexId(v as u32)).idx();
        sum[o][0] += a * fans.k1[v];
        sum[o][1] += a * fans.k2[v];
        sum[o][2] += a;
        if !fans.d1[v][0].is_nan() && best[o].is_none_or(|(b, _)| a > b) {
            best[o] = Some((a, v));
        }
    }
    let mesh = geom.mesh();
    let mut out = PrincipalCurvatures::with_capacity(n);
    for (v, s) in sum.iter().enumerate() {
        let id = VertexId(v as u32);
        if s[2] > 0.0 {
            out.k1.push(s[0] / s[2]);
            out.k2.push(s[1] / s[2]);
        } else {
            out.k1.push(f64::NAN);
            out.k2.push(f64::NAN);
            out.undefined.push((id, Undefined::of_arealess(mesh, id)));
        }
        match best[v] {
            Some((_, f)) => {
                out.d1.push(fans.d1[f]);
                out.d2.push(fans.d2[f]);
            }
            None => {
                out.d1.push([f64::NAN; 3]);
                out.d2.push([f64::NAN; 3]);
                if s[2] > 0.0 {
                    out.no_direction.push(id);
                }
            }
        }
    }
    out
}

/// The values of every vertex of `geom`, whose vertices are single fans.
fn fan_principal(geom: &Geometry<'_>, opts: &PrincipalOptions) -> PrincipalCurvatures {
    let n = geom.n_vertices();
    let fd = geom.face_data();
    let mut normals = max_normals(geom, &fd.degenerate);
    if normals.iter().any(|m| m[0].is_nan()) {
        let (fallback, _) = crate::curvature::fan_normals(geom);
        for (m, &f) in normals.iter_mut().zip(fallback.iter()) {
            if m[0].is_nan() {
                *m = f;
            }
        }
    }
    let jets = boundary_jets(geom, &mut normals);
    let normals = &normals;
    let p = geom.positions();
    let mut acc = vec![Acc::default(); n];
    for (f, t) in geom.triangles().iter().enumerate() {
        if fd.degenerate[f] {
            continue;
        }
        let nf = fd.normal[f];
        let x = [p[t[0] as usize], p[t[1] as usize], p[t[2] as usize]];
        let nv = t.map(|v| {
            let m = normals[v as usize];
            if m[0].is_nan() { nf } else { m }
        });
        // Edge k runs from corner k to corner k+1.
        let e = [sub(x[1], x[0]), sub(x[2], x[1]), sub(x[0], x[2])];
        let dn = [sub(nv[1], nv[0]), sub(nv[2], nv[1]), sub(nv[0], nv[2])];
        let l0 = norm(e[0]);
        let fu = [e[0][0] / l0, e[0][1] / l0, e[0][2] / l0];
        let fv = cross(nf, fu);
        let [a, b, c] = fit_face(e, dn, fu, fv, 2.0 * fd.area[f]);
        let w = mixed_voronoi_corners(fd.area[f], fd.cot[f], false);
        for k in 0..3 {
            let v = t[k] as usize;
            let nk = normals[v];
            if nk[0].is_nan() {
                continue;
            }
            let (up, vp) = tangent_frame(nk);
            // The vertex frame rotated into the face plane (the rotation taking nk to nf
            // about nk × nf) has coordinates (u1, v1), (u2, v2) in the face frame. Faces
            // folded back against the vertex normal are projected instead.
            let cth = dot(nk, nf);
            let (au, av) = if cth > -1.0 + 1e-6 {
                (dot(nk, fu) / (1.0 + cth), dot(nk, fv) / (1.0 + cth))
            } else {
                (0.0, 0.0)
            };
            let (bu, bv) = (dot(up, nf), dot(vp, nf));
            let u1 = dot(up, fu) - au * bu;
            let v1 = dot(up, fv) - av * bu;
            let u2 = dot(vp, fu) - au * bv;
            let v2 = dot(vp, fv) - av * bv;
            let s = &mut acc[v];
            let wk = w[k];
            s.ku += wk * (a * u1 * u1 + 2.0 * b * u1 * v1 + c * v1 * v1);
            s.kuv += wk * (a * u1 * u2 + b * (u1 * v2 + v1 * u2) + c * v1 * v2);
            s.kv += wk * (a * u2 * u2 + 2.0 * b * u2 * v2 + c * v2 * v2);
            s.w += wk;
        }
    }
    if opts.boundary == BoundaryOperator::Jet {
        for &(v, ref j) in &jets {
            // Only where the faces gave a tensor too, so `undefined` stays the same.
            if j.degree == 3 && acc[v as usize].w > 0.0 {
                let (up, vp) = tangent_frame(normals[v as usize]);
                let [ku, kuv, kv] = j.second_form(up, vp);
                acc[v as usize] = Acc {
                    ku,
                    kuv,
                    kv,
                    w: 1.0,
                };
            }
        }
    }
    finish(geom, normals, &acc)
}

/// Replaces the Max normal of every boundary vertex (that has one) by its jet's normal
/// where the fit succeeds (see `principal/jet.rs`); returns the jets, by vertex.
fn boundary_jets(geom: &Geometry<'_>, normals: &mut [[f64; 3]]) -> Vec<(u32, jet::Jet)> {
    let mesh = geom.mesh();
    let mut fitter = None;
    let mut jets = Vec::new();
    for v in mesh.vertices() {
        let n0 = normals[v.idx()];
        if n0[0].is_nan() || !mesh.is_boundary_vertex(v) {
            continue;
        }
        let (u, t) = tangent_frame(n0);
        let f = fitter.get_or_insert_with(|| jet::Fitter::new(geom.n_vertices()));
        if let Some(j) = f.fit(mesh, geom.positions(), v, [u, t, n0]) {
            normals[v.idx()] = j.normal();
            jets.push((v.0, j));
        }
    }
    jets
}

/// Max's vertex normals (see the module documentation): unit, NaN where the weighted sum
/// vanishes or cancels (no non-degenerate face, or faces that cancel; the test of
/// [`VertexNormals::undefined`](crate::VertexNormals::undefined)).
fn max_normals(geom: &Geometry<'_>, degenerate: &[bool]) -> Vec<[f64; 3]> {
    let p = geom.positions();
    let mut acc = vec![[0.0f64; 3]; geom.n_vertices()];
    let mut big = vec![0.0f64; geom.n_vertices()];
    for (t, &deg) in geom.triangles().iter().zip(degenerate) {
        if deg {
            continue;
        }
        let x = [p[t[0] as usize], p[t[1] as usize], p[t[2] as usize]];
        let e = [sub(x[1], x[0]), sub(x[2], x[1]), sub(x[0], x[2])];
        let l2 = e.map(|a| dot(a, a));
        // Corner k lies between edge k (outgoing) and edge k+2 (incoming), and
        // e_k × (−e_{k+2}) = e_{k+2} × e_k is the face's (doubled) area normal at every corner.
        let c = cross(e[2], e[0]);
        let c2 = dot(c, c);
        for k in 0..3 {
            let w = 1.0 / (l2[k] * l2[(k + 2) % 3]);
            let a = &mut acc[t[k] as usize];
            a[0] += w * c[0];
            a[1] += w * c[1];
            a[2] += w * c[2];
            let b = &mut big[t[k] as usize];
            *b = b.max(w * w * c2);
        }
    }
    for (a, b) in acc.iter_mut().zip(big) {
        let l = norm(*a);
        *a = if l > 0.0 && l.is_finite() && l * l > CANCELLED * CANCELLED * b {
            [a[0] / l, a[1] / l, a[2] / l]
        } else {
            [f64::NAN; 3]
        };
    }
    acc
}

/// Eigen-decomposes every vertex's averaged tensor; a vertex without one takes the
/// fallback of the module conventions or is listed as undefined.
fn finish(geom: &Geometry<'_>, normals: &[[f64; 3]], acc: &[Acc]) -> PrincipalCurvatures {
    let n = acc.len();
    let mut out = PrincipalCurvatures::with_capacity(n);
    let mut defects = None;
    let mesh = geom.mesh();
    let area = geom.vertex_areas(MassKind::MixedVoronoi);
    for (v, (s, &nk)) in acc.iter().zip(normals).enumerate() {
        if let Some((k1, k2, d1, d2)) = eigen(s, nk) {
            out.k1.push(k1);
            out.k2.push(k2);
            out.d1.push(d1);
            out.d2.push(d2);
            continue;
        }
        let id = VertexId(v as u32);
        let (k1, k2) = if mesh.is_isolated(id) {
            out.undefined.push((id, Undefined::Isolated));
            (f64::NAN, f64::NAN)
        } else if area[v] > 0.0 {
            // No non-degenerate face: H = 0 (a zero Laplacian row), k = ±√max(−K, 0).
            let d = defects.get_or_insert_with(|| crate::curvature::angle_defects(geom));
            let r = (-d[v] / area[v]).max(0.0).sqrt();
            out.no_direction.push(id);
            (r, -r)
        } else {
            out.undefined.push((id, Undefined::ZeroArea));
            (f64::NAN, f64::NAN)
        };
        out.k1.push(k1);
        out.k2.push(k2);
        out.d1.push([f64::NAN; 3]);
        out.d2.push([f64::NAN; 3]);
    }
    out
}

/// `(k1, k2, d1, d2)` of one vertex's accumulated tensor; `None` without a normal or weight.
#[inline]
fn eigen(s: &Acc, nk: [f64; 3]) -> Option<(f64, f64, [f64; 3], [f64; 3])> {
    if nk[0].is_nan() || s.w <= 0.0 {
        return None;
    }
    let (a, b, c) = (s.ku / s.w, s.kuv / s.w, s.kv / s.w);
    let mid = 0.5 * (a + c);
    // Plain square roots, not `hypot` (a libm call per vertex, 5 % of the whole estimate):
    // the squares overflow only for curvatures beyond 1e150.
    let rad = (0.25 * (a - c) * (a - c) + b * b).sqrt();
    let (k1, k2) = (mid + rad, mid - rad);
    if !(k1.is_finite() && k2.is_finite()) {
        return None;
    }
    // The columns of M − k2·I lie in k1's eigenspace: take the longer one (no trigonometry);
    // both vanish at an umbilic, where the frame's own u is as principal as any.
    let (c0, c1) = ((a - k2, b), (b, c - k2));
    let (x, y) = if c0.0 * c0.0 + c0.1 * c0.1 >= c1.0 * c1.0 + c1.1 * c1.1 {
        c0
    } else {
        c1
    };
    let l = (x * x + y * y).sqrt();
    let (cs, sn) = if l > 0.0 { (x / l, y / l) } else { (1.0, 0.0) };
    let (up, vp) = tangent_frame(nk);
    let d1 = [
        cs * up[0] + sn * vp[0],
        cs * up[1] + sn * vp[1],
        cs * up[2] + sn * vp[2],
    ];
    Some((k1, k2, d1, cross(nk, d1)))
}

/// The shape class of a surface point from its principal curvatures.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum PointClass {
    /// `k1 k2 > 0` (dome or bowl), not umbilic.
    Elliptic,
    /// `k1 k2 < 0` (saddle).
    Hyperbolic,
    /// One principal curvature is negligible next to the other (cylinder).
    Parabolic,
    /// Both principal curvatures are negligible at the mesh's scale (plane).
    Planar,
    /// `k1 ≈ k2 ≠ 0` (sphere).
    Umbilic,
}

impl PointClass {
    /// The class as a lowercase word (`elliptic`, `hyperbolic`, `parabolic`, `planar`,
    /// `umbilic`), as the CLI writes it.
    pub fn name(self) -> &'static str {
        match self {
            Self::Elliptic => "elliptic",
            Self::Hyperbolic => "hyperbolic",
            Self::Parabolic => "parabolic",
            Self::Planar => "planar",
            Self::Umbilic => "umbilic",
        }
    }
}

impl std::fmt::Display for PointClass {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The thresholds of [`classify`]. Both are dimensionless, so the classes do not change
/// under uniform scaling of the mesh.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ClassifyOptions {
    /// A principal curvature below `planar / L` in magnitude counts as zero, with `L` the
    /// mesh's length scale (its bounding-box diagonal, see [`length_scale`]): a radius of
    /// curvature above `L / planar` is flat at the mesh's size. Default 0.01 (radius ≥ 100 L).
    pub planar: f64,
    /// Relative to the local magnitude `max(|k1|, |k2|)`: a point is umbilic when
    /// `k1 − k2 ≤ relative · max`, and parabolic when `min(|k1|, |k2|) ≤ relative · max`.
    /// Default 0.05, above the estimator's error on a sphere of a few hundred vertices.
    pub relative: f64,
}

impl Default for ClassifyOptions {
    fn default() -> Self {
        Self {
            planar: 0.01,
            relative: 0.05,
        }
    }
}

/// The class of a point with principal curvatures `k1 ≥ k2` on a mesh of length scale `l`
/// (see [`ClassifyOptions`]); `None` if a curvature is NaN. The tests are applied in the
/// order planar, umbilic, parabolic, then the sign of `k1 k2`.
pub fn classify(k1: f64, k2: f64, l: f64, opts: &ClassifyOptions) -> Option<PointClass> {
    if k1.is_nan() || k2.is_nan() {
        return None;
    }
    let (big, small) = (k1.abs().max(k2.abs()), k1.abs().min(k2.abs()));
    let flat = opts.planar / l;
    Some(if big <= flat {
        PointClass::Planar
    } else if k1 - k2 <= opts.relative * big {
        PointClass::Umbilic
    } else if small <= opts.relative * big || small <= flat {
        PointClass::Parabolic
    } else if k1 * k2 > 0.0 {
        PointClass::Elliptic
    } else {
        PointClass::Hyperbolic
    })
}

/// The length scale `L` of [`ClassifyOptions`]: the bounding-box diagonal of the vertices
/// that have a face (isolated vertices may be anywhere). 0 for a mesh without faces.
pub fn length_scale(geom: &Geometry<'_>) -> f64 {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for t in geom.triangles() {
        for &v in t {
            let q = geom.positions()[v as usize];
            for k in 0..3 {
                lo[k] = lo[k].min(q[k]);
                hi[k] = hi[k].max(q[k]);
            }
        }
    }
    if lo[0] > hi[0] {
        return 0.0;
    }
    norm(sub(hi, lo))
}

/// [`classify`] of every vertex of `pc` at length scale `l`.
pub fn point_classes(
    pc: &PrincipalCurvatures,
    l: f64,
    opts: &ClassifyOptions,
) -> Vec<Option<PointClass>> {
    pc.k1
        .iter()
        .zip(&pc.k2)
        .map(|(&a, &b)| classify(a, b, l, opts))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tangent_frames_are_right_handed_and_orthonormal() {
        for n in [
            [0.0, 0.0, 1.0],
            [0.0, 0.0, -1.0],
            [0.6, 0.0, 0.8],
            [0.0, -0.6, -0.8],
        ] {
            let (u, v) = tangent_frame(n);
            assert!((dot(u, u) - 1.0).abs() < 1e-15 && (dot(v, v) - 1.0).abs() < 1e-15);
            assert!(dot(u, v).abs() < 1e-15 && dot(u, n).abs() < 1e-15);
            let w = cross(u, v);
            assert!(norm(sub(w, n)) < 1e-15, "{n:?}: {w:?}");
        }
    }

    #[test]
    fn classes_follow_the_thresholds() {
        let o = ClassifyOptions::default();
        let c = |a, b| classify(a, b, 1.0, &o).unwrap();
        assert_eq!(c(1.0, 1.0), PointClass::Umbilic);
        assert_eq!(c(-1.0, -1.02), PointClass::Umbilic);
        assert_eq!(c(1.0, 0.5), PointClass::Elliptic);
        assert_eq!(c(-0.5, -1.0), PointClass::Elliptic);
        assert_eq!(c(1.0, -0.5), PointClass::Hyperbolic);
        assert_eq!(c(1.0, 0.01), PointClass::Parabolic);
        assert_eq!(c(0.001, -0.001), PointClass::Planar);
        assert_eq!(classify(f64::NAN, 0.0, 1.0, &o), None);
        // Scaling the mesh by s scales the curvatures by 1/s: same classes.
        for s in [1e-8, 1e8] {
            assert_eq!(
                classify(0.001 / s, -0.001 / s, s, &o),
                Some(PointClass::Planar)
            );
            assert_eq!(
                classify(1.0 / s, 0.5 / s, s, &o),
                Some(PointClass::Elliptic)
            );
        }
    }
}
