//! The model file: a NumPy `.npz` that `numpy.load` opens alone (no pickles), written
//! uncompressed with exact round trips (every float stored as its 8 bytes).
//!
//! | array | dtype | shape | meaning |
//! |---|---|---|---|
//! | `format` | `<U14` | () | `"egregium-morph"` |
//! | `version` | `<i8` | () | 1 |
//! | `mean` | `<f8` | (3N,) | the mean shape, `x1 y1 z1 x2 …` |
//! | `basis` | `<f8` | (3N, k) | the modes as columns, rows interleaved like `mean` |
//! | `sigma` | `<f8` | (k,) | standard deviations along the modes, descending, > 0 |
//! | `explained_variance_ratio` | `<f8` | (k,) | σⱼ² / `total_variance` |
//! | `total_variance` | `<f8` | () | total variance of the training shapes (divisor n − 1) |
//! | `n_samples` | `<i8` | () | training shapes, n ≥ 2, k ≤ n − 1 |
//! | `weights` | `<f8` | (N,) | per-vertex weights |
//! | `faces` | `<u4` | (m, 3) | triangles, when every polygon is one |
//! | `polygon_offsets`, `polygon_indices` | `<u4` | (m+1,), (c,) | otherwise: polygon f has the corners `indices[offsets[f]:offsets[f+1]]` |
//! | `alignment` | `<U…` | () | `"none"`, `"rigid"` or `"similarity"` |
//! | `alignment_iterations` | `<i8` | () | GPA iterations |
//! | `alignment_residual` | `<f8` | () | RMS vertex distance of the aligned shapes to the mean |
//! | `alignment_converged` | `<i8` | () | 1 when the GPA met its tolerance |
//! | `alignment_target` | `<f8` | (3N,) | the shape new shapes are aligned onto (the GPA's final reference; the mean for none) |
//!
//! In NumPy: `m = np.load("model.npz"); s = m["mean"] + m["basis"] @ (b * m["sigma"][:len(b)])`
//! (with `b` of length k), `s.reshape(-1, 3)` the positions.
//!
//! Reading checks every array's presence, dtype and shape against the others, that the
//! numbers are finite, σ positive and non-increasing, weights non-negative with a positive
//! sum, and the polygons' corners below N; other arrays are ignored. Integer arrays of any
//! integer dtype and `f4` floats are accepted (so a file rewritten by `numpy.savez` or
//! `numpy.savez_compressed` reads back).

use std::path::Path;

use crate::align::{Align, Alignment};
use crate::error::Error;
use crate::model::MorphableModel;
use crate::npz::{NpyArray, NpyData, npz_bytes, read_npz};

const FORMAT: &str = "egregium-morph";
const VERSION: i64 = 1;

fn f64s(shape: Vec<usize>, v: Vec<f64>) -> NpyArray {
    NpyArray {
        shape,
        data: NpyData::F64(v),
    }
}

impl MorphableModel {
    /// The model's `.npz` bytes (see [`storage`](crate::storage)).
    ///
    /// # Errors
    /// [`Error::Invalid`] for a model past the format's 4 GiB.
    pub fn to_npz(&self) -> Result<Vec<u8>, Error> {
        let n3 = self.mean.len();
        let k = self.sigma.len();
        let mut arrays = vec![
            ("format", NpyArray::string(FORMAT)),
            ("version", NpyArray::scalar_i64(VERSION)),
            ("mean", f64s(vec![n3], self.mean.clone())),
            ("basis", f64s(vec![n3, k], self.basis.clone())),
            ("sigma", f64s(vec![k], self.sigma.clone())),
            (
                "explained_variance_ratio",
                f64s(vec![k], self.ratio.clone()),
            ),
            ("total_variance", NpyArray::scalar_f64(self.total_variance)),
            ("n_samples", NpyArray::scalar_i64(self.n_samples as i64)),
            ("weights", f64s(vec![n3 / 3], self.weights.clone())),
        ];
        let triangles = self.offsets.windows(2).all(|w| w[1] - w[0] == 3);
        if triangles {
            arrays.push((
                "faces",
                NpyArray {
                    shape: vec![self.offsets.len() - 1, 3],
                    data: NpyData::U32(self.indices.clone()),
                },
            ));
        } else {
            arrays.push((
                "polygon_offsets",
                NpyArray {
                    shape: vec![self.offsets.len()],
                    data: NpyData::U32(self.offsets.clone()),
                },
            ));
            arrays.push((
                "polygon_indices",
                NpyArray {
                    shape: vec![self.indices.len()],
                    data: NpyData::U32(self.indices.clone()),
                },
            ));
        }
        let a = &self.alignment;
        arrays.push(("alignment", NpyArray::string(a.method.name())));
        arrays.push((
            "alignment_iterations",
            NpyArray::scalar_i64(a.iterations as i64),
        ));
        arrays.push(("alignment_residual", NpyArray::scalar_f64(a.residual)));
        arrays.push((
            "alignment_converged",
            NpyArray::scalar_i64(i64::from(a.converged)),
        ));
        arrays.push(("alignment_target", f64s(vec![n3], self.target.clone())));
        npz_bytes(&arrays)
    }

    /// Writes the model to `path` (replacing it atomically: a failed write leaves an
    /// existing file as it was).
    ///
    /// # Errors
    /// [`Error::Io`] naming the path, [`Error::Invalid`] as [`MorphableModel::to_npz`].
    pub fn save(&self, path: &Path) -> Result<(), Error> {
        let bytes = self.to_npz()?;
        let io_err = |source| Error::Io {
            path: path.to_path_buf(),
            source,
        };
        egregium_io::atomic::write_atomically(path, io_err, |w| w.write_all(&bytes).map_err(io_err))
    }

    /// Reads a model file.
    ///
    /// # Errors
    /// [`Error::Io`] when it cannot be read, [`Error::ModelFile`] naming the path and the
    /// array for a file that is no model or lies about its arrays.
    pub fn load(path: &Path) -> Result<MorphableModel, Error> {
        let bytes = std::fs::read(path).map_err(|source| Error::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Self::from_npz(&bytes).map_err(|e| e.with_path(path))
    }

    /// Parses a model from `.npz` bytes (see [`storage`](crate::storage) for what is
    /// checked).
    ///
    /// # Errors
    /// [`Error::ModelFile`] naming the array and what is wrong.
    pub fn from_npz(bytes: &[u8]) -> Result<MorphableModel, Error> {
        let arrays = read_npz(bytes)?;
        let get = |name: &str| {
            arrays
                .iter()
                .find(|(n, _)| n == name)
                .map(|(_, a)| a)
                .ok_or_else(|| Error::model(format!("no array '{name}': not a morphable model")))
        };
        let bad = |name: &str, r: String| Error::model(format!("array '{name}': {r}"));
        let floats = |name: &str, ndim: usize| -> Result<(Vec<usize>, Vec<f64>), Error> {
            let a = get(name)?;
            let v = match &a.data {
                NpyData::F64(v) => v.clone(),
                _ => return Err(bad(name, "not a float array".into())),
            };
            if a.shape.len() != ndim {
                return Err(bad(
                    name,
                    format!("{} dimensions, expected {ndim}", a.shape.len()),
                ));
            }
            if let Some(i) = v.iter().position(|x| !x.is_finite()) {
                return Err(bad(name, format!("element {i} is not finite")));
            }
            Ok((a.shape.clone(), v))
        };
        let ints = |name: &str, ndim: usize| -> Result<(Vec<usize>, Vec<i64>), Error> {
            let a = get(name)?;
            let v = match &a.data {
                NpyData::I64(v) => v.clone(),
                NpyData::U32(v) => v.iter().map(|&x| i64::from(x)).collect(),
                _ => return Err(bad(name, "not an integer array".into())),
            };
            if a.shape.len() != ndim {
                return Err(bad(
                    name,
                    format!("{} dimensions, expected {ndim}", a.shape.len()),
                ));
            }
            Ok((a.shape.clone(), v))
        };
        let string = |name: &str| -> Result<String, Error> {
            match &get(name)?.data {
                NpyData::Str(s) => Ok(s.clone()),
                _ => Err(bad(name, "not a string".into())),
            }
        };
        if string("format")? != FORMAT {
            return Err(bad("format", format!("not '{FORMAT}'")));
        }
        let version = ints("version", 0)?.1[0];
        if version != VERSION {
            return Err(bad(
                "version",
                format!("version {version}; this egregium reads version {VERSION}"),
            ));
        }
        let (_, mean) = floats("mean", 1)?;
        let n3 = mean.len();
        if n3 == 0 || n3 % 3 != 0 {
            return Err(bad(
                "mean",
                format!("{n3} coordinates, not a positive multiple of 3"),
            ));
        }
        let nv = n3 / 3;
        let (bshape, basis) = floats("basis", 2)?;
        if bshape[0] != n3 {
            return Err(bad(
                "basis",
                format!("{} rows, 'mean' has {n3} coordinates", bshape[0]),
            ));
        }
        let k = bshape[1];
        let (_, sigma) = floats("sigma", 1)?;
        if sigma.len() != k {
            return Err(bad(
                "sigma",
                format!("{} values, 'basis' has {k} columns", sigma.len()),
            ));
        }
        if k == 0 {
            return Err(bad("basis", "no component".into()));
        }
        if let Some(j) = sigma.iter().position(|&s| s <= 0.0) {
            return Err(bad("sigma", format!("element {j} is not positive")));
        }
        if let Some(j) = sigma.windows(2).position(|w| w[1] > w[0]) {
            return Err(bad("sigma", format!("increases at element {}", j + 1)));
        }
        let (_, ratio) = floats("explained_variance_ratio", 1)?;
        if ratio.len() != k {
            return Err(bad(
                "explained_variance_ratio",
                format!("{} values, 'basis' has {k} columns", ratio.len()),
            ));
        }
        if let Some(j) = ratio.iter().position(|&r| !(0.0..=1.0).contains(&r)) {
            return Err(bad(
                "explained_variance_ratio",
                format!("element {j} is not in [0, 1]"),
            ));
        }
        let total_variance = floats("total_variance", 0)?.1[0];
        if total_variance <= 0.0 {
            return Err(bad("total_variance", "not positive".into()));
        }
        let n_samples = ints("n_samples", 0)?.1[0];
        if n_samples < 2 || (n_samples as u64) <= k as u64 {
            return Err(bad(
                "n_samples",
                format!("{n_samples} training shapes cannot give {k} components"),
            ));
        }
        let (_, weights) = floats("weights", 1)?;
        if weights.len() != nv {
            return Err(bad(
                "weights",
                format!("{} weights, 'mean' has {nv} vertices", weights.len()),
            ));
        }
        if let Some(v) = weights.iter().position(|&w| w < 0.0) {
            return Err(bad("weights", format!("element {v} is negative")));
        }
        if weights.iter().sum::<f64>() <= 0.0 {
            return Err(bad("weights", "they sum to zero".into()));
        }
        let to_u32 = |name: &str, v: Vec<i64>| -> Result<Vec<u32>, Error> {
            v.iter()
                .enumerate()
                .map(|(i, &x)| {
                    u32::try_from(x)
                        .map_err(|_| bad(name, format!("element {i} ({x}) is out of range")))
                })
                .collect()
        };
        let (offsets, indices, iname) = if arrays.iter().any(|(n, _)| n == "faces") {
            let (shape, f) = ints("faces", 2)?;
            if shape[1] != 3 {
                return Err(bad("faces", format!("{} columns, expected 3", shape[1])));
            }
            let m = u32::try_from(shape[0])
                .ok()
                .filter(|&m| m <= u32::MAX / 3)
                .ok_or_else(|| bad("faces", "more corners than 2^32 - 1".into()))?;
            (
                (0..=m).map(|f| 3 * f).collect::<Vec<u32>>(),
                to_u32("faces", f)?,
                "faces",
            )
        } else {
            let (_, o) = ints("polygon_offsets", 1)?;
            let (_, i) = ints("polygon_indices", 1)?;
            let o = to_u32("polygon_offsets", o)?;
            let i = to_u32("polygon_indices", i)?;
            if o.first() != Some(&0) || o.last().map(|&x| x as usize) != Some(i.len()) {
                return Err(bad(
                    "polygon_offsets",
                    "must start at 0 and end at the corner count".into(),
                ));
            }
            if let Some(f) = o.windows(2).position(|w| w[1] < w[0]) {
                return Err(bad("polygon_offsets", format!("decrease at face {f}")));
            }
            (o, i, "polygon_indices")
        };
        if let Some(c) = indices.iter().position(|&i| i as usize >= nv) {
            return Err(bad(
                iname,
                format!("corner {c} refers to vertex {} of {nv}", indices[c]),
            ));
        }
        let method_s = string("alignment")?;
        let method = Align::from_name(&method_s).ok_or_else(|| {
            bad(
                "alignment",
                format!("'{method_s}' is not none, rigid or similarity"),
            )
        })?;
        let iterations = ints("alignment_iterations", 0)?.1[0];
        let iterations = usize::try_from(iterations)
            .map_err(|_| bad("alignment_iterations", "negative".into()))?;
        let residual = floats("alignment_residual", 0)?.1[0];
        let converged = ints("alignment_converged", 0)?.1[0] != 0;
        let (_, target) = floats("alignment_target", 1)?;
        if target.len() != n3 {
            return Err(bad(
                "alignment_target",
                format!("{} coordinates, 'mean' has {n3}", target.len()),
            ));
        }
        Ok(MorphableModel {
            mean,
            basis,
            sigma,
            ratio,
            total_variance,
            n_samples: n_samples as usize,
            weights,
            offsets,
            indices,
            alignment: Alignment {
                method,
                iterations,
                residual,
                converged,
            },
            target,
        })
    }
}
