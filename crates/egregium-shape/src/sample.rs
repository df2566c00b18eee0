//! Deterministic area-uniform point samples of a surface, with the unit normal of the
//! triangle each one lies on.
//!
//! Stratified ("systematic") sampling along the cumulative area: the fan triangles are laid
//! end to end on `[0, A)` in face order and sample `k` sits at area `u₀ + k·A/n` (`u₀` one
//! uniform draw in `[0, A/n)`), at a uniform random point of the triangle it falls in. So
//! every piece of surface gets samples in proportion to its area, never clumped the way
//! independent draws are, and each sample stands for the same area `A/n`. All draws come
//! from splitmix64 with the given seed: the same soup and seed give the same samples bit
//! for bit.

use egregium_core::PolygonSoup;
use egregium_core::rng::SplitMix64;

use crate::error::Error;
use crate::linalg::{cross, norm, scale, sub};
use crate::measure::{self, for_each_triangle};

/// Points on a surface, each standing for the area `area / len`.
#[derive(Clone, Debug, PartialEq)]
pub struct SurfaceSamples {
    /// The sample positions, in the order of the faces they lie on.
    pub points: Vec<[f64; 3]>,
    /// The unit normal of the (fan) triangle each sample lies on, by its winding.
    pub normals: Vec<[f64; 3]>,
    /// The total area of the fan triangles sampled.
    pub area: f64,
}

impl SurfaceSamples {
    /// The number of samples.
    pub fn len(&self) -> usize {
        self.points.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }
}

/// The most samples [`sample_surface`] draws: 48 bytes each (a point and a normal), so at
/// most 240 MB, and 29 bytes more each for the kd-tree of
/// [`SymmetryMeasure`](crate::symmetry::SymmetryMeasure) (~0.4 GB in all). A larger
/// request is an error, not a silent clamp: the count sets how finely the surface is
/// represented, and each sample stands for `area / n`.
pub const MAX_SAMPLES: usize = 5_000_000;

/// About `n` stratified area-uniform samples of the soup's fan triangles (see the module
/// notes; rounding of the cumulative area can drop the last one). Faces with fewer than
/// three corners and triangles of zero area get none.
///
/// # Errors
/// [`Error::TooManySamples`] when `n` exceeds [`MAX_SAMPLES`] (checked first, before any
/// work or allocation); [`Error::InvalidSoup`] for malformed offsets or indices,
/// [`Error::NonFinite`] for a referenced vertex with a NaN or infinite coordinate,
/// [`Error::Overflow`] when the area overflows, [`Error::Empty`] when there is no face with
/// positive area or `n` is 0.
pub fn sample_surface(soup: &PolygonSoup, n: usize, seed: u64) -> Result<SurfaceSamples, Error> {
    if n > MAX_SAMPLES {
        return Err(Error::TooManySamples {
            requested: n,
            limit: MAX_SAMPLES,
        });
    }
    measure::check_soup(soup)?;
    // the reference area is the mean's (compensated); rejects non-finite input and no area
    measure::surface_mean(soup)?;
    // the walk below re-adds the areas in the same plain order as this total, so that the
    // last targets fall inside it
    let mut total = 0.0;
    for_each_triangle(soup, |a, b, c| total += tri_area(a, b, c));
    if n == 0 || total.is_nan() || total <= 0.0 {
        return Err(Error::Empty {
            what: "no face with positive area, or no sample asked for",
        });
    }
    let mut rng = SplitMix64::new(seed);
    let step = total / n as f64;
    let u0 = rng.uniform() * step;
    let mut next = u0;
    let mut k = 0usize;
    let mut cum = 0.0;
    let mut out = SurfaceSamples {
        points: Vec::with_capacity(n),
        normals: Vec::with_capacity(n),
        area: total,
    };
    for_each_triangle(soup, |a, b, c| {
        let area = tri_area(a, b, c);
        cum += area;
        if next >= cum || k >= n {
            return;
        }
        let normal = scale(cross(sub(b, a), sub(c, a)), 0.5 / area);
        while next < cum && k < n {
            out.points
                .push(point_in(a, b, c, rng.uniform(), rng.uniform()));
            out.normals.push(normal);
            k += 1;
            next = u0 + step * k as f64;
        }
    });
    Ok(out)
}

fn tri_area(a: [f64; 3], b: [f64; 3], c: [f64; 3]) -> f64 {
    0.5 * norm(cross(sub(b, a), sub(c, a)))
}

/// The uniform point of triangle `abc` for two uniforms (the square-root map).
fn point_in(a: [f64; 3], b: [f64; 3], c: [f64; 3], u: f64, v: f64) -> [f64; 3] {
    let s = u.sqrt();
    let (wa, wb, wc) = (1.0 - s, s * (1.0 - v), s * v);
    [0, 1, 2].map(|i| wa * a[i] + wb * b[i] + wc * c[i])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn samples_are_area_uniform_and_reproducible() {
        // two triangles, areas 1 and 3: a quarter of the samples on the first
        let soup = PolygonSoup::from_triangles(
            vec![
                [0.0, 0.0, 0.0],
                [2.0, 0.0, 0.0],
                [0.0, 1.0, 0.0],
                [0.0, 0.0, 1.0],
                [6.0, 0.0, 1.0],
                [0.0, 1.0, 1.0],
            ],
            &[[0, 1, 2], [3, 4, 5]],
        );
        let s = sample_surface(&soup, 1000, 3).unwrap();
        assert_eq!(s.len(), 1000);
        assert_eq!(s.area, 4.0);
        let first = s.points.iter().filter(|p| p[2] == 0.0).count();
        // stratified: exactly n·A₁/A up to the one straddling sample
        assert!((first as i64 - 250).abs() <= 1, "{first}");
        for (p, n) in s.points.iter().zip(&s.normals) {
            assert_eq!(*n, [0.0, 0.0, 1.0]);
            let (x, y) = (p[0], p[1]);
            let w = if p[2] == 0.0 { 2.0 } else { 6.0 };
            assert!(x >= 0.0 && y >= 0.0 && x / w + y <= 1.0 + 1e-15);
        }
        assert_eq!(s, sample_surface(&soup, 1000, 3).unwrap());
        assert_ne!(s, sample_surface(&soup, 1000, 4).unwrap());
        assert!(matches!(
            sample_surface(&soup, 0, 3),
            Err(Error::Empty { .. })
        ));
    }

    #[test]
    fn counts_above_the_limit_are_refused_before_any_work() {
        let soup = PolygonSoup::from_triangles(
            vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
            &[[0, 1, 2]],
        );
        // the limit itself is drawn: the refusal starts one above it
        let s = sample_surface(&soup, MAX_SAMPLES, 1).unwrap();
        assert_eq!(s.len(), MAX_SAMPLES);
        drop(s);
        let e = sample_surface(&soup, MAX_SAMPLES + 1, 1).unwrap_err();
        assert_eq!(
            e,
            Error::TooManySamples {
                requested: MAX_SAMPLES + 1,
                limit: MAX_SAMPLES
            }
        );
        assert!(e.to_string().contains("5000001") && e.to_string().contains("5000000"));
        // before the soup is looked at: a malformed soup gets the count error too, and a
        // count near usize::MAX is refused rather than attempted
        let mut bad = soup.clone();
        bad.indices[0] = 7;
        assert!(matches!(
            sample_surface(&bad, usize::MAX, 1),
            Err(Error::TooManySamples { .. })
        ));
    }
}
