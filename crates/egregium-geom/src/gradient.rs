//! Gradient and divergence of piecewise-linear fields on a triangle mesh: the two operators
//! the cotangent Laplacian factors into, `L = −div ∘ grad` (libigl's `grad` and the
//! divergence of the heat method, Crane et al. 2013, §3.2).
//!
//! A function `u` given at the vertices is interpolated linearly on each face, with hat
//! functions `φ_i`; its gradient is constant per face and lies in the face's plane:
//! `∇u|_f = Σ_i u_i ∇φ_i`, `∇φ_i = N × e_i / (2A)`, `e_i` the edge opposite corner `i`
//! (counter-clockwise about the unit normal `N`), `A` the face's area. A vector field given
//! per face has the integrated divergence `(div X)_i = −Σ_{f ∋ i} A_f ∇φ_i · X_f`, the
//! negative adjoint of the gradient in the area-weighted inner product, so that for every `u`
//! `div(∇u) = −L u` with [`Geometry::cotan_laplacian`] (positive semi-definite, DESIGN.md
//! sign), and `Σ_i (div X)_i = 0` on every field.
//!
//! Degenerate faces (see [`Geometry`]) have no plane: their gradient is `[0, 0, 0]` and they
//! contribute nothing to a divergence, which is consistent with the Laplacian giving them no
//! weight.
//!
//! ```
//! use egregium_core::PolygonSoup;
//! use egregium_geom::{TriangleMesh, divergence, face_gradients};
//!
//! // A square of two triangles in the plane z = 0, and u = 2x + 3y.
//! let p = vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]];
//! let tm = TriangleMesh::from_soup(&PolygonSoup::from_triangles(p, &[[0, 1, 2], [0, 2, 3]]))?;
//! let geom = tm.geometry()?;
//! let u: Vec<f64> = tm.positions.iter().map(|q| 2.0 * q[0] + 3.0 * q[1]).collect();
//! let grad = face_gradients(&geom, &u)?;
//! assert!(grad.iter().all(|g| (g[0] - 2.0).abs() < 1e-15 && (g[1] - 3.0).abs() < 1e-15));
//! // div ∇u = −L u.
//! let div = divergence(&geom, &grad)?;
//! let lu = geom.cotan_laplacian().matvec(&u);
//! assert!(div.iter().zip(&lu).all(|(d, l)| (d + l).abs() < 1e-14));
//! # Ok::<(), egregium_geom::Error>(())
//! ```

use crate::Error;
use crate::error::check_size;
use crate::geometry::{Geometry, cross, dot, sub};

/// `A ∇φ_k` of the three corners of every non-degenerate face (`None` for degenerate ones):
/// `½ N × e_k`, with `e_k` the edge opposite corner `k`.
fn scaled_hat_gradients<'g>(
    geom: &'g Geometry<'_>,
) -> impl Iterator<Item = ([u32; 3], Option<[[f64; 3]; 3]>)> + 'g {
    let p = geom.positions();
    let normals = geom.face_normals();
    geom.triangles().iter().zip(normals).map(move |(t, &n)| {
        if n == [0.0; 3] {
            return (*t, None);
        }
        let q = t.map(|v| p[v as usize]);
        let g = [0, 1, 2].map(|k| {
            let e = sub(q[(k + 2) % 3], q[(k + 1) % 3]);
            let x = cross(n, e);
            [0.5 * x[0], 0.5 * x[1], 0.5 * x[2]]
        });
        (*t, Some(g))
    })
}

/// The gradient of the piecewise-linear interpolant of `u` on every face of `geom`, in face
/// order (the faces of [`Geometry::triangles`]). Constant per face, tangent to it; `[0, 0,
/// 0]` on degenerate faces. Equal to libigl's `grad(V, F) * u` (its rows `f`, `F + f`,
/// `2F + f`) on the other faces (libigl's is NaN on a degenerate one); for a linear
/// function `u = a · p`, the projection of `a` onto each face's plane, to rounding.
///
/// Values at isolated vertices are not read. A NaN or infinite value at a vertex gives
/// non-finite gradients on its faces.
///
/// Cost: one pass over the faces (and the face normals, computed once per [`Geometry`]).
///
/// `u` holds one value per vertex of the geometry's space (the file's by default; on
/// [`Geometry::split`] split fans come after the input vertices).
///
/// # Errors
/// [`Error::FieldSize`] if `u` does not hold one value per vertex.
pub fn face_gradients(geom: &Geometry<'_>, u: &[f64]) -> Result<Vec<[f64; 3]>, Error> {
    check_size("vertex", u.len(), geom.n_vertices())?;
    let areas = geom.face_areas();
    Ok(scaled_hat_gradients(geom)
        .zip(areas)
        .map(|((t, g), &a)| match g {
            None => [0.0; 3],
            Some(g) => {
                let s = 1.0 / a;
                let (u0, u1, u2) = (u[t[0] as usize], u[t[1] as usize], u[t[2] as usize]);
                [0, 1, 2].map(|c| s * (u0 * g[0][c] + u1 * g[1][c] + u2 * g[2][c]))
            }
        })
        .collect())
}

/// The integrated divergence at every vertex of the geometry's space of the vector field `x`, one vector per
/// face of [`Geometry::triangles`]: `(div X)_i = −Σ_{f ∋ i} A_f ∇φ_i · X_f` (see the module
/// docs). `divergence(geom, &face_gradients(geom, u)?)` equals `−L u` for the cotangent
/// Laplacian `L` to rounding; the values sum to zero. Only the component of `X_f` in the
/// face's plane matters; degenerate faces contribute nothing and isolated vertices get 0. Divide
/// by a vertex area ([`Geometry::vertex_areas`]) for a pointwise divergence. A NaN or
/// infinite vector on a non-degenerate face gives non-finite values at its corners.
///
/// Cost: one pass over the faces.
///
/// # Errors
/// [`Error::FieldSize`] if `x` does not hold one vector per face.
pub fn divergence(geom: &Geometry<'_>, x: &[[f64; 3]]) -> Result<Vec<f64>, Error> {
    check_size("face", x.len(), geom.triangles().len())?;
    let mut div = vec![0.0; geom.n_vertices()];
    for ((t, g), xf) in scaled_hat_gradients(geom).zip(x) {
        if let Some(g) = g {
            for k in 0..3 {
                div[t[k] as usize] -= dot(g[k], *xf);
            }
        }
    }
    Ok(div)
}
