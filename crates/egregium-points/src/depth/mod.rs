//! Depth maps and pinhole cameras: back-projection to organised point clouds, normals from
//! neighbouring pixels, triangulation of the pixel grid, and the depth map of a mesh.
//!
//! # Conventions
//!
//! A depth map holds, per pixel, `z`: the distance along the camera's optical axis (not
//! along the ray), in the scene's units; `0` and NaN mark pixels without depth. Pixels are
//! row-major, `v` the row (downwards) and `u` the column (rightwards), and the pixel `(u,
//! v)` with integer `u, v` is the pixel's **centre**.
//!
//! Camera coordinates are OpenCV's ([`Convention::OpenCv`], as Open3D uses them): x right,
//! y down, z forward, so pixel `(u, v)` at depth `z` is the point
//! `((u − cx) z / fx, (v − cy) z / fy, z)`. [`Convention::OpenGl`] is the same camera with
//! y up and the camera looking down −z: the point `((u − cx) z / fx, −(v − cy) z / fy, −z)`.
//!
//! A pose is the 4 × 4 world-to-camera transform (rows; last row `0 0 0 1`), in the
//! convention chosen.

mod file;
mod from_mesh;

pub use file::{DEFAULT_PNG_SCALE, read_depth, read_depth_bytes, write_depth};
pub use from_mesh::depth_from_mesh;

use egregium_core::PolygonSoup;

use crate::cloud::PointCloud;
use crate::error::{Error, Result};

/// Most pixels of a depth map (2²⁶, e.g. 8192 × 8192), so that a bad size fails before
/// allocating.
pub const MAX_PIXELS: usize = 1 << 26;

/// Which camera axes (see the [module](self) docs).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Convention {
    /// x right, y down, z forward (OpenCV, Open3D).
    #[default]
    OpenCv,
    /// x right, y up, looking down −z (OpenGL).
    OpenGl,
}

/// A pinhole camera's intrinsics, in pixels.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Intrinsics {
    /// Focal length along x.
    pub fx: f64,
    /// Focal length along y.
    pub fy: f64,
    /// Principal point, column.
    pub cx: f64,
    /// Principal point, row.
    pub cy: f64,
}

impl Intrinsics {
    /// The intrinsics `fx, fy, cx, cy`.
    ///
    /// # Errors
    /// [`Error::InvalidArgument`] for a focal length that is zero, negative or not finite,
    /// or a principal point that is not finite.
    pub fn new(fx: f64, fy: f64, cx: f64, cy: f64) -> Result<Self> {
        for (name, f) in [("fx", fx), ("fy", fy)] {
            if !(f.is_finite() && f > 0.0) {
                return Err(Error::InvalidArgument(format!(
                    "the focal length {name} = {f} must be positive and finite"
                )));
            }
        }
        for (name, c) in [("cx", cx), ("cy", cy)] {
            if !c.is_finite() {
                return Err(Error::InvalidArgument(format!(
                    "the principal point {name} = {c} must be finite"
                )));
            }
        }
        Ok(Self { fx, fy, cx, cy })
    }

    /// The camera-space direction through the centre of pixel `(u, v)` with unit depth
    /// (its depth component is 1 in OpenCV's axes, −1 in OpenGL's).
    pub fn ray(&self, u: f64, v: f64, convention: Convention) -> [f64; 3] {
        let (x, y) = ((u - self.cx) / self.fx, (v - self.cy) / self.fy);
        match convention {
            Convention::OpenCv => [x, y, 1.0],
            Convention::OpenGl => [x, -y, -1.0],
        }
    }
}

/// A depth map: `width × height` depths `z` in row-major order (0 or NaN: no depth).
#[derive(Clone, Debug, PartialEq)]
pub struct DepthMap {
    /// Columns.
    pub width: usize,
    /// Rows.
    pub height: usize,
    /// `z` per pixel, row by row.
    pub depth: Vec<f64>,
}

impl DepthMap {
    /// A depth map of the given size and values.
    ///
    /// # Errors
    /// [`Error::InvalidArgument`] for a zero size, more than [`MAX_PIXELS`] pixels, a
    /// length other than `width · height`, or a negative or infinite depth (naming the
    /// pixel).
    pub fn new(width: usize, height: usize, depth: Vec<f64>) -> Result<Self> {
        check_size(width, height)?;
        if depth.len() != width * height {
            return Err(Error::InvalidArgument(format!(
                "{} depths for a {width} × {height} map",
                depth.len()
            )));
        }
        if let Some(i) = depth.iter().position(|z| *z < 0.0 || z.is_infinite()) {
            return Err(Error::InvalidArgument(format!(
                "pixel (u = {}, v = {}) has depth {}: depths are ≥ 0 (0 or NaN: none)",
                i % width,
                i / width,
                depth[i]
            )));
        }
        Ok(Self {
            width,
            height,
            depth,
        })
    }

    /// How many pixels have a depth (positive, not NaN).
    pub fn n_valid(&self) -> usize {
        self.depth.iter().filter(|z| **z > 0.0).count()
    }
}

/// Checks a map size against zero and [`MAX_PIXELS`].
pub(crate) fn check_size(width: usize, height: usize) -> Result<()> {
    if width == 0 || height == 0 || width.checked_mul(height).is_none_or(|n| n > MAX_PIXELS) {
        return Err(Error::InvalidArgument(format!(
            "a depth map of {width} × {height} pixels: both must be ≥ 1 with at most \
             {MAX_PIXELS} pixels"
        )));
    }
    Ok(())
}

/// Options of [`back_project`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BackProjectOptions {
    /// Depths beyond this are dropped (as Open3D's `depth_trunc`); `None` keeps all.
    pub truncate: Option<f64>,
    /// The camera axes of the points.
    pub convention: Convention,
}

/// A point per pixel of a depth map, in camera coordinates; pixels without depth (or
/// beyond the truncation) are NaN points, so the grid keeps its shape.
#[derive(Clone, Debug, PartialEq)]
pub struct OrganisedCloud {
    /// Columns.
    pub width: usize,
    /// Rows.
    pub height: usize,
    /// One point per pixel, row by row; `[NaN; 3]` where there is none.
    pub points: Vec<[f64; 3]>,
}

/// Back-projects every pixel with a depth through the camera (the [module](self)
/// conventions): pixel `(u, v)` at depth `z` becomes `((u − cx) z / fx, (v − cy) z / fy, z)`
/// (OpenCV), computed in that order as Open3D's `create_from_depth_image` does.
pub fn back_project(
    depth: &DepthMap,
    intrinsics: &Intrinsics,
    opts: &BackProjectOptions,
) -> OrganisedCloud {
    let keep = |z: f64| z > 0.0 && opts.truncate.is_none_or(|t| z <= t);
    let points = depth
        .depth
        .iter()
        .enumerate()
        .map(|(i, &z)| {
            if keep(z) {
                let (u, v) = ((i % depth.width) as f64, (i / depth.width) as f64);
                // as Open3D computes them: (u − cx) z / fx
                let x = (u - intrinsics.cx) * z / intrinsics.fx;
                let y = (v - intrinsics.cy) * z / intrinsics.fy;
                match opts.convention {
                    Convention::OpenCv => [x, y, z],
                    Convention::OpenGl => [x, -y, -z],
                }
            } else {
                [f64::NAN; 3]
            }
        })
        .collect();
    OrganisedCloud {
        width: depth.width,
        height: depth.height,
        points,
    }
}

impl OrganisedCloud {
    fn at(&self, u: usize, v: usize) -> Option<[f64; 3]> {
        let p = self.points[v * self.width + u];
        (!p[0].is_nan()).then_some(p)
    }

    /// How many pixels have a point.
    pub fn n_valid(&self) -> usize {
        self.points.iter().filter(|p| !p[0].is_nan()).count()
    }

    /// Unit normals per pixel from the neighbouring pixels' points: the cross product of
    /// the central differences along the row and the column (one-sided where a neighbour
    /// has no point or lies across a depth jump of more than `max_relative_jump` of the
    /// nearer depth), turned toward the camera; the zero vector where no pair of
    /// neighbours remains (isolated pixels, the grid's corners without neighbours).
    pub fn normals(&self, max_relative_jump: f64) -> Vec<[f64; 3]> {
        let (w, h) = (self.width, self.height);
        let near = |a: [f64; 3], b: [f64; 3]| {
            let (za, zb) = (a[2].abs(), b[2].abs());
            (za - zb).abs() <= max_relative_jump * za.min(zb)
        };
        let diff = |p: [f64; 3], lo: Option<[f64; 3]>, hi: Option<[f64; 3]>| {
            let lo = lo.filter(|q| near(p, *q));
            let hi = hi.filter(|q| near(p, *q));
            match (lo, hi) {
                (Some(a), Some(b)) => Some(sub(b, a)),
                (None, Some(b)) => Some(sub(b, p)),
                (Some(a), None) => Some(sub(p, a)),
                (None, None) => None,
            }
        };
        (0..w * h)
            .map(|i| {
                let (u, v) = (i % w, i / w);
                let Some(p) = self.at(u, v) else {
                    return [0.0; 3];
                };
                let left = (u > 0).then(|| self.at(u - 1, v)).flatten();
                let right = (u + 1 < w).then(|| self.at(u + 1, v)).flatten();
                let up = (v > 0).then(|| self.at(u, v - 1)).flatten();
                let down = (v + 1 < h).then(|| self.at(u, v + 1)).flatten();
                let (Some(du), Some(dv)) = (diff(p, left, right), diff(p, up, down)) else {
                    return [0.0; 3];
                };
                let n = cross(du, dv);
                let len = dot(n, n).sqrt();
                if len.is_nan() || len <= 0.0 {
                    return [0.0; 3];
                }
                // toward the camera at the origin
                let s = if dot(n, p) > 0.0 { -1.0 } else { 1.0 } / len;
                n.map(|c| c * s)
            })
            .collect()
    }

    /// The pixels with a point as a cloud, row by row, with the scalar fields `u` and `v`
    /// (the pixel) and, with `normals`, the normals of [`OrganisedCloud::normals`].
    pub fn to_cloud(&self, normals: Option<&[[f64; 3]]>) -> PointCloud {
        let keep: Vec<usize> = (0..self.points.len())
            .filter(|&i| !self.points[i][0].is_nan())
            .collect();
        let mut cloud = PointCloud::new(keep.iter().map(|&i| self.points[i]).collect());
        cloud.normals = normals.map(|n| keep.iter().map(|&i| n[i]).collect());
        let u = keep.iter().map(|&i| (i % self.width) as f64).collect();
        let v = keep.iter().map(|&i| (i / self.width) as f64).collect();
        cloud.set_field("u", u).expect("one per point");
        cloud.set_field("v", v).expect("one per point");
        cloud
    }

    /// The pixel grid as a triangle mesh: the vertices are the pixels with a point, row by
    /// row (as [`to_cloud`](Self::to_cloud)), and each 2 × 2 block of pixels gives the
    /// triangles `(u, v), (u, v+1), (u+1, v)` and `(u+1, v), (u, v+1), (u+1, v+1)` (facing
    /// the camera) whose three pixels have points with depths within `max_relative_jump`
    /// of the nearest of them, so depth discontinuities are not bridged.
    pub fn triangulate(&self, max_relative_jump: f64) -> PolygonSoup {
        let mut index = vec![u32::MAX; self.points.len()];
        let mut positions = Vec::new();
        for (i, p) in self.points.iter().enumerate() {
            if !p[0].is_nan() {
                index[i] = positions.len() as u32;
                positions.push(*p);
            }
        }
        let (w, h) = (self.width, self.height);
        let mut corners = Vec::new();
        let ok = |t: [usize; 3]| {
            if t.iter().any(|&i| index[i] == u32::MAX) {
                return false;
            }
            let z = t.map(|i| self.points[i][2].abs());
            let (lo, hi) = (z[0].min(z[1]).min(z[2]), z[0].max(z[1]).max(z[2]));
            hi - lo <= max_relative_jump * lo
        };
        for v in 0..h.saturating_sub(1) {
            for u in 0..w - 1 {
                let (a, b, c, d) = (
                    v * w + u,
                    v * w + u + 1,
                    (v + 1) * w + u,
                    (v + 1) * w + u + 1,
                );
                for t in [[a, c, b], [b, c, d]] {
                    if ok(t) {
                        corners.extend(t.map(|i| index[i]));
                    }
                }
            }
        }
        let n_faces = corners.len() / 3;
        let mut soup = PolygonSoup::new();
        soup.positions = positions;
        soup.offsets = (0..=n_faces as u32).map(|f| 3 * f).collect();
        soup.indices = corners;
        soup
    }
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

#[cfg(test)]
mod tests;
