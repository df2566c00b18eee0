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

use egregium_core::VertexId;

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
    /// factor (keeping the whole `Q` would double the memory for k ≥ 2).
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
    /// `fixed` holds mesh vertices: a non-manifold vertex that the half-edge build split
    /// has one mesh vertex per fan (the copies after the input vertices,
    /// [`SurfaceMesh::vertex_origin`](egregium_core::SurfaceMesh::vertex_origin) maps them
    /// back), so fixing the input vertex fixes its first fan only; fix the copies too for
    /// the value to hold in every fan (a fan with no other fixed vertex is an unanchored
    /// component, an error).
    ///
    /// Cost: the Laplacian and mass (cached in `geom`), for k ≥ 2 the sparse products (the
    /// pattern grows to the k-ring), and one sparse Cholesky factorization.
    ///
    /// # Errors
    /// [`Error::HarmonicInput`] for an order outside `1..=`[`MAX_HARMONIC_ORDER`], an empty
    /// or repeated fixed vertex, or a connected component (of the Laplacian's graph) with no
    /// fixed vertex, whose values would be undetermined; [`Error::SourceOutOfRange`] for a
    /// fixed vertex that is not a vertex; [`Error::InvalidMass`] for k ≥ 2 when a vertex in
    /// a face has no mixed Voronoi area (all its faces degenerate); [`Error::Factorization`]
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
                return Err(Error::SourceOutOfRange {
                    vertex: v.0,
                    n_vertices: n,
                });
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
    /// [`new`](Self::new)): one value per mesh vertex ([`Geometry::n_vertices`], split
    /// non-manifold fans included), the given ones at the fixed vertices (exactly), NaN at
    /// free vertices without a Laplacian entry (in no face, or only in degenerate ones: no
    /// energy decides their value).
    ///
    /// # Errors
    /// [`Error::FieldSize`] if `values` does not hold one value per fixed vertex;
    /// [`Error::HarmonicInput`] for a NaN or infinite value.
    pub fn solve(&self, values: &[f64]) -> Result<Vec<f64>, Error> {
        if values.len() != self.fixed.len() {
            return Err(Error::FieldSize {
                what: "fixed vertex",
                found: values.len(),
                expected: self.fixed.len(),
            });
        }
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
/// lower triangle, the right-hand side its free rows).
fn energy_matrix(geom: &Geometry<'_>, order: u32) -> Result<SparseMatrix, Error> {
    let l = geom.cotan_laplacian();
    if order == 1 {
        return Ok(l.clone());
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
    Ok(q)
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
