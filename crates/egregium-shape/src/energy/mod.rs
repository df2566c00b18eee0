//! Deformation energies between a reference and a deformed embedding of one triangle mesh
//! (issue 4 point 6; Laga et al., *3D Shape Analysis*, §2.2.3–2.2.4): how much a
//! deformation bends and how much it stretches, per element and in total.
//!
//! Every density compares the deformed mesh with the reference *in the reference's
//! measure*: integrals are over reference areas, tensors are pulled back to the reference
//! triangle. Writing `D̃ = [x̃₁−x̃₀, x̃₂−x̃₀] = Q R` for a reference triangle's edges (`Q`
//! orthonormal, `R` upper triangular) and `D` for the deformed ones:
//!
//! **Stretching** (per face `f`, reference area `Ã_f`), from the Cauchy–Green tensor
//! `G = R⁻ᵀ DᵀD R⁻¹ = FᵀF` (`F = D R⁻¹`, the deformation gradient; eigenvalues `λ₁ ≥ λ₂`
//! are the squared principal stretches):
//! - `membrane = Ã_f W(G)`, `W = μ/2 tr G + λ/4 det G − (μ/2 + λ/4) ln det G − μ − λ/4`
//!   (Heeren et al. 2014 after Wirth et al. 2011): 0 at `G = I`, ≥ 0, `+∞` as `det G → 0`
//!   (compression is penalised without bound);
//! - the split of the metric change after Jermyn et al. 2012, on the Hencky strain
//!   `½ ln G`: `area = Ã_f (ln(A_f/Ã_f))²` from its trace `½ ln det G = ln(A_f/Ã_f)`, and
//!   `shape = Ã_f ‖dev ½ ln G‖²_F = Ã_f (ln(λ₁/λ₂))²/8` from its trace-free part
//!   (`½ ln(G/√det G)`), which is 0 for every conformal (angle-preserving) change;
//! - `metric = Ã_f ‖G − I‖²_F`, the first-fundamental-form difference.
//!
//! **Bending**:
//! - `bending_shell = Σ_e (θ_e − θ̃_e)² |ẽ|² / Ã_e`, `Ã_e = ⅓(Ã₁ + Ã₂)` of the edge's two
//!   reference faces (discrete shells, Grinspun et al. 2003, Heeren et al.), over interior
//!   edges only: **boundary edges have no dihedral angle and contribute nothing**, nor do
//!   edges of a degenerate face (counted in [`EnergyCounts::skipped_edges`]);
//! - `bending_mean = Σ_v (H_v − H̃_v)² Ã_v`, the Willmore difference `∫ (H − H̃)² dÃ` with
//!   the cotangent mean curvature and the reference mixed Voronoi areas, over interior
//!   vertices only (at boundary vertices `½M⁻¹Lx` is not a curvature);
//! - `bending_shape_operator = Σ_f Ã_f tr((Ĩ⁻¹(II − ĨI))²)`, the squared change of the
//!   second fundamental form (from the variation of the area-weighted vertex normals over
//!   each face) measured in the reference metric: the Frobenius norm of the shape-operator
//!   difference `S − S̃` where the metric changes little.
//!
//! Under rigid motions every energy is 0; under a uniform scaling by `s` the bending of
//! discrete shells is 0 (angles are kept) while `G = s² I`. A **degenerate reference
//! face** (see [`Geometry`]'s definition) has no reference frame: its stretching and
//! shape-operator densities are NaN, it is left out of the totals and counted in
//! [`EnergyCounts::degenerate_faces`]. A deformed face collapsed to zero area has
//! `membrane = +∞` (the compression penalty), which the totals keep.
//!
//! Edge- and vertex-based bending is given to the faces for per-face output: each edge
//! term half to each of its two faces, each vertex term to the vertex's faces in proportion
//! to their reference areas. Both rules keep the totals.

mod bending;
mod frame;
mod stretching;

use crate::error::Error;
pub use crate::error::Which;

use egregium_core::PolygonSoup;
use egregium_geom::{Geometry, NormalWeighting, TriangleMesh};

use frame::{Frame, edges};

/// The moduli of the membrane energy `W(G)` (Lamé-like constants of Wirth et al.'s
/// hyperelastic membrane; the other energies have no parameter).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct EnergyOptions {
    /// Weight `μ` of the length change (`tr G`). Finite, ≥ 0. Default 1.
    pub mu: f64,
    /// Weight `λ` of the area change (`det G`). Finite, ≥ 0. Default 1.
    pub lambda: f64,
}

impl Default for EnergyOptions {
    fn default() -> Self {
        Self {
            mu: 1.0,
            lambda: 1.0,
        }
    }
}

/// The energies of one face. The integrated fields (`membrane` … `bending_shape_operator`)
/// sum to the [`EnergyTotals`]; the pointwise ones describe the face's strain. NaN where the
/// module documentation says the face has no value (degenerate reference face).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct FaceEnergy {
    /// Area `Ã_f` of the reference face.
    pub reference_area: f64,
    /// Area `A_f` of the deformed face.
    pub deformed_area: f64,
    /// `tr G` (2 when rigid).
    pub trace_g: f64,
    /// `det G = (A_f/Ã_f)²` (1 when area-preserving).
    pub det_g: f64,
    /// The area part of the strain, `ln(A_f/Ã_f) = ½ ln det G`.
    pub log_area_ratio: f64,
    /// The shape part of the strain, `‖dev ½ ln G‖_F = |ln(λ₁/λ₂)| / (2√2)`.
    pub shape_strain: f64,
    /// `Ã_f W(G)`.
    pub membrane: f64,
    /// `Ã_f (ln(A_f/Ã_f))²`.
    pub area: f64,
    /// `Ã_f ‖dev ½ ln G‖²_F`.
    pub shape: f64,
    /// `Ã_f ‖G − I‖²_F`.
    pub metric: f64,
    /// The face's share of the discrete-shell bending (half of each adjacent edge's term).
    pub bending_shell: f64,
    /// The face's share of the Willmore difference (area-proportional share of its
    /// vertices' terms).
    pub bending_mean: f64,
    /// `Ã_f tr((Ĩ⁻¹(II − ĨI))²)`.
    pub bending_shape_operator: f64,
}

/// The total energies (sums over the elements that have a value; see the module docs).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct EnergyTotals {
    /// Discrete-shell bending `Σ_e (θ_e − θ̃_e)² |ẽ|² / Ã_e` (dimensionless).
    pub bending_shell: f64,
    /// Willmore difference `Σ_v (H_v − H̃_v)² Ã_v` (dimensionless).
    pub bending_mean: f64,
    /// Shape-operator difference `Σ_f Ã_f tr((Ĩ⁻¹(II − ĨI))²)` (dimensionless).
    pub bending_shape_operator: f64,
    /// Membrane energy `Σ_f Ã_f W(G_f)` (area units).
    pub membrane: f64,
    /// Area part `Σ_f Ã_f (ln(A_f/Ã_f))²` (area units).
    pub area: f64,
    /// Shape part `Σ_f Ã_f ‖dev ½ ln G_f‖²_F` (area units).
    pub shape: f64,
    /// First-fundamental-form difference `Σ_f Ã_f ‖G_f − I‖²_F` (area units).
    pub metric: f64,
    /// Total reference area.
    pub reference_area: f64,
    /// Total deformed area.
    pub deformed_area: f64,
}

/// What took part in the energies and what was left out.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct EnergyCounts {
    /// Triangles compared.
    pub faces: usize,
    /// Degenerate reference triangles (no stretching or shape-operator value).
    pub degenerate_faces: usize,
    /// Non-degenerate triangles without a shape-operator value (a corner without a normal
    /// in either mesh).
    pub faces_without_normals: usize,
    /// Interior edges with a discrete-shell term.
    pub interior_edges: usize,
    /// Boundary edges (no dihedral angle, no term).
    pub boundary_edges: usize,
    /// Interior edges without a term (a degenerate face on either side, in either mesh).
    pub skipped_edges: usize,
    /// Interior vertices with a Willmore term.
    pub interior_vertices: usize,
    /// Interior vertices without one (no mean curvature in either mesh).
    pub skipped_vertices: usize,
}

/// The energies of a deformation of a triangle mesh, per element.
#[derive(Clone, Debug, PartialEq)]
pub struct MeshEnergies {
    /// Per mesh face.
    pub faces: Vec<FaceEnergy>,
    /// Discrete-shell term per mesh edge (NaN on boundary and skipped edges).
    pub edge_shell: Vec<f64>,
    /// Willmore term per mesh vertex (NaN on boundary, isolated and skipped vertices).
    pub vertex_mean: Vec<f64>,
    /// The totals.
    pub totals: EnergyTotals,
    /// What took part.
    pub counts: EnergyCounts,
}

/// The energies of a deformation between two polygon soups, per soup face.
#[derive(Clone, Debug, PartialEq)]
pub struct SoupEnergies {
    /// Per soup face, in file order: the sums of the integrated fields of its fan
    /// triangles, and for the pointwise fields their reference-area-weighted means
    /// (`trace_g`, `det_g`), `ln(ΣA/ΣÃ)` and `√(shape / ΣÃ)` (over its non-degenerate
    /// triangles; exact for a triangle). All NaN for a face the mesh build dropped.
    pub faces: Vec<FaceEnergy>,
    /// The totals.
    pub totals: EnergyTotals,
    /// What took part (triangles of the fan triangulation).
    pub counts: EnergyCounts,
    /// Soup faces that the half-edge build dropped (e.g. repeated corners): no energy.
    pub dropped_faces: usize,
}

/// The energies of the deformation that takes `reference` to `deformed`: two embeddings of
/// one triangle mesh (the same triangles, corner for corner).
///
/// Vertex terms and normals are per fan: whatever the geometries' [`VertexSpace`], the
/// energies are computed on the half-edge mesh's vertices ([`Geometry::split`]), so each
/// fan of a non-manifold vertex is a sheet of its own (with its own normal, boundary and
/// mean curvature) and [`MeshEnergies::vertex_mean`] has one entry per mesh vertex.
///
/// [`VertexSpace`]: egregium_geom::VertexSpace
///
/// Cost: linear in the mesh size (a few passes over faces, edges and vertices, and the
/// cotangent Laplacians of both meshes for the mean curvature).
///
/// # Errors
/// [`Error::InvalidOption`] for a negative or non-finite modulus;
/// [`Error::FaceCount`] or [`Error::Connectivity`] naming the first triangle
/// whose corners differ.
pub fn mesh_energies(
    reference: &Geometry<'_>,
    deformed: &Geometry<'_>,
    opts: &EnergyOptions,
) -> Result<MeshEnergies, Error> {
    check_options(opts)?;
    let (tr, td) = (reference.triangles(), deformed.triangles());
    if tr.len() != td.len() {
        return Err(Error::FaceCount {
            reference: tr.len(),
            deformed: td.len(),
        });
    }
    if let Some(f) = (0..tr.len()).find(|&f| tr[f] != td[f]) {
        return Err(Error::Connectivity {
            face: f,
            reference: tr[f].to_vec(),
            deformed: td[f].to_vec(),
        });
    }
    // Per fan (see above); a no-op where nothing was split.
    let (reference, deformed) = (reference.split(), deformed.split());
    let edge_shell = bending::shell_edges(reference, deformed);
    let vertex_mean = bending::mean_vertices(reference, deformed);
    let mut faces = face_energies(reference, deformed, opts);
    distribute_bending(reference, &edge_shell, &vertex_mean, &mut faces);
    let (totals, counts) = totals_and_counts(reference, &faces, &edge_shell, &vertex_mean);
    Ok(MeshEnergies {
        faces,
        edge_shell,
        vertex_mean,
        totals,
        counts,
    })
}

/// The energies of the deformation that takes the soup `reference` to `deformed` (same
/// polygons, corner for corner; positions differ). Polygons are fan-triangulated from their
/// first corner and the triangles' energies summed back per polygon (see
/// [`SoupEnergies::faces`]); non-manifold input is handled as
/// [`TriangleMesh::from_soup`] documents.
///
/// # Errors
/// [`Error::VertexCount`], [`Error::FaceCount`], [`Error::Connectivity`]
/// (naming the first differing face) when the soups are not in correspondence;
/// [`Error::Geometry`] naming the mesh for a malformed soup or a non-finite coordinate, or
/// one beyond ±[`egregium_geom::MAX_COORDINATE`], on a face's vertex;
/// [`Error::InvalidOption`].
pub fn energies(
    reference: &PolygonSoup,
    deformed: &PolygonSoup,
    opts: &EnergyOptions,
) -> Result<SoupEnergies, Error> {
    check_correspondence(reference, deformed)?;
    let geom_err = |which| move |source| Error::Geometry { which, source };
    let tm = TriangleMesh::from_soup(reference).map_err(geom_err(Which::Reference))?;
    let g_ref = tm.geometry().map_err(geom_err(Which::Reference))?;
    let g_def = Geometry::new(&tm, &deformed.positions).map_err(geom_err(Which::Deformed))?;
    let m = mesh_energies(&g_ref, &g_def, opts)?;
    let polygon_of = |f: usize| tm.polygon_of(egregium_core::FaceId(f as u32));
    let mut acc = vec![Acc::default(); reference.n_faces()];
    for (f, e) in m.faces.iter().enumerate() {
        acc[polygon_of(f)].add(e);
    }
    let dropped_faces = acc.iter().filter(|a| a.triangles == 0).count();
    Ok(SoupEnergies {
        faces: acc.iter().map(Acc::finish).collect(),
        totals: m.totals,
        counts: m.counts,
        dropped_faces,
    })
}

fn check_options(opts: &EnergyOptions) -> Result<(), Error> {
    for (option, value) in [("mu", opts.mu), ("lambda", opts.lambda)] {
        if !(value.is_finite() && value >= 0.0) {
            return Err(Error::InvalidOption {
                option,
                value,
                requirement: "finite and ≥ 0",
            });
        }
    }
    Ok(())
}

/// Same vertex count, same polygons; both soups well formed.
fn check_correspondence(r: &PolygonSoup, d: &PolygonSoup) -> Result<(), Error> {
    for (which, s) in [(Which::Reference, r), (Which::Deformed, d)] {
        s.validate().map_err(|e| Error::Geometry {
            which,
            source: egregium_geom::Error::Mesh(e),
        })?;
    }
    if r.n_vertices() != d.n_vertices() {
        return Err(Error::VertexCount {
            reference: r.n_vertices(),
            deformed: d.n_vertices(),
        });
    }
    if r.n_faces() != d.n_faces() {
        return Err(Error::FaceCount {
            reference: r.n_faces(),
            deformed: d.n_faces(),
        });
    }
    match (0..r.n_faces()).find(|&f| r.polygon(f) != d.polygon(f)) {
        Some(face) => Err(Error::Connectivity {
            face,
            reference: r.polygon(face).to_vec(),
            deformed: d.polygon(face).to_vec(),
        }),
        None => Ok(()),
    }
}

/// Stretching and shape-operator densities of every face (bending shares still 0).
fn face_energies(
    reference: &Geometry<'_>,
    deformed: &Geometry<'_>,
    opts: &EnergyOptions,
) -> Vec<FaceEnergy> {
    let (pr, pd) = (reference.positions(), deformed.positions());
    let nr = &reference.vertex_normals(NormalWeighting::Area).normals;
    let nd = &deformed.vertex_normals(NormalWeighting::Area).normals;
    let (ar, ad) = (reference.face_areas(), deformed.face_areas());
    let degenerate = reference.face_normals();
    reference
        .triangles()
        .iter()
        .enumerate()
        .map(|(f, &t)| {
            let (r1, r2) = edges(pr, t);
            let frame = (degenerate[f] != [0.0; 3])
                .then(|| Frame::new(r1, r2))
                .flatten();
            let Some(frame) = frame else {
                return FaceEnergy::undefined(ar[f], ad[f]);
            };
            let (d1, d2) = edges(pd, t);
            let s = stretching::strain(&frame, d1, d2, opts.mu, opts.lambda);
            let corners = |n: &[[f64; 3]]| t.map(|v| n[v as usize]);
            let so = bending::shape_operator_density(
                &frame,
                ([r1, r2], corners(nr)),
                ([d1, d2], corners(nd)),
            );
            let a = ar[f];
            FaceEnergy {
                reference_area: a,
                deformed_area: ad[f],
                trace_g: s.trace_g,
                det_g: s.det_g,
                log_area_ratio: s.log_area_ratio,
                shape_strain: s.shape_strain,
                membrane: a * s.membrane,
                area: a * s.log_area_ratio.powi(2),
                shape: a * s.shape_strain.powi(2),
                metric: a * s.metric,
                bending_shell: 0.0,
                bending_mean: 0.0,
                bending_shape_operator: a * so,
            }
        })
        .collect()
}

impl FaceEnergy {
    /// A face without a reference frame: only its areas are known.
    fn undefined(reference_area: f64, deformed_area: f64) -> Self {
        let nan = f64::NAN;
        Self {
            reference_area,
            deformed_area,
            trace_g: nan,
            det_g: nan,
            log_area_ratio: nan,
            shape_strain: nan,
            membrane: nan,
            area: nan,
            shape: nan,
            metric: nan,
            bending_shell: 0.0,
            bending_mean: 0.0,
            bending_shape_operator: nan,
        }
    }
}

/// Gives each edge term half to each of its faces, each vertex term to its faces in
/// proportion to their reference areas.
fn distribute_bending(
    reference: &Geometry<'_>,
    edge_shell: &[f64],
    vertex_mean: &[f64],
    faces: &mut [FaceEnergy],
) {
    let mesh = reference.mesh();
    for (e, &w) in edge_shell.iter().enumerate() {
        if w.is_nan() {
            continue;
        }
        for h in mesh.edge_halfedges(egregium_core::EdgeId(e as u32)) {
            if let Some(f) = mesh.face(h) {
                faces[f.idx()].bending_shell += 0.5 * w;
            }
        }
    }
    let tri = reference.triangles();
    let area = reference.face_areas();
    let mut around = vec![0.0; vertex_mean.len()];
    for (t, a) in tri.iter().zip(area) {
        for &v in t {
            around[v as usize] += a;
        }
    }
    for ((t, a), face) in tri.iter().zip(area).zip(faces.iter_mut()) {
        for &v in t {
            let (w, s) = (vertex_mean[v as usize], around[v as usize]);
            if !w.is_nan() && s > 0.0 {
                face.bending_mean += w * a / s;
            }
        }
    }
}

/// Sums over the elements with a value (NaN left out, `+∞` kept) and the counts, in one
/// pass over the faces, one over the edges and one over the vertices (BENCHMARKS.md: 1.7 %
/// fewer instructions than a pass per sum, the same sums bit for bit).
fn totals_and_counts(
    reference: &Geometry<'_>,
    faces: &[FaceEnergy],
    edge_shell: &[f64],
    vertex_mean: &[f64],
) -> (EnergyTotals, EnergyCounts) {
    let mesh = reference.mesh();
    // Default starts the sums at +0 (`Sum` starts at −0, printed "-0.0" for an empty sum).
    let mut totals = EnergyTotals::default();
    let (mut degenerate_faces, mut faces_without_normals) = (0, 0);
    for f in faces {
        totals.add_face(f);
        if f.trace_g.is_nan() {
            degenerate_faces += 1;
        } else if f.bending_shape_operator.is_nan() {
            faces_without_normals += 1;
        }
    }
    let edges = Terms::sum(edge_shell, |e| {
        mesh.is_boundary_edge(egregium_core::EdgeId(e as u32))
    });
    let vertices = Terms::sum(vertex_mean, |v| {
        let v = egregium_core::VertexId(v as u32);
        mesh.is_isolated(v) || mesh.is_boundary_vertex(v)
    });
    totals.bending_shell = edges.sum;
    totals.bending_mean = vertices.sum;
    let counts = EnergyCounts {
        faces: faces.len(),
        degenerate_faces,
        faces_without_normals,
        interior_edges: edges.defined,
        boundary_edges: edges.excused,
        skipped_edges: edges.skipped(),
        interior_vertices: vertices.defined,
        skipped_vertices: vertices.skipped(),
    };
    (totals, counts)
}

/// `s += x` unless `x` is NaN: sums leave out the elements without a value.
fn add_defined(s: &mut f64, x: f64) {
    if !x.is_nan() {
        *s += x;
    }
}

impl EnergyTotals {
    /// Adds a face's integrated fields and areas (not the bending of edges and vertices).
    fn add_face(&mut self, f: &FaceEnergy) {
        add_defined(&mut self.bending_shape_operator, f.bending_shape_operator);
        add_defined(&mut self.membrane, f.membrane);
        add_defined(&mut self.area, f.area);
        add_defined(&mut self.shape, f.shape);
        add_defined(&mut self.metric, f.metric);
        add_defined(&mut self.reference_area, f.reference_area);
        add_defined(&mut self.deformed_area, f.deformed_area);
    }
}

/// The per-edge or per-vertex bending terms summed, with the counts of those with a value,
/// those without one by definition (boundary, isolated) and the rest.
struct Terms {
    sum: f64,
    len: usize,
    defined: usize,
    excused: usize,
}

impl Terms {
    /// Sums the defined terms in order and sorts the undefined ones by `excused(index)`
    /// (only those: a boundary or isolated element never has a term).
    fn sum(terms: &[f64], excused: impl Fn(usize) -> bool) -> Self {
        let mut t = Terms {
            sum: 0.0,
            len: terms.len(),
            defined: 0,
            excused: 0,
        };
        for (i, &x) in terms.iter().enumerate() {
            if !x.is_nan() {
                t.sum += x;
                t.defined += 1;
            } else if excused(i) {
                t.excused += 1;
            }
        }
        t
    }

    /// Undefined terms of elements that should have one (a degenerate neighbour, no
    /// curvature).
    fn skipped(&self) -> usize {
        self.len - self.defined - self.excused
    }
}

/// A soup face's sums over its fan triangles.
#[derive(Clone, Copy, Debug, Default)]
struct Acc {
    triangles: usize,
    /// Areas and integrated fields of every triangle, NaN left out, the bending shares
    /// included.
    sums: EnergyTotals,
    /// The areas over the triangles with a strain (non-degenerate reference).
    ref_strained: f64,
    def_strained: f64,
    trace_ref: f64,
    det_ref: f64,
}

impl Acc {
    fn add(&mut self, e: &FaceEnergy) {
        self.triangles += 1;
        self.sums.add_face(e);
        add_defined(&mut self.sums.bending_shell, e.bending_shell);
        add_defined(&mut self.sums.bending_mean, e.bending_mean);
        if !e.trace_g.is_nan() {
            self.ref_strained += e.reference_area;
            self.def_strained += e.deformed_area;
            self.trace_ref += e.reference_area * e.trace_g;
            self.det_ref += e.reference_area * e.det_g;
        }
    }

    fn finish(&self) -> FaceEnergy {
        let nan = f64::NAN;
        if self.triangles == 0 {
            return FaceEnergy::undefined(nan, nan);
        }
        // Without a strained triangle the strain fields are undefined.
        let strained = self.ref_strained > 0.0;
        let or_nan = |x: f64| if strained { x } else { nan };
        let w = self.ref_strained;
        let t = &self.sums;
        FaceEnergy {
            reference_area: t.reference_area,
            deformed_area: t.deformed_area,
            trace_g: or_nan(self.trace_ref / w),
            det_g: or_nan(self.det_ref / w),
            log_area_ratio: or_nan((self.def_strained / w).ln()),
            shape_strain: or_nan((t.shape / w).sqrt()),
            membrane: or_nan(t.membrane),
            area: or_nan(t.area),
            shape: or_nan(t.shape),
            metric: or_nan(t.metric),
            bending_shell: t.bending_shell,
            bending_mean: t.bending_mean,
            bending_shape_operator: or_nan(t.bending_shape_operator),
        }
    }
}
