//! Weighted Procrustes superimposition and generalized Procrustes analysis (GPA) of shapes
//! stored as interleaved coordinate vectors `[x1 y1 z1 x2 …]`.
//!
//! Every sum over vertices is weighted by the per-vertex weights `w` (vertices of weight 0
//! follow the fitted map but do not influence it).

use egregium_shape::linalg::{Mat3, mat_mul, svd, transpose};

/// How the training shapes (and the shapes fitted to a model) are aligned.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
pub enum Align {
    /// The coordinates as given.
    #[default]
    None,
    /// A rotation and a translation per shape (no reflection).
    Rigid,
    /// A rotation, a translation and a uniform scale per shape (no reflection).
    Similarity,
}

impl Align {
    /// `"none"`, `"rigid"` or `"similarity"` (the names of the `.npz` and the CLI).
    pub fn name(self) -> &'static str {
        match self {
            Self::None => "none",
            Self::Rigid => "rigid",
            Self::Similarity => "similarity",
        }
    }

    /// The method named `s` (as [`Align::name`] writes it).
    pub fn from_name(s: &str) -> Option<Self> {
        match s {
            "none" => Some(Self::None),
            "rigid" => Some(Self::Rigid),
            "similarity" => Some(Self::Similarity),
            _ => None,
        }
    }
}

/// What the alignment of a training set did.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Alignment {
    /// The method.
    pub method: Align,
    /// GPA iterations run (0 for [`Align::None`]).
    pub iterations: usize,
    /// The weighted root-mean-square distance between the aligned shapes' vertices and
    /// the mean's, in the model's units: `√(Σᵢ Σᵥ wᵥ ‖aᵢᵥ − mᵥ‖² / (n Σᵥ wᵥ))`.
    pub residual: f64,
    /// Whether the iteration met its tolerance (always true for [`Align::None`]).
    pub converged: bool,
}

/// The map `x ↦ s R (x − c) + t` that a Procrustes step found for one shape.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    /// A rotation (det +1), row-major.
    pub rotation: Mat3,
    /// The uniform scale (1 unless similarity).
    pub scale: f64,
    /// The shape's weighted centroid `c`.
    pub center: [f64; 3],
    /// The target's weighted centroid `t`.
    pub target: [f64; 3],
}

impl Pose {
    /// The identity map.
    pub const IDENTITY: Pose = Pose {
        rotation: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        scale: 1.0,
        center: [0.0; 3],
        target: [0.0; 3],
    };

    /// The image of `p`.
    pub fn apply(&self, p: [f64; 3]) -> [f64; 3] {
        let d = [
            p[0] - self.center[0],
            p[1] - self.center[1],
            p[2] - self.center[2],
        ];
        let r = &self.rotation;
        std::array::from_fn(|i| {
            self.scale * (r[i][0] * d[0] + r[i][1] * d[1] + r[i][2] * d[2]) + self.target[i]
        })
    }

    /// The preimage of `q`: `Rᵀ (q − t) / s + c`.
    pub fn invert(&self, q: [f64; 3]) -> [f64; 3] {
        let d = [
            q[0] - self.target[0],
            q[1] - self.target[1],
            q[2] - self.target[2],
        ];
        let r = &self.rotation;
        std::array::from_fn(|i| {
            (r[0][i] * d[0] + r[1][i] * d[1] + r[2][i] * d[2]) / self.scale + self.center[i]
        })
    }
}

fn centroid(x: &[f64], w: &[f64], wsum: f64) -> [f64; 3] {
    let mut c = [0.0; 3];
    for (p, &wv) in x.chunks_exact(3).zip(w) {
        for k in 0..3 {
            c[k] += wv * p[k];
        }
    }
    c.map(|v| v / wsum)
}

/// The weighted Procrustes map of `x` onto `y` (rotation, and scale when `similarity`).
/// `None` when `x` has zero weighted size and a scale is asked for (or when the
/// cross-covariance is degenerate so that no positive scale fits).
pub fn procrustes(x: &[f64], y: &[f64], w: &[f64], wsum: f64, similarity: bool) -> Option<Pose> {
    let (cx, cy) = (centroid(x, w, wsum), centroid(y, w, wsum));
    let mut m = [[0.0; 3]; 3];
    let mut xx = 0.0;
    for ((p, q), &wv) in x.chunks_exact(3).zip(y.chunks_exact(3)).zip(w) {
        if wv == 0.0 {
            continue;
        }
        let a = [p[0] - cx[0], p[1] - cx[1], p[2] - cx[2]];
        let b = [q[0] - cy[0], q[1] - cy[1], q[2] - cy[2]];
        for i in 0..3 {
            for j in 0..3 {
                m[i][j] += wv * b[i] * a[j];
            }
        }
        xx += wv * (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    }
    // R = U Vᵀ with the signed SVD (U, V rotations; the last singular value carries the
    // sign), the rotation maximising tr(Rᵀ M)
    let s = svd(&m);
    let rotation = mat_mul(&s.u, &transpose(&s.v));
    let tr = s.sigma[0] + s.sigma[1] + s.sigma[2];
    let scale = if similarity {
        if !(xx > 0.0 && tr > 0.0 && (tr / xx).is_finite()) {
            return None;
        }
        tr / xx
    } else {
        1.0
    };
    Some(Pose {
        rotation,
        scale,
        center: cx,
        target: cy,
    })
}

/// Applies `pose` to the interleaved shape `x` in place.
pub fn apply(pose: &Pose, x: &mut [f64]) {
    for p in x.chunks_exact_mut(3) {
        let q = pose.apply([p[0], p[1], p[2]]);
        p.copy_from_slice(&q);
    }
}

/// `√(Σᵥ wᵥ ‖aᵥ − bᵥ‖² / Σᵥ wᵥ)`.
pub fn weighted_rms(a: &[f64], b: &[f64], w: &[f64], wsum: f64) -> f64 {
    let mut s = 0.0;
    for ((p, q), &wv) in a.chunks_exact(3).zip(b.chunks_exact(3)).zip(w) {
        let d = [p[0] - q[0], p[1] - q[1], p[2] - q[2]];
        s += wv * (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    }
    (s / wsum).sqrt()
}

/// Centres `m` at its weighted centroid and, for similarity, scales it to unit weighted
/// RMS radius. `false` when it has zero size.
fn gauge(m: &mut [f64], w: &[f64], wsum: f64, similarity: bool) -> bool {
    let c = centroid(m, w, wsum);
    for p in m.chunks_exact_mut(3) {
        for k in 0..3 {
            p[k] -= c[k];
        }
    }
    let zero = vec![0.0; m.len()];
    let r = weighted_rms(m, &zero, w, wsum);
    if !(r > 0.0 && r.is_finite()) {
        return false;
    }
    if similarity {
        m.iter_mut().for_each(|v| *v /= r);
    }
    true
}

/// Options of the generalized Procrustes analysis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GpaOptions {
    /// Stop when the reference moves by less than `tolerance` times its weighted RMS radius
    /// (weighted RMS over the vertices) from one iteration to the next, or, once it moves
    /// by less than 1e-12 of it, when it stops moving less (rounding is reached).
    /// Default 1e-14.
    pub tolerance: f64,
    /// Give up (with [`Alignment::converged`] false) after this many iterations.
    /// Default 100.
    pub max_iterations: usize,
}

impl Default for GpaOptions {
    fn default() -> Self {
        Self {
            tolerance: 1e-14,
            max_iterations: 100,
        }
    }
}

/// Generalized Procrustes analysis of the `n` shapes stored one after the other in `data`
/// (each `3N` interleaved coordinates), in place.
///
/// The reference starts as the first shape; each iteration aligns every shape onto the
/// reference (weighted Procrustes, rotation + translation, and a uniform scale for
/// [`Align::Similarity`]), takes their average as the new reference, centres it at the
/// origin (weighted centroid) and, for similarity, scales it to unit weighted RMS radius
/// `√(Σ wᵥ ‖mᵥ‖² / Σ wᵥ) = 1` (so the model does not depend on the scale of any input).
/// It stops as [`GpaOptions::tolerance`] says;
/// then every shape is aligned once more onto that final reference, so that each aligned
/// training shape is exactly the Procrustes fit of its input onto it (what fitting a new
/// shape does). For [`Align::None`] nothing moves.
///
/// Returns the report and the final reference (for [`Align::None`], the mean). `Err(i)` names a shape that has zero
/// weighted size (a similarity cannot scale it) or a reference that collapsed to a point.
pub fn gpa(
    data: &mut [f64],
    n3: usize,
    w: &[f64],
    method: Align,
    opts: &GpaOptions,
) -> Result<(Alignment, Vec<f64>), usize> {
    let wsum: f64 = w.iter().sum();
    let n = data.len() / n3;
    let similarity = method == Align::Similarity;
    let mean_of = |data: &[f64]| {
        let mut m = vec![0.0; n3];
        for s in data.chunks_exact(n3) {
            for (a, b) in m.iter_mut().zip(s) {
                *a += b;
            }
        }
        m.iter_mut().for_each(|v| *v /= n as f64);
        m
    };
    let residual = |data: &[f64], m: &[f64]| {
        let s: f64 = data
            .chunks_exact(n3)
            .map(|s| weighted_rms(s, m, w, wsum).powi(2))
            .sum();
        (s / n as f64).sqrt()
    };
    if method == Align::None {
        let m = mean_of(data);
        let r = residual(data, &m);
        return Ok((
            Alignment {
                method,
                iterations: 0,
                residual: r,
                converged: true,
            },
            m,
        ));
    }
    let mut reference = data[..n3].to_vec();
    if !gauge(&mut reference, w, wsum, similarity) {
        return Err(0);
    }
    let mut iterations = 0;
    let mut converged = false;
    let mut last = f64::INFINITY;
    let mut work = data.to_vec();
    while iterations < opts.max_iterations {
        iterations += 1;
        work.copy_from_slice(data);
        for (i, s) in work.chunks_exact_mut(n3).enumerate() {
            let pose = procrustes(s, &reference, w, wsum, similarity).ok_or(i)?;
            apply(&pose, s);
        }
        let mut m = mean_of(&work);
        if !gauge(&mut m, w, wsum, similarity) {
            return Err(0);
        }
        let moved = weighted_rms(&m, &reference, w, wsum);
        let radius = weighted_rms(&m, &vec![0.0; n3], w, wsum);
        reference = m;
        if moved <= opts.tolerance * radius || (moved >= last && moved <= 1e-12 * radius) {
            converged = true;
            break;
        }
        last = moved;
    }
    drop(work);
    for (i, s) in data.chunks_exact_mut(n3).enumerate() {
        let pose = procrustes(s, &reference, w, wsum, similarity).ok_or(i)?;
        apply(&pose, s);
    }
    let m = mean_of(data);
    let r = residual(data, &m);
    Ok((
        Alignment {
            method,
            iterations,
            residual: r,
            converged,
        },
        reference,
    ))
}
