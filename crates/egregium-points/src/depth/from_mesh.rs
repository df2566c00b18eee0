//! The depth map a camera sees of a mesh.

use egregium_core::PolygonSoup;
use egregium_spatial::{Ray, TriangleBvh};

use super::{Convention, DepthMap, Intrinsics, check_size};
use crate::error::{Error, Result};

/// The depth map of `soup` seen by a pinhole camera of `intrinsics` and `width × height`
/// pixels placed by `pose` (the world-to-camera transform, rows, in `convention`'s axes;
/// `None`: the identity): per pixel the depth `z` of the nearest surface point on the ray
/// through the pixel's centre, 0 where the ray meets nothing in front of the camera.
///
/// Exact per pixel: the mesh is moved into camera coordinates and each pixel's ray is
/// intersected with its (fan-triangulated) faces through egregium-spatial's BVH with the
/// watertight ray–triangle test, so a ray through a shared edge hits it, and faces behind
/// or across the camera plane need no clipping. The result equals an exact z-buffer's
/// depth at the pixel centres. Back-projecting it ([`super::back_project`]) gives points on
/// the mesh.
///
/// # Errors
/// [`Error::InvalidArgument`] for a bad size (see [`DepthMap::new`]) or a pose that is not
/// finite or whose last row is not `0 0 0 1`; [`Error::Spatial`] for a vertex with a
/// non-finite coordinate; [`Error::Empty`] for a soup without faces.
pub fn depth_from_mesh(
    soup: &PolygonSoup,
    intrinsics: &Intrinsics,
    width: usize,
    height: usize,
    pose: Option<&[[f64; 4]; 4]>,
    convention: Convention,
) -> Result<DepthMap> {
    check_size(width, height)?;
    let identity = [
        [1.0, 0.0, 0.0, 0.0],
        [0.0, 1.0, 0.0, 0.0],
        [0.0, 0.0, 1.0, 0.0],
        [0.0, 0.0, 0.0, 1.0],
    ];
    let m = pose.unwrap_or(&identity);
    if m.iter().flatten().any(|x| !x.is_finite()) || m[3] != [0.0, 0.0, 0.0, 1.0] {
        return Err(Error::InvalidArgument(format!(
            "the pose must be finite with the last row 0 0 0 1, not {m:?}"
        )));
    }
    let camera: Vec<[f64; 3]> = soup
        .positions
        .iter()
        .map(|p| {
            std::array::from_fn(|r| m[r][0] * p[0] + m[r][1] * p[1] + m[r][2] * p[2] + m[r][3])
        })
        .collect();
    let (triangles, _) = soup.fan_triangles();
    if triangles.is_empty() {
        return Err(Error::Empty("the mesh has no face to see".into()));
    }
    let bvh = TriangleBvh::new(&camera, &triangles)?;
    let mut depth = Vec::with_capacity(width * height);
    for v in 0..height {
        for u in 0..width {
            let d = intrinsics.ray(u as f64, v as f64, convention);
            let ray = Ray::new([0.0; 3], d)?;
            // the direction's depth component is ±1, so t is the depth
            let z = bvh
                .first_hit_in(&ray, 0.0, f64::INFINITY)
                .map_or(0.0, |h| if h.t > 0.0 { h.t } else { 0.0 });
            depth.push(z);
        }
    }
    DepthMap::new(width, height, depth)
}
