//! k-harmonic interpolation with fixed values (libigl's `harmonic`): the function that takes
//! given values at some vertices and minimizes the discrete Dirichlet energy `uᵀ L u` (k = 1,
//! harmonic), the Laplacian energy `uᵀ L M⁻¹ L u` (k = 2, biharmonic) or `uᵀ (L M⁻¹)² L u`
//! (k = 3, triharmonic) everywhere else; the tool behind harmonic parametrization, smooth
//! scalar interpolation and biharmonic deformation (solve once per coordinate).
//!
//! `L` is the cotangent Laplacian ([`Geometry::cotan_laplacian`], positive semi-definite)
//! and `M` the mixed Voronoi mass (libigl's default), so the results equal libigl's
//! `harmonic(V, F, b, bc, k)`. The free vertices satisfy `(Q u)_i = 0` with `Q` the energy's
//! matrix: for k = 1 the cotangent mean-value property, which reproduces every linear
//! function on a planar mesh whose boundary is fixed; for k ≥ 2 the free boundary vertices
//! get the natural (energy-minimizing) condition.

use std::borrow::Cow;

use egregium_core::VertexId;

use crate::error::check_size;
use crate::factor::Cholesky;
use crate::geodesic::matrix_components;
use crate::laplacian::MassKind;
use crate::sparse::SparseMatrix;
use crate::{Error, Geometry};

/// The highest order [`Harmonic::new`] accepts: beyond 3, `(L M⁻¹)^(k−1) L` is too badly
/// conditioned for its solution to mean much in f64.
pub const MAX_HARMONIC_ORDER: u32 = 3;

/// A factored k-harmonic problem: the energy matrix with the fixed vertices eliminated,
/// factored once, then [`solve`](Self::solve) for any number of value sets (e.g. the three
/// coordinates of a deformation).
#[derive(Debug, Clone)]
pub struct Harmonic {
    /// The entries of the energy matrix `Q` in the free rows and fixed columns, as (free
    /// vertex, index into `fixed`, `Q_ij`): all of `Q` that a solve reads besides the
    /// factor (the whole `Q` has 2.7× (k = 2) and 5.2× (k = 3) the Laplacian's entries on
    /// an icosphere, test `energy_matrices_are_symmetric`).
    coupling: Vec<(u32, u32, f64)>,
    /// `Q` with the fixed (and isolated) rows and columns replaced by the identity, factored.
    factor: Cholesky,
    fixed: Vec<VertexId>,
    /// Free vertices in no face (no Laplacian entry): no energy, no value (NaN).
    undetermined: Vec<u32>,
}

impl Harmonic {
    /// Sets up and factors the order-`order` problem on `geom` with the values of `fixed`
    /// given later.
    ///
    /// `fixed` holds vertices of the geometry's space: the file's by default, where a
    /// non-manifold vertex is one vertex (its fans are coupled, as in libigl). On
    /// [`Geometry::split`] each fan of a split vertex is a vertex of its own (the copies
    /// after the input vertices,
    /// [`SurfaceMesh::vertex_origin`](egregium_core::SurfaceMesh::vertex_origin) maps them
    /// back): fixing the input vertex fixes its first fan only, and a fan with no other
    /// fixed vertex is an unanchored component, an error.
    ///
    /// Cost: the Laplacian and mass (cached in `geom`), for k ≥ 2 the sparse products (the
    /// pattern grows to the k-ring), and one sparse Cholesky factorization.
    ///
    /// # Errors
    /// [`Error::HarmonicInput`] for an order outside `1..=`[`MAX_HARMONIC_ORDER`], no fixed
    /// vertex, a fixed vertex that is out of range or repeated, or a connected component (of
    /// the Laplacian's graph) with no fixed vertex, whose values would be undetermined;
    /// [`Error::InvalidMass`] for k ≥ 2 when a vertex
    /// with Laplacian entries has a zero or non-finite mixed Voronoi area (not expected: a
    /// vertex in a non-degenerate face has a positive one, and a vertex only in degenerate
    /// faces has no Laplacian entry, so it is NaN, not an error); [`Error::Factorization`]
    /// if the factorization fails. The cotangent Laplacian is positive semi-definite on
    /// every triangle mesh, obtuse angles included (it is the finite-element stiffness
    /// matrix), with only the constants of each component in its kernel, so once every
    /// component holds a fixed vertex the eliminated matrix is definite: only rounding
    /// (cotangents of nearly degenerate triangles dwarfing the rest) can make it fail.
    pub fn new(geom: &Geometry<'_>, fixed: &[VertexId], order: u32) -> Result<Self, Error> {
        let n = geom.n_vertices();
        let bad = |reason: String| Err(Error::HarmonicInput { reason });
        if !(1..=MAX_HARMONIC_ORDER).contains(&order) {
            return bad(format!("order {order} is not in 1..={MAX_HARMONIC_ORDER}"));
        }
        if fixed.is_empty() {
            return bad("no fixed vertex given".into());
        }
        // The index of each fixed vertex in `fixed`, NONE for the free ones.
        const NONE: u32 = u32::MAX;
        let mut slot = vec![NONE; n];
        for (i, &v) in fixed.iter().enumerate() {
            if v.idx() >= n {
                return bad(format!(
                    "fixed vertex {v} is out of range: the mesh has {n} vertices"
                ));
            }
            if std::mem::replace(&mut slot[v.idx()], i as u32) != NONE {
                return bad(format!("vertex {v} is fixed twice"));
            }
        }
        let is_fixed: Vec<bool> = slot.iter().map(|&s| s != NONE).collect();
        let l = geom.cotan_laplacian();
        let isolated: Vec<bool> = (0..n)
            .map(|v| l.row(v).1.iter().all(|&x| x == 0.0))
            .collect();
        check_components(l, &is_fixed, &isolated)?;
        let q = energy_matrix(geom, order)?;
        let eliminated: Vec<bool> = (0..n).map(|v| is_fixed[v] || isolated[v]).collect();
        let factor = Cholesky::new(&q.with_identity_rows(&eliminated))?;
        let mut coupling = Vec::new();
        for i in (0..n).filter(|&i| !eliminated[i]) {
            let (c, v) = q.row(i);
            for (&j, &x) in c.iter().zip(v) {
                if slot[j as usize] != NONE && x != 0.0 {
                    coupling.push((i as u32, slot[j as usize], x));
                }
            }
        }
        let undetermined = (0..n as u32)
            .filter(|&v| isolated[v as usize] && !is_fixed[v as usize])
            .collect();
        Ok(Self {
            coupling,
            factor,
            fixed: fixed.to_vec(),
            undetermined,
        })
    }

    /// The interpolant with `values[i]` at `fixed[i]` (in the order given to
    /// [`new`](Self::new)): one value per vertex of the geometry's space
    /// ([`Geometry::n_vertices`]), the given ones at the fixed vertices (exactly), NaN at
    /// free vertices without a Laplacian entry (in no face, or only in degenerate ones: no
    /// energy decides their value).
    ///
    /// # Errors
    /// [`Error::FieldSize`] if `values` does not hold one value per fixed vertex;
    /// [`Error::HarmonicInput`] for a NaN or infinite value.
    pub fn solve(&self, values: &[f64]) -> Result<Vec<f64>, Error> {
        check_size("fixed vertex", values.len(), self.fixed.len())?;
        if let Some(i) = values.iter().position(|x| !x.is_finite()) {
            return Err(Error::HarmonicInput {
                reason: format!(
                    "the value {} of vertex {} is not finite",
                    values[i], self.fixed[i]
                ),
            });
        }
        // Free rows: Q_ff u_f = −Q_fb u_b; fixed rows: u_b = values; isolated rows: 0.
        let mut rhs = vec![0.0; self.factor.n()];
        for (v, &x) in self.fixed.iter().zip(values) {
            rhs[v.idx()] = x;
        }
        for &(i, s, q) in &self.coupling {
            rhs[i as usize] -= q * values[s as usize];
        }
        self.factor.solve_in_place(&mut rhs);
        for &v in &self.undetermined {
            rhs[v as usize] = f64::NAN;
        }
        Ok(rhs)
    }
}

/// [`Harmonic::new`] then one [`solve`](Harmonic::solve).
///
/// # Errors
/// Those of both.
pub fn harmonic(
    geom: &Geometry<'_>,
    fixed: &[VertexId],
    values: &[f64],
    order: u32,
) -> Result<Vec<f64>, Error> {
    Harmonic::new(geom, fixed, order)?.solve(values)
}

/// `L`, `L M⁻¹ L` or `L M⁻¹ L M⁻¹ L` (as libigl: `(L M⁻¹ L) M⁻¹ L`). The k = 2 product is
/// exactly symmetric ([`SparseMatrix::scaled_product`]); the k = 3 one only to rounding,
/// which is below the ε·cond(Q) the solve rounds at anyway (the factorization reads its
/// lower triangle, the right-hand side its free rows). k = 1 borrows the cached Laplacian.
fn energy_matrix<'g>(geom: &'g Geometry<'_>, order: u32) -> Result<Cow<'g, SparseMatrix>, Error> {
    let l = geom.cotan_laplacian();
    if order == 1 {
        return Ok(Cow::Borrowed(l));
    }
    let mass = geom.vertex_areas(MassKind::MixedVoronoi);
    let mut inv = vec![0.0; mass.len()];
    for (v, (&m, w)) in mass.iter().zip(inv.iter_mut()).enumerate() {
        if m > 0.0 && m.is_finite() {
            *w = 1.0 / m;
        } else if l.row(v).1.iter().any(|&x| x != 0.0) {
            return Err(Error::InvalidMass { row: v });
        }
    }
    let mut q = l.scaled_product(&inv, l);
    for _ in 2..order {
        q = q.scaled_product(&inv, l);
    }
    Ok(Cow::Owned(q))
}

/// Every component of `l`'s graph that holds a vertex in a face holds a fixed vertex.
fn check_components(l: &SparseMatrix, is_fixed: &[bool], isolated: &[bool]) -> Result<(), Error> {
    let (component, k) = matrix_components(l);
    let mut anchored = vec![false; k];
    for (v, &c) in component.iter().enumerate() {
        anchored[c as usize] |= is_fixed[v];
    }
    match (0..l.n()).find(|&v| !isolated[v] && !anchored[component[v] as usize]) {
        Some(v) => Err(Error::HarmonicInput {
            reason: format!(
                "the connected component of vertex {v} has no fixed vertex: its values are \
                 undetermined"
            ),
        }),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::TriangleMesh;

    /// The symmetry `energy_matrix` documents: exact for k = 2 (`scaled_product` of `L`
    /// with itself), to rounding for k = 3 (a product of two different matrices).
    #[test]
    fn energy_matrices_are_symmetric() {
        let mut soup = egregium_testkit::icosphere(3, 1.0);
        // Uneven triangles, so that no cancellation hides an asymmetry.
        for (i, p) in soup.positions.iter_mut().enumerate() {
            p[0] *= 1.0 + 0.3 * ((i * 7919 % 13) as f64 / 13.0);
        }
        let tm = TriangleMesh::from_soup(&soup).unwrap();
        let g = tm.geometry().unwrap();
        let q2 = energy_matrix(&g, 2).unwrap();
        assert_eq!(q2.max_asymmetry(), 0.0);
        let q3 = energy_matrix(&g, 3).unwrap();
        let big = q3.val().iter().fold(0.0f64, |a, x| a.max(x.abs()));
        let asym = q3.max_asymmetry();
        eprintln!(
            "k=3: asymmetry {:.1e} of max |Q|; nnz L {}, Q2 {}, Q3 {}",
            asym / big,
            g.cotan_laplacian().nnz(),
            q2.nnz(),
            q3.nnz()
        );
        // Rounding of sums of a few dozen products: measured 1.4e-16 of max |Q|, 7× that.
        assert!(asym <= 1e-15 * big, "{asym:e}");
    }

    /// Invariance under scaling by 1e±8 and 1e±70 (`Q` scales by s^(2−2k), the minimizer
    /// not; near ±1e75 the geometry itself stops resolving the mesh).
    #[test]
    fn the_interpolant_is_scale_invariant() {
        let soup = egregium_testkit::icosphere(2, 1.0);
        let fixed: Vec<VertexId> = (0..soup.positions.len() as u32)
            .step_by(7)
            .map(VertexId)
            .collect();
        let values: Vec<f64> = fixed.iter().map(|v| soup.positions[v.idx()][0]).collect();
        let solve = |s: f64, k: u32| {
            let mut t = soup.clone();
            for p in t.positions.iter_mut() {
                *p = p.map(|c| c * s);
            }
            let tm = TriangleMesh::from_soup(&t).unwrap();
            let g = tm.geometry().unwrap();
            Harmonic::new(&g, &fixed, k)
                .unwrap()
                .solve(&values)
                .unwrap()
        };
        for k in 1..=3 {
            let u = solve(1.0, k);
            for s in [1e-70, 1e-8, 1e8, 1e70] {
                let w = solve(s, k);
                let worst = u
                    .iter()
                    .zip(&w)
                    .fold(0.0f64, |a, (x, y)| a.max((x - y).abs()));
                // The geometry rounds differently at each scale, amplified by cond(Q) ~
                // cond(L)^k; |u| ≤ 1. Measured worst 6.1e-16, 1.0e-14, 4.7e-14: 5× that.
                let tol = [3e-15, 5e-14, 2.5e-13][k as usize - 1];
                assert!(
                    w.iter().all(|x| x.is_finite()) && worst < tol,
                    "k={k} s={s:e}: {worst:e}"
                );
            }
        }
    }
}
