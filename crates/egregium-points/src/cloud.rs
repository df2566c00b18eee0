//! The [`PointCloud`]: positions with optional normals, colours and named scalar fields.

use egregium_core::ScalarType;

use crate::error::{Error, Result};

/// A named per-point scalar (PLY's `intensity`, `confidence`, a CSV column egregium has no
/// name for, a computed curvature).
#[derive(Clone, Debug, PartialEq)]
pub struct ScalarField {
    /// The name, as in the file.
    pub name: String,
    /// The type the file declared (PLY), so that writers reproduce it; `F64` otherwise.
    pub ty: ScalarType,
    /// One value per point.
    pub values: Vec<f64>,
}

/// Points in 3-D with optional per-point attributes, every attribute one entry per point in
/// the order of `positions` (file order for clouds that were read).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PointCloud {
    /// The positions.
    pub positions: Vec<[f64; 3]>,
    /// Unit normals (a zero vector where a normal is undetermined).
    pub normals: Option<Vec<[f64; 3]>>,
    /// RGBA colours in `[0, 1]`.
    pub colors: Option<Vec<[f64; 4]>>,
    /// Named scalar fields, in file order.
    pub fields: Vec<ScalarField>,
}

impl PointCloud {
    /// A cloud of positions alone.
    pub fn new(positions: Vec<[f64; 3]>) -> Self {
        Self {
            positions,
            ..Self::default()
        }
    }

    /// The number of points.
    pub fn len(&self) -> usize {
        self.positions.len()
    }

    /// Whether there is no point.
    pub fn is_empty(&self) -> bool {
        self.positions.is_empty()
    }

    /// The field named `name`, if any.
    pub fn field(&self, name: &str) -> Option<&ScalarField> {
        self.fields.iter().find(|f| f.name == name)
    }

    /// Adds (or replaces) the `f64` field `name`.
    ///
    /// # Errors
    /// [`Error::Length`] when `values` has not one entry per point.
    pub fn set_field(&mut self, name: &str, values: Vec<f64>) -> Result<()> {
        if values.len() != self.len() {
            return Err(Error::Length {
                what: format!("field {name}"),
                found: values.len(),
                expected: self.len(),
            });
        }
        let field = ScalarField {
            name: name.to_owned(),
            ty: ScalarType::F64,
            values,
        };
        match self.fields.iter_mut().find(|f| f.name == name) {
            Some(f) => *f = field,
            None => self.fields.push(field),
        }
        Ok(())
    }

    /// Checks that every attribute has one entry per point and field names are distinct.
    ///
    /// # Errors
    /// [`Error::Length`] naming the first attribute of the wrong size;
    /// [`Error::Unsupported`] for two fields of one name.
    pub fn validate(&self) -> Result<()> {
        let n = self.len();
        let check = |what: &str, found: Option<usize>| match found {
            Some(found) if found != n => Err(Error::Length {
                what: what.to_owned(),
                found,
                expected: n,
            }),
            _ => Ok(()),
        };
        check("normals", self.normals.as_ref().map(Vec::len))?;
        check("colors", self.colors.as_ref().map(Vec::len))?;
        for (i, f) in self.fields.iter().enumerate() {
            check(&format!("field {}", f.name), Some(f.values.len()))?;
            if self.fields[..i].iter().any(|g| g.name == f.name) {
                return Err(Error::Unsupported {
                    path: None,
                    reason: format!("two fields are named {:?}", f.name),
                });
            }
        }
        Ok(())
    }

    /// The index of the first point with a NaN or infinite coordinate, as an error.
    ///
    /// # Errors
    /// [`Error::NonFinite`] naming it.
    pub fn check_finite(&self) -> Result<()> {
        match self
            .positions
            .iter()
            .position(|p| !p.iter().all(|c| c.is_finite()))
        {
            None => Ok(()),
            Some(index) => Err(Error::NonFinite {
                index,
                value: self.positions[index],
            }),
        }
    }

    /// The cloud of the points `keep` (indices into this cloud, in the order given), with
    /// every attribute.
    ///
    /// # Panics
    /// If an index is not below [`len`](Self::len).
    pub fn select(&self, keep: &[u32]) -> PointCloud {
        let pick = |v: &[[f64; 3]]| keep.iter().map(|&i| v[i as usize]).collect::<Vec<_>>();
        PointCloud {
            positions: pick(&self.positions),
            normals: self.normals.as_deref().map(pick),
            colors: self
                .colors
                .as_ref()
                .map(|c| keep.iter().map(|&i| c[i as usize]).collect()),
            fields: self
                .fields
                .iter()
                .map(|f| ScalarField {
                    name: f.name.clone(),
                    ty: f.ty,
                    values: keep.iter().map(|&i| f.values[i as usize]).collect(),
                })
                .collect(),
        }
    }
}

/// The per-axis minimum and maximum of `points` (`±∞` for none).
pub(crate) fn bounds(points: &[[f64; 3]]) -> ([f64; 3], [f64; 3]) {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for p in points {
        for d in 0..3 {
            lo[d] = lo[d].min(p[d]);
            hi[d] = hi[d].max(p[d]);
        }
    }
    (lo, hi)
}
