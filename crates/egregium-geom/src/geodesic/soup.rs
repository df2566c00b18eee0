//! Geodesic distances of a polygon soup, per input vertex (the CLI's entry point).

use egregium_core::{PolygonSoup, VertexId};

use super::check_sources;
use super::graph::graph_distances;
use super::heat::{HeatGeodesics, HeatLaplacian, HeatOptions};
use crate::robust::{RobustOptions, robust_intrinsic};
use crate::{Error, TriangleMesh};

/// How [`soup_geodesic`] measures distance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum GeodesicMethod {
    /// The heat method ([`HeatGeodesics`]) with these options.
    Heat(HeatOptions),
    /// Shortest paths along the mesh edges ([`graph_distances`]).
    Graph,
}

impl Default for GeodesicMethod {
    fn default() -> Self {
        Self::Heat(HeatOptions::default())
    }
}

/// The distance from the nearest of `sources` (input vertex ids) to every input vertex of
/// `soup`, in loading order. The soup is fan-triangulated from each polygon's first corner.
/// With [`HeatLaplacian::Robust`] (the default) the heat method runs on the robust
/// intrinsic triangulation of these triangles over the input vertices
/// ([`robust_intrinsic`]), so distances pass through non-manifold edges and vertices, as
/// potpourri3d's. Otherwise (cotan heat, graph) they run on the file's vertices of the
/// triangle mesh ([`TriangleMesh::from_soup`]): the cotangent Laplacian and mass sum the
/// triangles' element matrices as libigl's do, so distances pass through non-manifold
/// vertices too.
///
/// Values: 0 at the sources, `+∞` where no source reaches (other components), **NaN for
/// unreferenced input vertices** (in no face; also when one of them is a source, which then
/// reaches nothing).
///
/// # Errors
/// [`Error::NoSource`] and [`Error::SourceOutOfRange`] (checked against the soup's vertex
/// count), the structural soup defects of [`TriangleMesh::from_soup`], non-finite positions
/// ([`Error::NonFinitePosition`]) and coordinates beyond ±[`MAX_COORDINATE`](crate::MAX_COORDINATE)
/// ([`Error::CoordinateTooLarge`]) on vertices with faces, and those of [`HeatGeodesics::new`].
pub fn soup_geodesic(
    soup: &PolygonSoup,
    sources: &[u32],
    method: &GeodesicMethod,
) -> Result<Vec<f64>, Error> {
    let input: Vec<VertexId> = sources.iter().map(|&s| VertexId(s)).collect();
    check_sources(&input, soup.n_vertices())?;
    if let GeodesicMethod::Heat(opts) = method
        && opts.laplacian == HeatLaplacian::Robust
    {
        return robust_soup_heat(soup, &input, opts);
    }
    let tm = TriangleMesh::from_soup(soup)?;
    let geom = tm.geometry()?;
    let mut out = match method {
        GeodesicMethod::Heat(opts) => HeatGeodesics::new(&geom, opts)?.distance(&input)?,
        GeodesicMethod::Graph => graph_distances(&geom, &input)?,
    };
    for (x, in_face) in out.iter_mut().zip(geom.vertex_in_face()) {
        if !in_face {
            *x = f64::NAN;
        }
    }
    Ok(out)
}

/// The robust heat distance on the soup's own vertices; NaN on vertices in no polygon.
fn robust_soup_heat(
    soup: &PolygonSoup,
    sources: &[VertexId],
    opts: &HeatOptions,
) -> Result<Vec<f64>, Error> {
    soup.validate()?;
    let (tris, _) = soup.fan_triangles();
    let idt = robust_intrinsic(&soup.positions, &tris, &RobustOptions::default())?;
    let mut d = HeatGeodesics::from_operators(&idt.heat_operators(), opts)?.distance(sources)?;
    let mut referenced = vec![false; d.len()];
    for v in soup.polygons().flatten() {
        referenced[*v as usize] = true;
    }
    for (x, r) in d.iter_mut().zip(&referenced) {
        if !r {
            *x = f64::NAN;
        }
    }
    Ok(d)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unreferenced_vertices_are_nan_and_sources_are_checked() {
        let mut s = egregium_testkit::grid(3, 3);
        s.positions.push([7.0, 7.0, 7.0]);
        for method in [GeodesicMethod::Graph, GeodesicMethod::default()] {
            let d = soup_geodesic(&s, &[0], &method).unwrap();
            assert_eq!(d.len(), 17);
            assert!(d[16].is_nan());
            assert!(d[..16].iter().all(|x| x.is_finite() && *x >= 0.0));
            assert_eq!(d[0], 0.0);
        }
        assert!(matches!(
            soup_geodesic(&s, &[3, 17], &GeodesicMethod::Graph),
            Err(Error::SourceOutOfRange {
                vertex: 17,
                n_vertices: 17
            })
        ));
    }
}
