//! Limit positions: where the last level's vertices go after infinitely many more levels,
//! from the schemes' limit masks (the left eigenvectors of eigenvalue 1 of the local
//! subdivision matrices).
//!
//! | vertex | Loop (Loop 1987; Hoppe et al. 1994) | Catmull–Clark (Halstead et al. 1993) |
//! |---|---|---|
//! | smooth (≤ 1 sharp edge), valence n | `(ε v + Σ vᵢ)/(ε + n)`, `ε = 3/(8β)` | `(n² v + 4 Σ eᵢ + Σ dᵢ)/(n(n + 5))`, `dᵢ` the quads' opposite corners |
//! | crease (2 sharp edges to a, b) | `(a + 4v + b)/6`, the cubic B-spline's | the same |
//! | corner (≥ 3 sharp edges, or a sharp vertex) | `v` | `v` |
//!
//! Bilinear and midpoint are linear: their limit is the control mesh. Every sharpness left
//! must be infinite (a semi-sharp crease or corner changes its rule in a later level: an
//! error says so), and the Catmull–Clark mask needs quads around every smooth vertex (one
//! level makes them). Tested against deep subdivision (tests/it/limit.rs).

use crate::error::Error;
use crate::subdivide::{LoopWeights, Scheme, loop_beta};
use crate::tags::{Corner, Crease};
use crate::topology::{EdgeTable, Faces};

/// The limit positions of the vertices of one level.
pub(crate) fn limit_positions(
    p: &[[f64; 3]],
    faces: &Faces<'_>,
    creases: &[Crease],
    corners: &[Corner],
    forced: &[u32],
    scheme: Scheme,
    weights: LoopWeights,
) -> Result<Vec<[f64; 3]>, Error> {
    if matches!(scheme, Scheme::Bilinear | Scheme::Midpoint) {
        return Ok(p.to_vec());
    }
    if let Some(c) = creases.iter().find(|c| c.sharpness.is_finite()) {
        return Err(Error::NoLimit(format!(
            "edge {:?} has semi-sharp sharpness {} left; subdivide ⌈{}⌉ more level(s) first",
            c.edge, c.sharpness, c.sharpness
        )));
    }
    if let Some(c) = corners.iter().find(|c| c.sharpness.is_finite()) {
        return Err(Error::NoLimit(format!(
            "vertex {} has semi-sharp sharpness {} left; subdivide ⌈{}⌉ more level(s) first",
            c.vertex, c.sharpness, c.sharpness
        )));
    }
    let nv = p.len();
    let t = EdgeTable::new(faces, nv);
    let mut sharp: Vec<bool> = (0..t.n_edges())
        .map(|e| t.is_topologically_sharp(e))
        .collect();
    for c in creases {
        if let Some(e) = t.find(c.edge[0], c.edge[1]) {
            sharp[e as usize] = true;
        }
    }
    let mut corner = vec![false; nv];
    for c in corners {
        corner[c.vertex as usize] = true;
    }
    for &v in forced {
        corner[v as usize] = true;
    }
    // per vertex: Σ neighbours, Σ sharp neighbours, counts
    let mut nbr = vec![[0.0f64; 3]; nv];
    let mut sharp_sum = vec![[0.0f64; 3]; nv];
    let mut counts = vec![[0u32; 2]; nv];
    for (e, &[a, b]) in t.verts.iter().enumerate() {
        for (v, o) in [(a, b), (b, a)] {
            let (v, q) = (v as usize, p[o as usize]);
            counts[v][0] += 1;
            for i in 0..3 {
                nbr[v][i] += q[i];
            }
            if sharp[e] {
                counts[v][1] += 1;
                for i in 0..3 {
                    sharp_sum[v][i] += q[i];
                }
            }
        }
    }
    // Catmull–Clark: Σ of the opposite corners of the quads at each vertex, and whether a
    // face at it is not a quad
    let mut diag = Vec::new();
    let mut not_quad = Vec::new();
    if scheme == Scheme::CatmullClark {
        diag = vec![[0.0f64; 3]; nv];
        not_quad = vec![false; nv];
        for f in 0..faces.n_faces() {
            let q = faces.face(f);
            for (k, &v) in q.iter().enumerate() {
                if q.len() == 4 {
                    let d = p[q[(k + 2) % 4] as usize];
                    for i in 0..3 {
                        diag[v as usize][i] += d[i];
                    }
                } else {
                    not_quad[v as usize] = true;
                }
            }
        }
    }
    let mut out = Vec::with_capacity(nv);
    for v in 0..nv {
        let [deg, n_sharp] = counts[v];
        let pv = p[v];
        let x = if corner[v] || n_sharp > 2 || deg == 0 {
            pv
        } else if n_sharp == 2 {
            let s = sharp_sum[v];
            [0, 1, 2].map(|i| (4.0 * pv[i] + s[i]) / 6.0)
        } else if scheme == Scheme::Loop {
            let n = f64::from(deg);
            let eps = 3.0 / (8.0 * loop_beta(deg, weights));
            [0, 1, 2].map(|i| (eps * pv[i] + nbr[v][i]) / (eps + n))
        } else {
            if not_quad[v] {
                return Err(Error::NoLimit(format!(
                    "vertex {v} has a face that is not a quad; the Catmull–Clark limit mask needs one level first"
                )));
            }
            let n = f64::from(deg);
            [0, 1, 2].map(|i| (n * n * pv[i] + 4.0 * nbr[v][i] + diag[v][i]) / (n * (n + 5.0)))
        };
        out.push(x);
    }
    Ok(out)
}
