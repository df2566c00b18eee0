//! Curvature scalars: Gaussian curvature by angle defect (integrated and pointwise) and mean
//! curvature from the cotangent Laplacian.
//!
//! Signs (pinned in DESIGN.md): with outward normals a sphere of radius r has H = +1/r and
//! K = 1/r². The angle defect at an interior vertex is `2π − Σθ`, at a boundary vertex
//! `π − Σθ` (the boundary's turning angle), so that `Σ_v defect = 2πχ` holds on every mesh,
//! with or without boundary (libigl uses `2π − Σθ` everywhere: equal on interior vertices).

use std::f64::consts::{PI, TAU};

use egregium_core::VertexId;

use crate::geometry::Geometry;
use crate::laplacian::MassKind;
use crate::normals::NormalWeighting;
use crate::principal::{self, ClassifyOptions, PointClass, PrincipalCurvatures, PrincipalOptions};

/// Why a vertex has no pointwise curvature.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Undefined {
    /// The vertex has no face: every value is NaN.
    Isolated,
    /// Its mixed Voronoi area is 0 (all its faces have zero area): the pointwise values are
    /// NaN, the angle defect is defined.
    ZeroArea,
    /// It has no area-weighted normal (see
    /// [`VertexNormals::undefined`](crate::VertexNormals::undefined)): the mean curvature is
    /// NaN.
    NoNormal,
}

/// The curvature scalars of every mesh vertex.
#[derive(Clone, Debug, PartialEq)]
pub struct Curvatures {
    /// Integrated Gaussian curvature: `2π − Σθ` (interior), `π − Σθ` (boundary).
    pub angle_defect: Vec<f64>,
    /// Pointwise Gaussian curvature: angle defect / mixed Voronoi area.
    pub gaussian: Vec<f64>,
    /// Pointwise mean curvature `H = ½ ⟨(M⁻¹ L x)_v, n_v⟩` (mixed Voronoi mass, area-weighted
    /// normal): +1/r on a sphere with outward normals.
    pub mean: Vec<f64>,
    /// The mixed Voronoi vertex area used above.
    pub area: Vec<f64>,
    /// The vertices where some value is NaN, ascending, each with the first reason that
    /// applies (in the order of [`Undefined`]'s variants). No value outside this list is NaN.
    pub undefined: Vec<(VertexId, Undefined)>,
}

/// The angle defect of every vertex: `2π − Σθ` at an interior vertex, `π − Σθ` at a
/// boundary vertex, the sum over the angles `θ` of its corners (see
/// [`Geometry::corner_angles`]). NaN for an isolated vertex (it bounds no surface).
///
/// The angles of degenerate faces count (0 or π at collinear corners), so that Gauss–Bonnet
/// still holds exactly.
pub fn angle_defects(geom: &Geometry<'_>) -> Vec<f64> {
    let mesh = geom.mesh();
    let mut sum = vec![0.0; geom.n_vertices()];
    for (t, a) in geom.triangles().iter().zip(geom.corner_angles()) {
        for k in 0..3 {
            sum[t[k] as usize] += a[k];
        }
    }
    for (v, s) in sum.iter_mut().enumerate() {
        let v = VertexId(v as u32);
        *s = if mesh.is_isolated(v) {
            f64::NAN
        } else if mesh.is_boundary_vertex(v) {
            PI - *s
        } else {
            TAU - *s
        };
    }
    sum
}

/// The total angle defect over the non-isolated vertices. Discrete Gauss–Bonnet: it equals
/// `2π χ` with `χ` = [`euler_characteristic_of_faces`], on any triangle mesh (closed or with
/// boundary), up to rounding of the angle sums.
pub fn total_angle_defect(geom: &Geometry<'_>) -> f64 {
    angle_defects(geom).iter().filter(|d| !d.is_nan()).sum()
}

/// The Euler characteristic `V − E + F` of the mesh without its isolated vertices (the
/// surface the angle defects live on).
pub fn euler_characteristic_of_faces(geom: &Geometry<'_>) -> i64 {
    let mesh = geom.mesh();
    let isolated = mesh.vertices().filter(|&v| mesh.is_isolated(v)).count();
    mesh.euler_characteristic() - isolated as i64
}

/// The mean-curvature normal `Hn = ½ M⁻¹ L x` of every vertex (mixed Voronoi mass, the
/// positive semi-definite cotangent `L`): it points outward on a sphere with outward normals,
/// with length H. NaN (all components) where the vertex area is 0 (isolated vertices and
/// vertices with only zero-area faces).
pub fn mean_curvature_normals(geom: &Geometry<'_>) -> Vec<[f64; 3]> {
    let lx = geom.cotan_laplacian().matvec3(geom.positions());
    let area = geom.vertex_areas(MassKind::MixedVoronoi);
    lx.iter()
        .zip(area)
        .map(|(l, &a)| {
            if a > 0.0 {
                let s = 0.5 / a;
                [s * l[0], s * l[1], s * l[2]]
            } else {
                [f64::NAN; 3]
            }
        })
        .collect()
}

/// Every curvature scalar of every vertex (see [`Curvatures`]); NaN values are listed with
/// their reason in [`Curvatures::undefined`].
///
/// These are libigl's definitions: `angle_defect` equals `gaussian_curvature` on interior
/// vertices, `gaussian` equals it divided by `massmatrix(VORONOI)`, and `mean` equals
/// `−½⟨M⁻¹ L_igl x, n⟩` with libigl's area-weighted normal.
pub fn curvatures(geom: &Geometry<'_>) -> Curvatures {
    let mesh = geom.mesh();
    let angle_defect = angle_defects(geom);
    let area = geom.vertex_areas(MassKind::MixedVoronoi).to_vec();
    let hn = mean_curvature_normals(geom);
    let normals = &geom.vertex_normals(NormalWeighting::Area).normals;
    let n = geom.n_vertices();
    let mut gaussian = Vec::with_capacity(n);
    let mut mean = Vec::with_capacity(n);
    let mut undefined = Vec::new();
    for v in 0..n {
        let (d, a, h, nv) = (angle_defect[v], area[v], hn[v], normals[v]);
        let k = if a > 0.0 { d / a } else { f64::NAN };
        let hm = h[0] * nv[0] + h[1] * nv[1] + h[2] * nv[2];
        gaussian.push(k);
        mean.push(hm);
        let id = VertexId(v as u32);
        let why = if mesh.is_isolated(id) {
            Some(Undefined::Isolated)
        } else if !k.is_finite() {
            Some(Undefined::ZeroArea)
        } else if !hm.is_finite() {
            Some(Undefined::NoNormal)
        } else {
            None
        };
        if let Some(w) = why {
            undefined.push((id, w));
        }
    }
    Curvatures {
        angle_defect,
        gaussian,
        mean,
        area,
        undefined,
    }
}

/// The curvatures of a polygon soup, one value per *input* vertex in loading order (the
/// convention of per-vertex results and of `../shared/peers`), with the Gauss–Bonnet terms.
#[derive(Clone, Debug, PartialEq)]
pub struct SoupCurvatures {
    /// Per input vertex; every value of an unreferenced vertex is NaN, its area included
    /// (listed as [`Undefined::Isolated`]).
    /// A non-manifold vertex split into several fans holds the values of its first fan.
    pub curvatures: Curvatures,
    /// Σ of the angle defects over the mesh (split fans included).
    pub total_angle_defect: f64,
    /// Euler characteristic of the faces' mesh (isolated vertices not counted).
    pub euler_characteristic: i64,
    /// How many vertex fans the half-edge build split off non-manifold vertices.
    pub n_split_vertices: usize,
    /// Principal curvatures and directions per input vertex (see
    /// [`principal_curvatures`](crate::principal_curvatures)); all NaN for an unreferenced
    /// vertex.
    pub principal: PrincipalCurvatures,
    /// The point class per input vertex with the default [`ClassifyOptions`] at the mesh's
    /// [`length_scale`](crate::principal::length_scale); `None` where `k1`/`k2` are NaN.
    pub class: Vec<Option<PointClass>>,
}

/// [`curvatures`] and [`principal_curvatures`](crate::principal_curvatures) (with the point
/// classes) of a soup: fan-triangulates polygons, builds the mesh
/// ([`TriangleMesh::from_soup`](crate::TriangleMesh::from_soup)) and returns every value in
/// input vertex order.
///
/// # Errors
/// What [`TriangleMesh::from_soup`](crate::TriangleMesh::from_soup) and
/// [`Geometry::new`] report (structurally invalid soups, non-finite positions or
/// coordinates beyond ±[`MAX_COORDINATE`](crate::MAX_COORDINATE) on vertices with faces).
pub fn soup_curvatures(soup: &egregium_core::PolygonSoup) -> Result<SoupCurvatures, crate::Error> {
    soup_curvatures_with(soup, &PrincipalOptions::default())
}

/// [`soup_curvatures`] with the principal curvatures' options (the boundary vertices'
/// operator, see [`PrincipalOptions`]).
///
/// # Errors
/// As [`soup_curvatures`].
pub fn soup_curvatures_with(
    soup: &egregium_core::PolygonSoup,
    opts: &PrincipalOptions,
) -> Result<SoupCurvatures, crate::Error> {
    let tm = crate::TriangleMesh::from_soup(soup)?;
    let geom = tm.geometry()?;
    let all = curvatures(&geom);
    let n = tm.n_input_vertices();
    let mut curvatures = Curvatures {
        angle_defect: tm.to_input_order(&all.angle_defect),
        gaussian: tm.to_input_order(&all.gaussian),
        mean: tm.to_input_order(&all.mean),
        area: tm.to_input_order(&all.area),
        undefined: all
            .undefined
            .into_iter()
            .filter(|(v, _)| v.idx() < n)
            .collect(),
    };
    // An unreferenced vertex has no value at all, its (zero) area included.
    for &(v, why) in &curvatures.undefined {
        if why == Undefined::Isolated {
            curvatures.area[v.idx()] = f64::NAN;
        }
    }
    let principal = principal::principal_curvatures_with(&geom, opts).prefix(n);
    let class = principal::point_classes(
        &principal,
        principal::length_scale(&geom),
        &ClassifyOptions::default(),
    );
    Ok(SoupCurvatures {
        curvatures,
        total_angle_defect: total_angle_defect(&geom),
        euler_characteristic: euler_characteristic_of_faces(&geom),
        n_split_vertices: tm.report.n_split_vertices,
        principal,
        class,
    })
}

#[cfg(test)]
mod soup_tests {
    use super::*;

    /// Unreferenced vertices come back NaN and listed, in input order; the referenced ones
    /// satisfy Gauss–Bonnet on a closed octahedron.
    #[test]
    fn soup_curvatures_follow_input_order() {
        let mut s = egregium_core::PolygonSoup::from_triangles(
            vec![
                [1.0, 0.0, 0.0],
                [-1.0, 0.0, 0.0],
                [0.0, 1.0, 0.0],
                [0.0, -1.0, 0.0],
                [0.0, 0.0, 1.0],
                [0.0, 0.0, -1.0],
            ],
            &[
                [0, 2, 4],
                [2, 1, 4],
                [1, 3, 4],
                [3, 0, 4],
                [2, 0, 5],
                [1, 2, 5],
                [3, 1, 5],
                [0, 3, 5],
            ],
        );
        s.positions.push([9.0, 9.0, 9.0]);
        let c = soup_curvatures(&s).unwrap();
        assert_eq!(c.curvatures.mean.len(), 7);
        assert!(c.curvatures.mean[6].is_nan() && c.curvatures.gaussian[6].is_nan());
        assert!(c.curvatures.area[6].is_nan() && c.curvatures.angle_defect[6].is_nan());
        assert_eq!(c.curvatures.undefined, [(VertexId(6), Undefined::Isolated)]);
        assert_eq!(c.euler_characteristic, 2);
        assert!((c.total_angle_defect - 4.0 * PI).abs() < 1e-12);
        // Every octahedron vertex has defect 2π − 4·(π/3) = 2π/3 and positive H.
        for v in 0..6 {
            assert!((c.curvatures.angle_defect[v] - TAU / 3.0).abs() < 1e-12);
            assert!(c.curvatures.mean[v] > 0.0);
        }
    }
}
