//! Curvature scalars: Gaussian curvature by angle defect (integrated and pointwise) and mean
//! curvature from the cotangent Laplacian.
//!
//! Signs (pinned in DESIGN.md): with outward normals a sphere of radius r has H = +1/r and
//! K = 1/r². The angle defect at an interior vertex is `2π − Σθ`, at a boundary vertex
//! `π − Σθ` (the boundary's turning angle), so that `Σ_v defect = 2πχ` holds on every mesh,
//! with or without boundary (libigl uses `2π − Σθ` everywhere: equal on interior vertices).
//!
//! # Fans, and vertices of the file
//!
//! Curvature is a property of a fan (a disk or half-disk of faces around a vertex). Every
//! value is first computed per fan, on the half-edge mesh ([`Geometry::split`]), where a
//! non-manifold vertex of the file is one vertex per fan. In the file's vertex space
//! ([`VertexSpace::File`], the default) a vertex's fans are then
//! combined by one rule: **integrated quantities add up, pointwise ones are the sums over
//! the summed area**. So the angle defect is the sum of the fans' defects (Gauss–Bonnet
//! still holds over the file's vertices), the area is the sum of the fans' areas (the file
//! Laplacian's mass), `gaussian` = summed defect / summed area, and `mean` is the
//! area-weighted mean of the fans' `H` (the integrated mean curvatures `A·H` add up). A
//! vertex with one fan, every vertex of a manifold mesh, keeps its fan's values.
//!
//! Fans are those of the consistently wound triangles: where two faces traverse a shared
//! side the same way (a winding conflict, which the half-edge build cuts), the estimators
//! run on the same triangles with the smaller-area side of each component turned over
//! (`orient.rs`), so a wrongly wound face cuts no fan and its corners keep the values of
//! the mesh without the defect; `H` and the principal curvatures have the sign of the
//! orientation that holds the larger area.
//!
//! # A normal at every vertex with area
//!
//! `H` is the projection of the mean-curvature normal on the fan's normal. Where the
//! area-weighted normal cancels (faces back to back, a fold), the fan takes the first that
//! exists of: the **angle-weighted** normal, the normal of its **largest non-degenerate
//! face** (the first of equal ones in face order). A fan with no non-degenerate face has no
//! normal but neither any cotangent: its Laplacian row is zero, so its mean-curvature
//! normal is exactly zero and `H = 0` whatever the normal. The vertices that took a
//! fallback are listed in [`Curvatures::normal_fallbacks`]. So every vertex with positive
//! mixed Voronoi area gets finite `gaussian` and `mean`.

use std::borrow::Cow;
use std::f64::consts::{PI, TAU};

use egregium_core::VertexId;

use crate::geometry::{Geometry, VertexSpace, dot};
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
}

impl Undefined {
    /// Why vertex `v`, which has no area, has no pointwise value: no face, or only faces
    /// of zero area.
    pub(crate) fn of_arealess(mesh: &egregium_core::SurfaceMesh, v: VertexId) -> Self {
        if mesh.is_isolated(v) {
            Self::Isolated
        } else {
            Self::ZeroArea
        }
    }
}

/// Where the normal of a vertex's mean curvature came from, when not from the
/// area-weighted normal (see the module documentation; later variants are later
/// fallbacks).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum NormalFallback {
    /// The angle-weighted normal: the area-weighted one cancels.
    AngleWeighted,
    /// The normal of the fan's largest non-degenerate face: both weighted normals cancel.
    LargestFace,
    /// No non-degenerate face: no normal, and `H = 0` (the Laplacian row is zero).
    NoFace,
}

impl NormalFallback {
    /// A short name for reports.
    pub fn name(self) -> &'static str {
        match self {
            Self::AngleWeighted => "angle-weighted normal",
            Self::LargestFace => "largest face's normal",
            Self::NoFace => "no face with a normal",
        }
    }
}

/// The curvature scalars of every vertex of the geometry's space.
#[derive(Clone, Debug, PartialEq)]
pub struct Curvatures {
    /// Integrated Gaussian curvature: `2π − Σθ` (interior fan), `π − Σθ` (boundary fan),
    /// summed over a file vertex's fans.
    pub angle_defect: Vec<f64>,
    /// Pointwise Gaussian curvature: angle defect / mixed Voronoi area.
    pub gaussian: Vec<f64>,
    /// Pointwise mean curvature `H = ½ ⟨(M⁻¹ L x)_v, n_v⟩` per fan (mixed Voronoi mass,
    /// area-weighted normal or its fallback), area-weighted over a file vertex's fans: +1/r
    /// on a sphere with outward normals.
    pub mean: Vec<f64>,
    /// The mixed Voronoi vertex area used above (a file vertex's: all its fans').
    pub area: Vec<f64>,
    /// The vertices where some value is NaN, ascending, each with the first reason that
    /// applies (in the order of [`Undefined`]'s variants). No value outside this list is NaN.
    pub undefined: Vec<(VertexId, Undefined)>,
    /// The vertices with area whose mean curvature used a fallback normal, ascending, with
    /// the last fallback any of its fans needed.
    pub normal_fallbacks: Vec<(VertexId, NormalFallback)>,
}

/// The angle defect of every vertex of the geometry's space: `2π − Σθ` for an interior fan,
/// `π − Σθ` for a boundary fan, the sum over the angles `θ` of its corners (see
/// [`Geometry::corner_angles`]); a file vertex gets the sum over its fans. NaN for an
/// isolated vertex (it bounds no surface).
///
/// The angles of degenerate faces count (0 or π at collinear corners), so that Gauss–Bonnet
/// still holds exactly.
pub fn angle_defects(geom: &Geometry<'_>) -> Vec<f64> {
    let mesh = geom.mesh();
    // Per fan (mesh vertex): the corner angles' sum, then the defect. Where this space's
    // ids are the mesh's, its triangles hold the fans' ids (no halfedge to look up).
    let coincide = geom.vertex_space() == VertexSpace::Split || !geom.has_split_vertices();
    let mut fan = vec![0.0; mesh.n_vertices()];
    let angles = geom.corner_angles();
    if coincide {
        for (t, a) in geom.triangles().iter().zip(angles) {
            for k in 0..3 {
                fan[t[k] as usize] += a[k];
            }
        }
    } else {
        for (he, a) in geom.triangle_halfedges().iter().zip(angles) {
            for k in 0..3 {
                fan[mesh.tail(egregium_core::HalfedgeId(he[k])).idx()] += a[k];
            }
        }
    }
    let defect = |v: VertexId, s: f64| {
        if mesh.is_isolated(v) {
            f64::NAN
        } else if mesh.is_boundary_vertex(v) {
            PI - s
        } else {
            TAU - s
        }
    };
    if coincide {
        for (v, s) in fan.iter_mut().enumerate() {
            *s = defect(VertexId(v as u32), *s);
        }
        return fan;
    }
    let mut out = vec![0.0; geom.n_vertices()];
    for (v, &s) in fan.iter().enumerate() {
        let v = VertexId(v as u32);
        // Only input vertices can be isolated (split fans have faces): no NaN is mixed in.
        out[geom.vertex_of(v).idx()] += defect(v, s);
    }
    out
}

/// The total angle defect over the non-isolated vertices. Discrete Gauss–Bonnet: it equals
/// `2π χ` with `χ` = [`euler_characteristic_of_faces`], on any triangle mesh (closed or with
/// boundary), up to rounding of the angle sums.
pub fn total_angle_defect(geom: &Geometry<'_>) -> f64 {
    angle_defects(geom).iter().filter(|d| !d.is_nan()).sum()
}

/// The Euler characteristic `V − E + F` of the half-edge mesh without its isolated vertices
/// (the surface the angle defects live on; split fans count as vertices).
pub fn euler_characteristic_of_faces(geom: &Geometry<'_>) -> i64 {
    let mesh = geom.mesh();
    let isolated = mesh.vertices().filter(|&v| mesh.is_isolated(v)).count();
    mesh.euler_characteristic() - isolated as i64
}

/// The mean-curvature normal `Hn = ½ M⁻¹ L x` of every vertex of the geometry's space
/// (mixed Voronoi mass, the positive semi-definite cotangent `L`): it points outward on a
/// sphere with outward normals, with length H. In the file space, where `L` and `M` sum the
/// fans, this is the area-weighted mean of the fans' vectors. NaN (all components) where the
/// vertex area is 0 (isolated vertices and vertices with only zero-area faces).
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

/// The normals of [`fan_normals`] (borrowed from the geometry's cache where none is
/// missing) and the fallbacks taken.
pub(crate) type FanNormals<'g> = (Cow<'g, [[f64; 3]]>, Vec<(VertexId, NormalFallback)>);

/// A unit normal for every vertex of `geom` (of a space where each vertex is one fan): the
/// area-weighted normal, else the fallbacks of the module documentation. NaN where the
/// vertex has no non-degenerate face; the fallbacks taken, by vertex.
pub(crate) fn fan_normals<'g>(geom: &'g Geometry<'_>) -> FanNormals<'g> {
    let area_weighted = geom.vertex_normals(NormalWeighting::Area);
    let mut used = Vec::new();
    let missing = &area_weighted.undefined;
    if missing.is_empty() {
        // The cache itself: no copy where every normal exists.
        return (Cow::Borrowed(&area_weighted.normals), used);
    }
    let mut normals = area_weighted.normals.clone();
    let angle = &geom.vertex_normals(NormalWeighting::Angle).normals;
    let area = geom.vertex_areas(MassKind::MixedVoronoi);
    let largest = largest_face_normals(geom);
    for &v in missing {
        let (n, why) = if !angle[v.idx()][0].is_nan() {
            (angle[v.idx()], NormalFallback::AngleWeighted)
        } else if let Some(n) = largest[v.idx()] {
            (n, NormalFallback::LargestFace)
        } else {
            ([f64::NAN; 3], NormalFallback::NoFace)
        };
        normals[v.idx()] = n;
        if area[v.idx()] > 0.0 {
            used.push((v, why));
        }
    }
    (Cow::Owned(normals), used)
}

/// The unit normal of each vertex's largest non-degenerate face (the first of equal ones in
/// face order), `None` without one.
fn largest_face_normals(geom: &Geometry<'_>) -> Vec<Option<[f64; 3]>> {
    let area = geom.face_areas();
    let normal = geom.face_normals();
    let mut best: Vec<Option<(f64, usize)>> = vec![None; geom.n_vertices()];
    for (f, t) in geom.triangles().iter().enumerate() {
        if normal[f] == [0.0; 3] {
            continue; // degenerate
        }
        for &v in t {
            let b = &mut best[v as usize];
            if b.is_none_or(|(a, _)| area[f] > a) {
                *b = Some((area[f], f));
            }
        }
    }
    best.into_iter()
        .map(|b| b.map(|(_, f)| normal[f]))
        .collect()
}

/// The curvatures of every vertex of `geom`, whose vertices are single fans (the split
/// space, or a file space that split nothing).
fn fan_curvatures(geom: &Geometry<'_>) -> Curvatures {
    let mesh = geom.mesh();
    let angle_defect = angle_defects(geom);
    let area = geom.vertex_areas(MassKind::MixedVoronoi).to_vec();
    let hn = mean_curvature_normals(geom);
    let (normals, normal_fallbacks) = fan_normals(geom);
    let n = geom.n_vertices();
    let mut gaussian = Vec::with_capacity(n);
    let mut mean = Vec::with_capacity(n);
    let mut undefined = Vec::new();
    for v in 0..n {
        let (d, a, h, nv) = (angle_defect[v], area[v], hn[v], normals[v]);
        let (k, hm) = if a > 0.0 {
            // Without a normal the fan has no cotangent: Hn = 0 exactly (module docs).
            (d / a, if nv[0].is_nan() { 0.0 } else { dot(h, nv) })
        } else {
            (f64::NAN, f64::NAN)
        };
        gaussian.push(k);
        mean.push(hm);
        let id = VertexId(v as u32);
        if mesh.is_isolated(id) {
            undefined.push((id, Undefined::Isolated));
        } else if a.is_nan() || a <= 0.0 {
            undefined.push((id, Undefined::ZeroArea));
        }
    }
    Curvatures {
        angle_defect,
        gaussian,
        mean,
        area,
        undefined,
        normal_fallbacks,
    }
}

/// Every curvature scalar of every vertex of the geometry's space (see [`Curvatures`] and
/// the module documentation for how a file vertex's fans combine); NaN values are listed
/// with their reason in [`Curvatures::undefined`].
///
/// ```
/// use egregium_core::PolygonSoup;
/// use egregium_geom::{TriangleMesh, curvatures};
///
/// // Two closed tetrahedra touching at their apex (vertex 0): one pinched vertex whose
/// // two fans are combined (defects and areas add up), so it still has a curvature.
/// let p = vec![[0.0, 0.0, 0.0], [1.0, 0.0, 1.0], [-0.5, 0.9, 1.0], [-0.5, -0.9, 1.0],
///              [1.0, 0.0, -1.0], [-0.5, 0.9, -1.0], [-0.5, -0.9, -1.0]];
/// let up = [[0, 2, 1], [0, 3, 2], [0, 1, 3], [1, 2, 3]];
/// let down = [[0, 4, 5], [0, 5, 6], [0, 6, 4], [4, 6, 5]];
/// let f: Vec<[u32; 3]> = up.iter().chain(&down).copied().collect();
/// let tm = TriangleMesh::from_soup(&PolygonSoup::from_triangles(p, &f))?;
/// let c = curvatures(&tm.geometry()?);
/// assert_eq!(tm.report.n_split_vertices, 1);
/// assert!(c.gaussian[0].is_finite() && c.mean[0] > 0.0); // both tips are convex
/// // Gauss–Bonnet over the two spheres: 2 · 4π.
/// let total: f64 = c.angle_defect.iter().sum();
/// assert!((total - 8.0 * std::f64::consts::PI).abs() < 1e-12);
/// # Ok::<(), egregium_geom::Error>(())
/// ```
///
/// At every vertex with a single fan these are libigl's definitions: `angle_defect` equals
/// `gaussian_curvature` on interior vertices, `gaussian` equals it divided by
/// `massmatrix(VORONOI)`, and `mean` equals `−½⟨M⁻¹ L_igl x, n⟩` with libigl's area-weighted
/// normal, where that normal exists (libigl gives NaN where it cancels).
pub fn curvatures(geom: &Geometry<'_>) -> Curvatures {
    consistently_wound(geom, combined_curvatures)
}

/// `f` of `geom`, or of the same triangles with a consistent winding where the file's has
/// conflicts (see the module documentation): the curvature estimators' fans are then not
/// cut by a wrongly wound face.
pub(crate) fn consistently_wound<R>(geom: &Geometry<'_>, f: impl Fn(&Geometry<'_>) -> R) -> R {
    if let Some(tm) = geom.consistently_wound()
        && let Ok(g) = Geometry::new(&tm, geom.positions())
    {
        return f(&g);
    }
    f(geom)
}

/// [`curvatures`] on `geom`'s own fans.
fn combined_curvatures(geom: &Geometry<'_>) -> Curvatures {
    let split = geom.split();
    let fans = fan_curvatures(split);
    if std::ptr::eq(split, geom) {
        return fans;
    }
    // File space over a mesh that split vertices: combine each file vertex's fans.
    let mesh = geom.mesh();
    let n = geom.n_vertices();
    let area = geom.vertex_areas(MassKind::MixedVoronoi).to_vec();
    let angle_defect = angle_defects(geom);
    let mut integrated_mean = vec![0.0; n];
    let mut fan_area = vec![0.0; n];
    let mut fallback: Vec<Option<NormalFallback>> = vec![None; n];
    for (v, why) in &fans.normal_fallbacks {
        let o = geom.vertex_of(*v).idx();
        fallback[o] = fallback[o].max(Some(*why));
    }
    for v in mesh.vertices() {
        let (a, h) = (fans.area[v.idx()], fans.mean[v.idx()]);
        if a > 0.0 {
            let o = geom.vertex_of(v).idx();
            integrated_mean[o] += a * h;
            fan_area[o] += a;
        }
    }
    let mut out = Curvatures {
        gaussian: Vec::with_capacity(n),
        mean: Vec::with_capacity(n),
        undefined: Vec::new(),
        normal_fallbacks: Vec::new(),
        angle_defect,
        area,
    };
    for v in 0..n {
        let (a, id) = (out.area[v], VertexId(v as u32));
        if a > 0.0 {
            out.gaussian.push(out.angle_defect[v] / a);
            out.mean.push(integrated_mean[v] / fan_area[v]);
            if let Some(why) = fallback[v] {
                out.normal_fallbacks.push((id, why));
            }
        } else {
            out.gaussian.push(f64::NAN);
            out.mean.push(f64::NAN);
            out.undefined.push((id, Undefined::of_arealess(mesh, id)));
        }
    }
    out
}

/// The curvatures of a polygon soup, one value per *input* vertex in loading order (the
/// convention of per-vertex results and of `../shared/peers`), with the Gauss–Bonnet terms.
#[derive(Clone, Debug, PartialEq)]
pub struct SoupCurvatures {
    /// Per input vertex (a non-manifold vertex's fans combined, see the module
    /// documentation); every value of an unreferenced vertex is NaN, its area included
    /// (listed as [`Undefined::Isolated`]).
    pub curvatures: Curvatures,
    /// Σ of the angle defects over the mesh.
    pub total_angle_defect: f64,
    /// Euler characteristic of the faces' half-edge mesh (isolated vertices not counted,
    /// split fans counted as vertices; after the winding is made consistent, see the module
    /// documentation): `2π χ` is what the total defect equals.
    pub euler_characteristic: i64,
    /// How many vertex fans the half-edge build split off non-manifold vertices (of the
    /// consistently wound triangles: winding conflicts split nothing here).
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
    consistently_wound(&geom, |g| soup_values(g, opts))
}

/// The values of [`soup_curvatures_with`] on one geometry (of consistent winding).
fn soup_values(
    geom: &Geometry<'_>,
    opts: &PrincipalOptions,
) -> Result<SoupCurvatures, crate::Error> {
    let mesh = geom.mesh();
    let n_split_vertices = mesh.n_vertices() - mesh.n_input_vertices();
    let mut curvatures = combined_curvatures(geom);
    // An unreferenced vertex has no value at all, its (zero) area included.
    for &(v, why) in &curvatures.undefined {
        if why == Undefined::Isolated {
            curvatures.area[v.idx()] = f64::NAN;
        }
    }
    let principal = principal::combined_principal(geom, opts);
    let class = principal::point_classes(
        &principal,
        principal::length_scale(geom),
        &ClassifyOptions::default(),
    );
    Ok(SoupCurvatures {
        curvatures,
        total_angle_defect: total_angle_defect(geom),
        euler_characteristic: euler_characteristic_of_faces(geom),
        n_split_vertices,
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
