//! The heat method for geodesic distance (Crane, Weischedel and Wardetzky, "Geodesics in
//! Heat", 2013): a short heat flow from the sources, its normalized negative gradient, and a
//! Poisson solve for the function whose gradient best matches it.

use egregium_core::VertexId;

use super::check_sources;
use super::components::matrix_components;
use crate::factor::Cholesky;
use crate::geometry::DEGENERATE_REL;
use crate::laplacian::MassKind;
use crate::robust::intrinsic::heron;
use crate::robust::{RobustOptions, robust_intrinsic};
use crate::sparse::SparseMatrix;
use crate::{Error, Geometry};

/// Boundary condition of the heat flow on a mesh with boundary (the paper's §3.2.2).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum HeatBoundary {
    /// Zero normal derivative: isolines of the distance bend to meet the boundary at right
    /// angles near it.
    Neumann,
    /// Zero heat on the boundary: isolines bend to run along it. Where every source of a
    /// component lies on the boundary this heat is zero throughout the component, and the
    /// Neumann heat is used there instead.
    Dirichlet,
    /// The mean of the Neumann and Dirichlet heat, which the paper recommends: the two
    /// errors largely cancel near the boundary.
    #[default]
    Average,
}

/// Which Laplacian (and triangulation) the heat method runs on.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum HeatLaplacian {
    /// The cotangent Laplacian of the mesh itself ([`Geometry::cotan_laplacian`]) with the
    /// mass of [`HeatOptions::mass`], the boundary ([`Geometry::boundary_vertices`]) and the
    /// mean edge length of the geometry's vertex space (the file's by default: a side that
    /// the half-edge build cut counts once, and is on the boundary only if one triangle
    /// holds it).
    Cotan,
    /// The intrinsic Delaunay triangulation of the mollified tufted cover
    /// ([`robust_intrinsic`] with default [`RobustOptions`]), as potpourri3d's
    /// `use_robust=True`: its cotangent Laplacian, barycentric lumped mass (whatever
    /// [`HeatOptions::mass`] says) and mean intrinsic edge length; gradients and divergence
    /// on its triangles. The boundary condition applies at the vertices of the mesh's
    /// boundary edges (the cover is closed, so without it the flow would be Neumann, which
    /// is what potpourri3d does). Equal to [`Cotan`](Self::Cotan) on a mesh that is
    /// already Delaunay (every cotangent weight ≥ −1e-6) with no triangle below the
    /// mollification margin.
    #[default]
    Robust,
}

/// Options of the heat method.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HeatOptions {
    /// `m` in the time step `t = m h²`, `h` the mean edge length. The paper's (and
    /// potpourri3d's `t_coef`) default is 1; larger values smooth the distance.
    pub time_factor: f64,
    /// Boundary condition of the heat flow; irrelevant (and costless) on closed meshes.
    pub boundary: HeatBoundary,
    /// The lumped mass of the heat flow `(M + tL) u = δ`; barycentric (a third of each
    /// incident face's area) by default, as in geometry-central and potpourri3d.
    pub mass: MassKind,
    /// The Laplacian and triangulation; [`HeatLaplacian::Robust`] by default: against exact
    /// distances from vertex 0 it is far ahead on needles (adis16480: 10.5 % vs 20.2 %)
    /// and ahead on cow, bunny and face, while the cotan one is slightly ahead on spot and
    /// fertility.
    pub laplacian: HeatLaplacian,
    /// `s` in the Poisson step `(L + s I) φ = b`. 0 (the default) solves the singular
    /// `L φ = b` exactly, pinning one vertex per component. geometry-central (and so
    /// potpourri3d) use `s = 1e-6` to make `L` definite: with it and
    /// [`HeatBoundary::Neumann`] the distances reproduce theirs (to 5e-9 of the largest
    /// distance on clean meshes). A positive shift must lie in `1e-12..=1e-2`: below, `L +
    /// s I` is not definite in floating point (an [`Error::HeatInput`] says so when the
    /// factorization finds it); above, the equation is a screened Poisson equation whose
    /// solution is no distance.
    ///
    /// The shift is not scale-free: `L`'s smallest nonzero eigenvalue falls like `1/n`, so
    /// the shift damps the distance's smooth part more as meshes get finer. Measured at
    /// 1e-6: igea_loop1 (537 k vertices) distances shrink by 0.93 % on average, and on
    /// icospheres the error stops falling (0.39 % exact vs 0.62 % shifted at 164 k
    /// vertices).
    pub poisson_shift: f64,
}

impl Default for HeatOptions {
    fn default() -> Self {
        Self {
            time_factor: 1.0,
            boundary: HeatBoundary::Average,
            mass: MassKind::Barycentric,
            laplacian: HeatLaplacian::default(),
            poisson_shift: 0.0,
        }
    }
}

/// The discrete operators the heat method runs on, for callers that bring their own (e.g.
/// the intrinsic Delaunay triangulation of a robust Laplacian): everything is intrinsic,
/// so triangles and their edge lengths suffice, without positions.
///
/// Requirements, for the result to be the heat method: `laplacian` is the PSD cotangent
/// Laplacian of exactly these triangles and lengths (the divergence is computed from them
/// and must be the Laplacian's adjoint), `mass` a positive lumped mass per vertex (0 only
/// on vertices without faces), `boundary` marks the vertices on the triangulation's
/// boundary.
#[derive(Clone, Copy, Debug)]
pub struct HeatOperators<'a> {
    /// The corners of every triangle (vertex ids `< laplacian.n()`).
    pub triangles: &'a [[u32; 3]],
    /// `lengths[f][k]`: the length of triangle `f`'s edge from corner `k` to corner
    /// `(k+1) % 3`.
    pub lengths: &'a [[f64; 3]],
    /// The positive semi-definite cotangent Laplacian (DESIGN.md sign).
    pub laplacian: &'a SparseMatrix,
    /// The lumped mass (vertex area) of every vertex.
    pub mass: &'a [f64],
    /// Whether each vertex lies on the boundary.
    pub boundary: &'a [bool],
    /// The mean edge length `h` of the time step `t = m h²`.
    pub mean_edge_length: f64,
}

/// A heat-method geodesic distance solver: factors `M + tL` (twice on a mesh with boundary
/// under [`HeatBoundary::Average`]: Neumann and Dirichlet) and the Laplacian once, then
/// answers any number of [`distance`](Self::distance) queries with two or three triangular
/// solve pairs and two passes over the faces each.
///
/// # Conventions
///
/// - `L` is singular (constants per connected component): the Poisson solve pins one
///   vertex per component of `L`'s graph (its smallest id; the nonzero off-diagonal
///   entries are the edges), which makes the system definite without perturbing it
///   (unless [`HeatOptions::poisson_shift`] asks for geometry-central's perturbed solve),
///   and each component's result is shifted so that its minimum is 0 (the sources sit at
///   that minimum up to discretization error).
/// - Components of `L`'s graph that hold no source, and vertices in no face, get `+∞`
///   (a source in no face gets 0). Components are those of `L`: parts joined only through
///   degenerate faces (no cotangent weight) are separate, as they are for the heat flow.
/// - Degenerate faces (zero area, see [`Geometry`]) and faces where the heat gradient
///   vanishes contribute nothing to the divergence: the normalized gradient there is taken
///   as 0, never NaN. The gradient is rescaled before it is normalized, so heat values that
///   have decayed to the underflow range still give a direction.
#[derive(Debug, Clone)]
pub struct HeatGeodesics {
    /// Per face, `A ∇φ_k` of the hat function of each corner, in the face's own 2D frame.
    grads: Vec<[[f64; 2]; 3]>,
    triangles: Vec<[u32; 3]>,
    heat: Cholesky,
    /// The Dirichlet heat operator (Dirichlet and Average on a mesh with boundary).
    heat_dirichlet: Option<Cholesky>,
    boundary_mode: HeatBoundary,
    /// Rows replaced by the identity in the Dirichlet heat operator.
    dirichlet_fixed: Vec<bool>,
    poisson: Cholesky,
    /// The pinned vertex of every Poisson component (one per component of `L`'s graph).
    pins: Vec<u32>,
    /// Whether the Poisson operator pins `pins` (`false`: shifted by `s I`, nothing pinned).
    pinned: bool,
    /// Component of every vertex in `L`'s graph.
    component: Vec<u32>,
    /// Whether each vertex has a nonzero Laplacian row, or in-face mass (false: no face).
    in_face: Vec<bool>,
    time_step: f64,
}

impl HeatGeodesics {
    /// Precomputes the heat method on the mesh of `geom` with the Laplacian of
    /// `opts.laplacian` (see [`HeatLaplacian`]).
    ///
    /// # Errors
    /// [`Error::HeatInput`] for a time factor that is not positive and finite, or a Poisson
    /// shift that is neither 0 nor in `1e-12..=1e-2` or too small for the mesh;
    /// [`Error::Factorization`] if a factorization fails (not expected for a mesh that
    /// [`Geometry::new`] accepted).
    pub fn new(geom: &Geometry<'_>, opts: &HeatOptions) -> Result<Self, Error> {
        match opts.laplacian {
            HeatLaplacian::Cotan => Self::new_cotan(geom, opts),
            HeatLaplacian::Robust => {
                let idt = robust_intrinsic(
                    geom.positions(),
                    geom.triangles(),
                    &RobustOptions::default(),
                )?;
                Self::from_operators(&idt.heat_operators(), opts)
            }
        }
    }

    /// [`new`](Self::new) with [`HeatLaplacian::Cotan`].
    fn new_cotan(geom: &Geometry<'_>, opts: &HeatOptions) -> Result<Self, Error> {
        let len = geom.edge_lengths();
        let lengths: Vec<[f64; 3]> = geom
            .triangle_halfedges()
            .iter()
            .map(|he| he.map(|h| len[(h >> 1) as usize]))
            .collect();
        let boundary = geom.boundary_vertices();
        let mean_edge_length = mean_edge_length(geom);
        Self::from_operators(
            &HeatOperators {
                triangles: geom.triangles(),
                lengths: &lengths,
                laplacian: geom.cotan_laplacian(),
                mass: geom.vertex_areas(opts.mass),
                boundary,
                mean_edge_length,
            },
            opts,
        )
    }

    /// Precomputes the heat method on given operators (see [`HeatOperators`] for what they
    /// must satisfy); `opts.mass` is not used (the mass is given).
    ///
    /// # Errors
    /// [`Error::HeatInput`] naming what does not fit (sizes, a triangle index out of range,
    /// a negative or non-finite length or mass, a time factor or mean edge length that is
    /// not positive and finite); [`Error::Factorization`] if a factorization fails (e.g. a
    /// Laplacian that is not positive semi-definite).
    pub fn from_operators(ops: &HeatOperators<'_>, opts: &HeatOptions) -> Result<Self, Error> {
        validate(ops, opts)?;
        let n = ops.laplacian.n();
        let time_step = opts.time_factor * ops.mean_edge_length * ops.mean_edge_length;
        let heat_op = SparseMatrix::from_diagonal(ops.mass).add_scaled(time_step, ops.laplacian);
        let (component, n_comp) = matrix_components(ops.laplacian);
        let mut pins = vec![u32::MAX; n_comp];
        for v in (0..n).rev() {
            pins[component[v] as usize] = v as u32;
        }
        // A vertex without mass and Laplacian row has a zero row in M + tL: fix it.
        let in_face: Vec<bool> = (0..n)
            .map(|v| ops.mass[v] > 0.0 || ops.laplacian.row(v).1.iter().any(|&x| x != 0.0))
            .collect();
        let free_rows: Vec<bool> = in_face.iter().map(|&f| !f).collect();
        let heat = Cholesky::new(&heat_op.with_identity_rows(&free_rows))?;
        let has_boundary = ops.boundary.iter().any(|&b| b);
        let boundary_mode = if has_boundary {
            opts.boundary
        } else {
            HeatBoundary::Neumann
        };
        let dirichlet_fixed: Vec<bool> = (0..n).map(|v| free_rows[v] || ops.boundary[v]).collect();
        let heat_dirichlet = match boundary_mode {
            HeatBoundary::Neumann => None,
            _ => Some(Cholesky::new(
                &heat_op.with_identity_rows(&dirichlet_fixed),
            )?),
        };
        let poisson = if opts.poisson_shift > 0.0 {
            let shift = SparseMatrix::from_diagonal(&vec![opts.poisson_shift; n]);
            let shifted = ops
                .laplacian
                .add_scaled(1.0, &shift)
                .with_identity_rows(&free_rows);
            Cholesky::new(&shifted).map_err(|_| Error::HeatInput {
                reason: format!(
                    "Poisson shift {} is too small for this mesh: L + s I is not definite in \
                     floating point (use 0, the exact solve, or a larger shift)",
                    opts.poisson_shift
                ),
            })?
        } else {
            let mut pinned = vec![false; n];
            for &p in &pins {
                pinned[p as usize] = true;
            }
            Cholesky::new(&ops.laplacian.with_identity_rows(&pinned))?
        };
        Ok(Self {
            grads: ops.lengths.iter().map(hat_gradients).collect(),
            triangles: ops.triangles.to_vec(),
            heat,
            heat_dirichlet,
            boundary_mode,
            dirichlet_fixed,
            poisson,
            pins,
            pinned: opts.poisson_shift == 0.0,
            component,
            in_face,
            time_step,
        })
    }

    /// The number of vertices.
    pub fn n_vertices(&self) -> usize {
        self.component.len()
    }

    /// The time step `t = m h²` of the heat flow.
    pub fn time_step(&self) -> f64 {
        self.time_step
    }

    /// The boundary condition in use: the requested one on a mesh with boundary,
    /// [`HeatBoundary::Neumann`] on a closed mesh (where they all coincide).
    pub fn boundary_mode(&self) -> HeatBoundary {
        self.boundary_mode
    }

    /// The geodesic distance from the nearest of `sources` to every vertex (see the type's
    /// conventions: 0 at the sources up to discretization error, `+∞` where no source is in
    /// the component). A source may be repeated.
    ///
    /// # Errors
    /// [`Error::NoSource`] for an empty `sources`, [`Error::SourceOutOfRange`] naming the
    /// first source that is not a vertex.
    pub fn distance(&self, sources: &[VertexId]) -> Result<Vec<f64>, Error> {
        let n = self.n_vertices();
        check_sources(sources, n)?;
        let mut delta = vec![0.0; n];
        for s in sources {
            delta[s.idx()] = 1.0;
        }
        let u = self.heat_flow(&delta);
        let mut rhs = self.divergence_of_unit_gradient(&u);
        if self.pinned {
            for &p in &self.pins {
                rhs[p as usize] = 0.0;
            }
        }
        self.poisson.solve_in_place(&mut rhs);
        Ok(self.shift_to_sources(rhs, &delta))
    }

    /// The heat `u` after one backward Euler step of length t from `delta`, with the
    /// boundary condition of `self.boundary_mode`.
    fn heat_flow(&self, delta: &[f64]) -> Vec<f64> {
        let mut u = self.heat.solve(delta);
        let Some(dirichlet) = &self.heat_dirichlet else {
            return u;
        };
        let mut ud: Vec<f64> = delta
            .iter()
            .zip(&self.dirichlet_fixed)
            .map(|(&d, &fixed)| if fixed { 0.0 } else { d })
            .collect();
        dirichlet.solve_in_place(&mut ud);
        match self.boundary_mode {
            HeatBoundary::Average => {
                for (a, d) in u.iter_mut().zip(&ud) {
                    *a = 0.5 * (*a + d);
                }
            }
            HeatBoundary::Dirichlet => {
                // Components where the Dirichlet heat vanishes (every source on the
                // boundary) keep the Neumann heat.
                let mut live = vec![false; self.pins.len()];
                for (v, d) in ud.iter().enumerate() {
                    live[self.component[v] as usize] |= *d != 0.0;
                }
                for (v, a) in u.iter_mut().enumerate() {
                    if live[self.component[v] as usize] {
                        *a = ud[v];
                    }
                }
            }
            HeatBoundary::Neumann => {}
        }
        u
    }

    /// The right-hand side `b_i = Σ_f A_f ∇φ_i · X_f` of the Poisson equation `L φ = b`
    /// (minus the integrated divergence of X), with `X = −∇u / |∇u|` per face.
    fn divergence_of_unit_gradient(&self, u: &[f64]) -> Vec<f64> {
        let mut b = vec![0.0; u.len()];
        for (t, g) in self.triangles.iter().zip(&self.grads) {
            let (u0, u1, u2) = (u[t[0] as usize], u[t[1] as usize], u[t[2] as usize]);
            let gx = u0 * g[0][0] + u1 * g[1][0] + u2 * g[2][0];
            let gy = u0 * g[0][1] + u1 * g[1][1] + u2 * g[2][1];
            // Rescale first: heat far from the sources may be near underflow.
            let s = gx.abs().max(gy.abs());
            if !(s > 0.0 && s.is_finite()) {
                continue;
            }
            let (gx, gy) = (gx / s, gy / s);
            let r = -1.0 / (gx * gx + gy * gy).sqrt();
            let (xx, xy) = (gx * r, gy * r);
            for k in 0..3 {
                b[t[k] as usize] += g[k][0] * xx + g[k][1] * xy;
            }
        }
        b
    }

    /// Shifts each component holding a source so that its minimum is 0; `+∞` elsewhere.
    fn shift_to_sources(&self, mut phi: Vec<f64>, delta: &[f64]) -> Vec<f64> {
        let n_comp = self.pins.len();
        let mut has_source = vec![false; n_comp];
        let mut min = vec![f64::INFINITY; n_comp];
        for v in 0..phi.len() {
            let c = self.component[v] as usize;
            has_source[c] |= delta[v] != 0.0;
            min[c] = min[c].min(phi[v]);
        }
        for (v, x) in phi.iter_mut().enumerate() {
            let c = self.component[v] as usize;
            *x = if !self.in_face[v] && delta[v] != 0.0 {
                0.0
            } else if has_source[c] && self.in_face[v] {
                *x - min[c]
            } else {
                f64::INFINITY
            };
        }
        phi
    }
}

/// The mean length of the edges of the geometry's space: its pairs of vertices joined by a
/// triangle side, each once (libigl's `avg_edge_length` on the file in the file space), so
/// that the sides the half-edge build cut into several edges (a face wound against its
/// neighbours, a non-manifold edge) count once. These pairs are the off-diagonal pattern of
/// the cotangent Laplacian; where it merged no edges they are the mesh's edges.
fn mean_edge_length(geom: &Geometry<'_>) -> f64 {
    let l = geom.cotan_laplacian();
    let len = geom.edge_lengths();
    if l.nnz() == l.n() + 2 * len.len() {
        return if len.is_empty() {
            0.0
        } else {
            len.iter().sum::<f64>() / len.len() as f64
        };
    }
    let p = geom.positions();
    let (mut sum, mut count) = (0.0, 0usize);
    for i in 0..l.n() {
        for &j in l.row(i).0.iter().filter(|&&j| j as usize > i) {
            sum += crate::geometry::norm(crate::geometry::sub(p[j as usize], p[i]));
            count += 1;
        }
    }
    if count == 0 { 0.0 } else { sum / count as f64 }
}

/// [`HeatGeodesics::new`] followed by one [`distance`](HeatGeodesics::distance) query.
///
/// ```
/// use egregium_core::VertexId;
/// use egregium_geom::{HeatOptions, TriangleMesh, heat_distances};
///
/// // A flat 20 × 20 grid of unit squares: distances from a corner are Euclidean.
/// let (n, p) = (20u32, |i: u32, j: u32| [f64::from(i), f64::from(j), 0.0]);
/// let positions = (0..=n).flat_map(|j| (0..=n).map(move |i| p(i, j))).collect();
/// let id = |i: u32, j: u32| j * (n + 1) + i;
/// let mut quads = Vec::new();
/// for j in 0..n {
///     for i in 0..n {
///         quads.push([id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)]);
///     }
/// }
/// let soup = egregium_core::PolygonSoup::from_polygons(positions, &quads);
/// let tm = TriangleMesh::from_soup(&soup)?;
/// let d = heat_distances(&tm.geometry()?, &[VertexId(0)], &HeatOptions::default())?;
/// let far = d[id(n, n) as usize];
/// let exact = 20.0 * 2f64.sqrt();
/// assert!((far - exact).abs() < 0.05 * exact, "{far} vs {exact}");
/// # Ok::<(), egregium_geom::Error>(())
/// ```
///
/// # Errors
/// Those of both.
pub fn heat_distances(
    geom: &Geometry<'_>,
    sources: &[VertexId],
    opts: &HeatOptions,
) -> Result<Vec<f64>, Error> {
    check_sources(sources, geom.n_vertices())?;
    HeatGeodesics::new(geom, opts)?.distance(sources)
}

fn validate(ops: &HeatOperators<'_>, opts: &HeatOptions) -> Result<(), Error> {
    let bad = |reason: String| Err(Error::HeatInput { reason });
    let n = ops.laplacian.n();
    if !(opts.time_factor > 0.0 && opts.time_factor.is_finite()) {
        return bad(format!(
            "time factor {} is not a positive finite number",
            opts.time_factor
        ));
    }
    let s = opts.poisson_shift;
    if !(s == 0.0 || (1e-12..=1e-2).contains(&s)) {
        return bad(format!(
            "Poisson shift {} is neither 0 nor in 1e-12..=1e-2",
            opts.poisson_shift
        ));
    }
    if ops.mass.len() != n || ops.boundary.len() != n {
        return bad(format!(
            "{} masses and {} boundary flags for a {n}×{n} Laplacian",
            ops.mass.len(),
            ops.boundary.len()
        ));
    }
    if ops.lengths.len() != ops.triangles.len() {
        return bad(format!(
            "{} length triples for {} triangles",
            ops.lengths.len(),
            ops.triangles.len()
        ));
    }
    if let Some(f) = ops
        .triangles
        .iter()
        .position(|t| t.iter().any(|&v| v as usize >= n))
    {
        return bad(format!("triangle {f} has a corner out of range (n = {n})"));
    }
    if let Some(f) = ops
        .lengths
        .iter()
        .position(|l| l.iter().any(|x| !(x.is_finite() && *x >= 0.0)))
    {
        return bad(format!(
            "triangle {f} has a negative or non-finite edge length"
        ));
    }
    if let Some(v) = ops.mass.iter().position(|m| !(m.is_finite() && *m >= 0.0)) {
        return bad(format!("vertex {v} has a negative or non-finite mass"));
    }
    let h = ops.mean_edge_length;
    let h_ok = h > 0.0 && h.is_finite();
    if !(ops.triangles.is_empty() || h_ok) {
        return bad(format!(
            "mean edge length {h} is not a positive finite number"
        ));
    }
    Ok(())
}

/// `A ∇φ_k = ½ J e_k` for the hat function of each corner `k` of a triangle with edge
/// lengths `l` (`l[k]` from corner `k` to `k+1`), laid out counter-clockwise in its own
/// plane: `e_k` is the edge opposite corner `k` and `J` the quarter turn. Zero for a
/// degenerate triangle (see [`Geometry`]'s criterion, here on the layout's height).
fn hat_gradients(l: &[f64; 3]) -> [[f64; 2]; 3] {
    let (a, b, c) = (l[0], l[1], l[2]); // |p0p1|, |p1p2|, |p2p0|
    let twice_area = 2.0 * heron(a, b, c);
    // Written so that a NaN area (lengths that are not a triangle) also counts as degenerate.
    let proper = twice_area > DEGENERATE_REL * a * c;
    if !proper || a == 0.0 {
        return [[0.0; 2]; 3];
    }
    // p0 = (0, 0), p1 = (a, 0), p2 = (x, y) with y > 0.
    let x = (a * a + c * c - b * b) / (2.0 * a);
    let y = twice_area / a;
    let p = [[0.0, 0.0], [a, 0.0], [x, y]];
    let mut g = [[0.0; 2]; 3];
    for (k, gk) in g.iter_mut().enumerate() {
        let (s, t) = (p[(k + 1) % 3], p[(k + 2) % 3]);
        let e = [t[0] - s[0], t[1] - s[1]];
        *gk = [-0.5 * e[1], 0.5 * e[0]];
    }
    g
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hat_gradients_of_a_right_triangle() {
        // p0 = (0,0), p1 = (3,0), p2 = (0,4): A = 6, ∇φ0 = (−1/3, −1/4), ∇φ2 = (0, 1/4).
        let g = hat_gradients(&[3.0, 5.0, 4.0]);
        let want = [[-2.0, -1.5], [2.0, 0.0], [0.0, 1.5]];
        for k in 0..3 {
            for d in 0..2 {
                assert!((g[k][d] - want[k][d]).abs() < 1e-14, "{g:?}");
            }
        }
        assert_eq!(hat_gradients(&[1.0, 2.0, 1.0]), [[0.0; 2]; 3]);
        assert_eq!(hat_gradients(&[1.0, 5.0, 1.0]), [[0.0; 2]; 3]);
        assert_eq!(hat_gradients(&[0.0, 0.0, 0.0]), [[0.0; 2]; 3]);
        assert!((heron(3.0, 4.0, 5.0) - 6.0).abs() < 1e-14);
    }
}
