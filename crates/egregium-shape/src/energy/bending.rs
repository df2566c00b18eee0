//! Bending between two embeddings of one triangle mesh: the discrete shell energy on the
//! edges, the mean-curvature (Willmore) difference on the vertices and the shape-operator
//! difference on the faces.

use egregium_geom::{Geometry, curvatures};

use super::frame::{Frame, Sym2};

/// Per-edge discrete-shell terms `(θ_e − θ̃_e)² |ẽ|² / Ã_e`, `Ã_e = (Ã₁ + Ã₂) / 3` (reference
/// face areas): NaN where the edge has no dihedral angle in either mesh (boundary edges,
/// edges of a degenerate face).
///
/// The weight is Grinspun et al.'s `|ẽ| / h̃_e` with `h̃_e` a sixth of the sum of the two
/// triangles' heights over `ẽ` (`h̃_e = 2(Ã₁+Ã₂)/(6|ẽ|)`), as in Heeren et al.'s discrete
/// shells. Dihedral angles are [`Geometry::dihedral_angles`] (signed, in `(−π, π]`); their
/// plain difference is used (no wrapping), so folding a face through flat counts fully.
pub(crate) fn shell_edges(reference: &Geometry<'_>, deformed: &Geometry<'_>) -> Vec<f64> {
    let mesh = reference.mesh();
    let (t_ref, t_def) = (reference.dihedral_angles(), deformed.dihedral_angles());
    let (len, area) = (reference.edge_lengths(), reference.face_areas());
    mesh.edges()
        .map(|e| {
            let i = e.idx();
            let [h, t] = mesh.edge_halfedges(e);
            let (Some(a), Some(b), Some(f1), Some(f2)) =
                (t_ref[i], t_def[i], mesh.face(h), mesh.face(t))
            else {
                return f64::NAN;
            };
            let a_e = (area[f1.idx()] + area[f2.idx()]) / 3.0;
            (b - a).powi(2) * len[i] * len[i] / a_e
        })
        .collect()
}

/// Per-vertex Willmore-difference terms `(H_v − H̃_v)² Ã_v`, `H` the pointwise mean curvature
/// of [`egregium_geom::curvatures`] (cotangent Laplacian, mixed Voronoi area) and `Ã_v` the
/// reference vertex's mixed Voronoi area. NaN, and left out of the total, at boundary
/// vertices (there `½ M⁻¹ L x` carries the boundary's conormal, not curvature) and where
/// either mesh has no mean curvature (isolated vertices, zero area, no normal).
pub(crate) fn mean_vertices(reference: &Geometry<'_>, deformed: &Geometry<'_>) -> Vec<f64> {
    let mesh = reference.mesh();
    let (c_ref, c_def) = (curvatures(reference), curvatures(deformed));
    mesh.vertices()
        .map(|v| {
            let i = v.idx();
            if mesh.is_isolated(v) || mesh.is_boundary_vertex(v) {
                return f64::NAN;
            }
            // NaN curvature propagates: the vertex is left out.
            (c_def.mean[i] - c_ref.mean[i]).powi(2) * c_ref.area[i]
        })
        .collect()
}

/// The shape-operator difference density of one face, per unit reference area:
/// `‖R⁻ᵀ (II − ĨI) R⁻¹‖²_F = tr((Ĩ⁻¹ (II − ĨI))²)`, the squared norm of the change of the
/// second fundamental form measured in the reference metric.
///
/// `II` is the face's second fundamental form on its edge basis from the variation of the
/// unit vertex normals, `II_ab = ½(e_a · δn_b + e_b · δn_a)` with `δn_k = n_k − n₀` (exact
/// for a sphere with outward normals, where it is `I / r`: positive, the sign of H > 0).
/// `e`/`n` are the edges and vertex normals of one mesh, `frame` the reference face's.
pub(crate) fn shape_operator_density(
    frame: &Frame,
    reference: ([[f64; 3]; 2], [[f64; 3]; 3]),
    deformed: ([[f64; 3]; 2], [[f64; 3]; 3]),
) -> f64 {
    let second = |(e, n): ([[f64; 3]; 2], [[f64; 3]; 3])| {
        let dn = |k: usize| [n[k][0] - n[0][0], n[k][1] - n[0][1], n[k][2] - n[0][2]];
        Sym2::sym_product(e[0], e[1], dn(1), dn(2))
    };
    frame
        .pull_back(second(deformed).minus(second(reference)))
        .norm_sq()
}
