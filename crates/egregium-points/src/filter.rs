//! Neighbours, outlier removal and voxel-grid downsampling.

use std::collections::HashMap;

use egregium_spatial::{KdTree, KnnBatch};

use crate::cloud::{PointCloud, ScalarField};
use crate::error::{Error, Result};

/// The `k` nearest neighbours of every point of the cloud (each point is its own first
/// neighbour, at distance 0), row-major, sorted by distance then index — the k-d tree of
/// egregium-spatial ([`KdTree::k_nearest_batch`]). `k` larger than the cloud gives rows of
/// `n`.
///
/// # Errors
/// [`Error::Spatial`] naming a point with a NaN or infinite coordinate;
/// [`Error::InvalidArgument`] for `k = 0`.
pub fn k_nearest(points: &[[f64; 3]], k: usize) -> Result<KnnBatch> {
    if k == 0 {
        return Err(Error::InvalidArgument("k must be at least 1".into()));
    }
    let tree = KdTree::new(points)?;
    Ok(tree.k_nearest_batch(points, k)?)
}

/// The indices of the points within distance `r` of point `i`, for every `i` (itself
/// included), each list sorted by distance then index, as CSR: `(offsets, indices)` with
/// the neighbours of `i` at `indices[offsets[i]..offsets[i + 1]]`.
///
/// # Errors
/// [`Error::Spatial`] for a non-finite point; [`Error::InvalidArgument`] for a radius that
/// is not finite and positive, or more than `u32::MAX` neighbours in all.
pub fn radius_neighbours(points: &[[f64; 3]], r: f64) -> Result<(Vec<u32>, Vec<u32>)> {
    check_radius(r)?;
    let tree = KdTree::new(points)?;
    let mut offsets = Vec::with_capacity(points.len() + 1);
    offsets.push(0u32);
    let mut indices = Vec::new();
    for &p in points {
        let near = tree.within_radius_sorted(p, r);
        indices.extend(near.iter().map(|n| n.index));
        offsets.push(u32::try_from(indices.len()).map_err(|_| {
            Error::InvalidArgument(format!("radius {r} gives more than u32::MAX neighbours"))
        })?);
    }
    Ok((offsets, indices))
}

pub(crate) fn check_radius(r: f64) -> Result<()> {
    if !(r.is_finite() && r > 0.0) {
        return Err(Error::InvalidArgument(format!(
            "the radius must be finite and positive, not {r}"
        )));
    }
    Ok(())
}

/// Statistical outlier removal (PCL's and Open3D's): for each point the mean distance to
/// its `k` nearest *other* points; a point is kept when that mean is at most `μ + ratio ·
/// σ`, with `μ`, `σ` the mean and (population) standard deviation of the means over the
/// cloud. Returns the indices kept, ascending. A cloud of `k` points or fewer has means
/// over all other points; a single point is kept.
///
/// # Errors
/// [`Error::InvalidArgument`] for `k = 0` or a `ratio` that is NaN; [`Error::Spatial`] for
/// a non-finite point.
pub fn statistical_outliers(points: &[[f64; 3]], k: usize, ratio: f64) -> Result<Vec<u32>> {
    if k == 0 || ratio.is_nan() {
        return Err(Error::InvalidArgument(format!(
            "statistical outlier removal needs k ≥ 1 and a ratio, not k = {k}, ratio = {ratio}"
        )));
    }
    if points.len() <= 1 {
        KdTree::new(points)?;
        return Ok((0..points.len() as u32).collect());
    }
    let tree = KdTree::new(points)?;
    let mut buf = Vec::new();
    let means: Vec<f64> = points
        .iter()
        .enumerate()
        .map(|(i, &p)| {
            tree.k_nearest_into(p, k.saturating_add(1), &mut buf);
            // drop the point itself (or, among duplicates, one copy at distance 0)
            let pos = buf.iter().position(|n| n.index as usize == i).unwrap_or(0);
            buf.remove(pos);
            buf.truncate(k);
            buf.iter().map(|n| n.distance()).sum::<f64>() / buf.len() as f64
        })
        .collect();
    let n = means.len() as f64;
    let mu = means.iter().sum::<f64>() / n;
    let sigma = (means.iter().map(|m| (m - mu) * (m - mu)).sum::<f64>() / n).sqrt();
    let limit = mu + ratio * sigma;
    Ok((0..points.len() as u32)
        .filter(|&i| means[i as usize] <= limit)
        .collect())
}

/// Radius outlier removal: keeps the points with at least `min_neighbours` *other* points
/// within distance `r`. Returns the indices kept, ascending.
///
/// # Errors
/// [`Error::InvalidArgument`] for a radius that is not finite and positive;
/// [`Error::Spatial`] for a non-finite point.
pub fn radius_outliers(points: &[[f64; 3]], r: f64, min_neighbours: usize) -> Result<Vec<u32>> {
    check_radius(r)?;
    let tree = KdTree::new(points)?;
    let mut buf = Vec::new();
    Ok((0..points.len() as u32)
        .filter(|&i| {
            tree.within_radius_into(points[i as usize], r, &mut buf);
            buf.len() > min_neighbours
        })
        .collect())
}

/// Voxel-grid downsampling: the cloud's bounding box is cut into cubes of side `size` from
/// its minimum corner, and each occupied cube becomes one point, the mean of its points'
/// positions, colours and fields (normals: the normalised mean, zero where they cancel).
/// Output points are in the order of the first input point of each cube (file order is
/// kept). O(n) expected.
///
/// # Errors
/// [`Error::InvalidArgument`] for a size that is not finite and positive, or so small that
/// cube indices overflow 2⁶²; [`Error::NonFinite`] naming a non-finite point.
pub fn voxel_downsample(cloud: &PointCloud, size: f64) -> Result<PointCloud> {
    check_radius(size).map_err(|_| {
        Error::InvalidArgument(format!(
            "the voxel size must be finite and positive, not {size}"
        ))
    })?;
    cloud.validate()?;
    cloud.check_finite()?;
    if cloud.is_empty() {
        return Ok(cloud.clone());
    }
    let (lo, hi) = crate::cloud::bounds(&cloud.positions);
    for d in 0..3 {
        if (hi[d] - lo[d]) / size >= (1u64 << 62) as f64 {
            return Err(Error::InvalidArgument(format!(
                "voxel size {size} is too small for the cloud's extent {}",
                hi[d] - lo[d]
            )));
        }
    }
    let mut cell_of: HashMap<[i64; 3], u32> = HashMap::new();
    let mut assign = Vec::with_capacity(cloud.len());
    for p in &cloud.positions {
        let key = [0, 1, 2].map(|d| ((p[d] - lo[d]) / size).floor() as i64);
        let next = cell_of.len() as u32;
        assign.push(*cell_of.entry(key).or_insert(next));
    }
    let m = cell_of.len();
    let mut count = vec![0.0f64; m];
    for &c in &assign {
        count[c as usize] += 1.0;
    }
    let mean3 = |v: &[[f64; 3]]| {
        let mut s = vec![[0.0; 3]; m];
        for (x, &c) in v.iter().zip(&assign) {
            for d in 0..3 {
                s[c as usize][d] += x[d];
            }
        }
        s
    };
    let mut positions = mean3(&cloud.positions);
    for (p, &c) in positions.iter_mut().zip(&count) {
        *p = p.map(|x| x / c);
    }
    let normals = cloud.normals.as_deref().map(|n| {
        let mut s = mean3(n);
        for v in &mut s {
            let l = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            *v = if l > 0.0 { v.map(|x| x / l) } else { [0.0; 3] };
        }
        s
    });
    let colors = cloud.colors.as_ref().map(|col| {
        let mut s = vec![[0.0; 4]; m];
        for (x, &c) in col.iter().zip(&assign) {
            for d in 0..4 {
                s[c as usize][d] += x[d] / count[c as usize];
            }
        }
        s
    });
    let fields = cloud
        .fields
        .iter()
        .map(|f| {
            let mut s = vec![0.0; m];
            for (x, &c) in f.values.iter().zip(&assign) {
                s[c as usize] += x / count[c as usize];
            }
            ScalarField {
                name: f.name.clone(),
                ty: egregium_core::ScalarType::F64,
                values: s,
            }
        })
        .collect();
    Ok(PointCloud {
        positions,
        normals,
        colors,
        fields,
    })
}
