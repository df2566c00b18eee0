//! Planar reflection symmetry after Podolak, Shilane, Golovinskiy, Rusinkiewicz &
//! Funkhouser, "A planar-reflective symmetry transform for 3D shapes" (SIGGRAPH 2006): a
//! measure of how well a plane reflects the surface onto itself, the plane that maximises
//! it, the three principal (mutually perpendicular) symmetry planes and their intersection,
//! the centre of symmetry.
//!
//! ```
//! use egregium_shape::symmetry::{symmetry, SymmetryOptions};
//! # let soup = egregium_testkit::torus(32, 16);
//! let s = symmetry(&soup, &SymmetryOptions::default())?;
//! let best = s.planes[0]; // unit normal, offset, score in [0, 1]
//! # assert!(best.score > 0.9);
//! # Ok::<(), egregium_shape::Error>(())
//! ```
//!
//! # The measure
//!
//! The surface is represented by `M` stratified area-uniform samples `y_j` with the unit
//! normals `m_j` of their triangles ([`sample_surface`]); each stands for a disc of radius
//! `r = √(A/M)` in its tangent plane (so the discs cover the surface). A plane `P` with
//! unit normal `n` and offset `d` reflects `x` to `R(x) = x − 2(n·x − d) n`. For a
//! query sample `x_i` (an evenly spread subset of `N` of the `y_j`), let `y` be the sample
//! nearest to `R(x_i)` (kd-tree) and `δ_i` the distance from `R(x_i)` to its disc:
//! `δ² = h² + max(0, t − r)²` with `h` and `t` the normal and tangential parts of
//! `R(x_i) − y`. The **symmetry score** is
//!
//! `S(P) = (1/N) Σᵢ exp(−δᵢ² / 2σ²)`,   `σ = sigma · ρ`,
//!
//! (terms with `|R(x_i) − y| > 5σ + r`, so `δᵢ > 5σ`, taken as 0),
//!
//! `ρ` the RMS distance of the samples from their mean, `sigma` a relative size (default
//! 0.02). `S` is the fraction of the surface (every query stands for the same area) that
//! the reflection maps onto the surface, to within about `σ`, counted softly: 1 for an
//! exactly symmetric surface (up to the disc approximation, ~`κ r²`), about the symmetric
//! fraction for a partly symmetric one. It is Podolak's PRST with a Gaussian kernel in
//! place of the squared distance, which keeps unmatched parts (a cut, a scan's missing
//! side) from dominating.
//!
//! # The search
//!
//! 1. **Voting** (Podolak's Monte Carlo step, here exhaustive over a subset): for every
//!    pair of `V` evenly spread samples whose normals are compatible with being mirror
//!    images (`|R(m_i)·m_j| ≥ 0.7`), the bisector plane of the pair gets a vote in a
//!    plane-space histogram (equal-area bins of the normal's sphere, ~3°, times 40 offset
//!    bins; each plane voted as `(n, d)` and `(−n, −d)` so that no bin border splits a
//!    peak). The peaks of the 3×3×3-smoothed histogram and the three PCA planes through
//!    the sample mean are the candidates.
//! 2. **Refinement**: the candidates with the best coarse score (at `2σ`, on the vote
//!    samples) are refined by iteratively reweighted Gauss–Newton on the point-to-plane
//!    residuals `(R(x_i) − y)·m` with weights `exp(−δᵢ²/2σ'²)` (a reflect–match–refit ICP),
//!    at `σ' = 4σ, 2σ` on the vote samples, each until the step is below 1e-6 or stops
//!    shrinking; the one
//!    that then scores best (vote samples, `σ`) is refined at `σ` on the queries.
//! 3. **Second plane**: 90 planes whose normals are perpendicular to the first (2° apart,
//!    through the sample mean) are scored; the best local maxima are refined with the
//!    normal kept perpendicular. **Third plane**: its normal is fixed, `n₃ = n₁ × n₂`;
//!    only its offset is refined. The three are returned by decreasing score.
//! 4. **Centre of symmetry**: the intersection of the three planes, `Σ_k d_k n_k`.
//!
//! Everything is deterministic: fixed seeds, no hashing, ties broken by index; the same
//! soup and options give the same result bit for bit.

use egregium_core::PolygonSoup;

use crate::error::Error;
use crate::linalg::{
    Mat3, add, any_perpendicular, cross, dot, norm, normalized, scale, sub, symmetric_eigen,
};
use crate::sample::{SurfaceSamples, sample_surface};
use egregium_spatial::KdTree;

/// A plane `{x : normal · x = offset}`.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Plane {
    /// The unit normal. A plane has no side: results give it with its largest-magnitude
    /// component positive.
    pub normal: [f64; 3],
    /// The signed distance of the plane from the origin along the normal.
    pub offset: f64,
}

impl Plane {
    /// The plane through `point` with the direction `normal` (normalised here; it must not
    /// be zero, or the plane is NaN).
    pub fn through(point: [f64; 3], normal: [f64; 3]) -> Self {
        let n = normalized(normal);
        Self {
            normal: n,
            offset: dot(n, point),
        }
    }

    /// `normal · p − offset`: positive on the side the normal points to.
    #[inline]
    pub fn signed_distance(&self, p: [f64; 3]) -> f64 {
        dot(self.normal, p) - self.offset
    }

    /// The mirror image of `p` in the plane.
    #[inline]
    pub fn reflect(&self, p: [f64; 3]) -> [f64; 3] {
        sub(p, scale(self.normal, 2.0 * self.signed_distance(p)))
    }

    /// The angle between the two planes' normals in radians, in `[0, π/2]` (sides
    /// ignored).
    pub fn angle_to(&self, other: &Plane) -> f64 {
        // atan2 of |n × m| and |n · m| is accurate for small angles, where acos is not
        let c = dot(self.normal, other.normal).abs();
        norm(cross(self.normal, other.normal)).atan2(c)
    }

    /// The same plane with the normal's largest-magnitude component positive (the first
    /// such component on ties).
    pub fn canonical(self) -> Self {
        let n = self.normal;
        let k = (0..3).fold(0, |k, i| if n[i].abs() > n[k].abs() { i } else { k });
        if n[k] < 0.0 {
            Self {
                normal: scale(n, -1.0),
                offset: -self.offset,
            }
        } else {
            self
        }
    }
}

/// A plane and its symmetry score `S` (see the module notes), in `[0, 1]`.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct ScoredPlane {
    /// The plane.
    pub plane: Plane,
    /// Its symmetry score at the measure's `σ`: 1 is perfect symmetry.
    pub score: f64,
}

/// Options of the symmetry measure and search. The defaults find planes to ~0.1° on
/// meshes of any size in well under a second.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SymmetryOptions {
    /// `M`, the surface samples that stand for the surface (kd-tree). Default 20 000, at
    /// most [`MAX_SAMPLES`](crate::sample::MAX_SAMPLES).
    pub samples: usize,
    /// `N`, the query samples reflected and matched (an evenly spread subset of the
    /// surface samples). Default 4 000.
    pub queries: usize,
    /// `V`, the samples whose pairs vote for candidate planes (`V²/2` pairs). Default
    /// 1 000, at most [`MAX_VOTE_SAMPLES`].
    pub vote_samples: usize,
    /// `σ` relative to the RMS radius `ρ` of the surface about its centroid: the distance
    /// within which a reflected sample counts as on the surface. Default 0.02.
    pub sigma: f64,
    /// How many of the best candidates go through the coarse refinement stages (the
    /// second plane takes at most 3). Default 4.
    pub refine: usize,
    /// Most Gauss–Newton iterations at each of the three `σ` stages. Default 30.
    pub max_iterations: usize,
    /// The seed of the surface sampling. Default a fixed constant.
    pub seed: u64,
}

impl Default for SymmetryOptions {
    fn default() -> Self {
        Self {
            samples: 20_000,
            queries: 4_000,
            vote_samples: 1_000,
            sigma: 0.02,
            refine: 4,
            max_iterations: 30,
            seed: 0x5EED_5EED_0F57_7E7A,
        }
    }
}

/// The three principal symmetry planes and the centre of symmetry.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Symmetry {
    /// Mutually perpendicular planes by decreasing score; `planes[0]` is the plane of
    /// maximal symmetry found.
    pub planes: [ScoredPlane; 3],
    /// The point where the three planes meet.
    pub center: [f64; 3],
    /// The absolute `σ` of the scores (input units).
    pub sigma: f64,
}

/// Which planes a refinement may move to.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Constraint {
    /// Any plane.
    Free,
    /// Planes whose normal is perpendicular to this unit vector.
    PerpendicularTo([f64; 3]),
    /// Planes parallel to the start: only the offset moves.
    FixedNormal,
}

/// The symmetry measure of one surface: its samples and their kd-tree, built once and
/// queried for any number of planes.
#[derive(Clone, Debug)]
pub struct SymmetryMeasure {
    samples: SurfaceSamples,
    tree: KdTree,
    queries: Vec<usize>,
    votes: Vec<usize>,
    mean: [f64; 3],
    rms: f64,
    rmax: f64,
    disc: f64,
    opts: SymmetryOptions,
}

/// Histogram resolution of the plane space: normal `z` bins (equal area), azimuth bins,
/// offset bins.
const BINS: [usize; 3] = [48, 96, 40];
/// Vote peaks kept as candidates (besides the PCA planes).
const PEAKS: usize = 10;
/// Second-plane scan: this many normals over 180°.
const SCAN: usize = 90;
/// Reflected samples farther than this many `σ` from every sample count 0 (the Gaussian
/// is `< 4e-6` there); the bound keeps their nearest-neighbour searches short.
const CUTOFF: f64 = 5.0;
/// `|R(m_i)·m_j|` below this: the pair's normals cannot be mirror images (45°).
const NORMAL_COMPAT: f64 = 0.7;

/// The most [`SymmetryOptions::vote_samples`]: the vote visits every pair, so its time
/// grows with `V²`: 2·10⁸ pairs at the limit, 400 times the default's 5·10⁵. (`V` is
/// also at most the number of samples drawn.)
pub const MAX_VOTE_SAMPLES: usize = 20_000;

impl SymmetryMeasure {
    /// Samples the surface and builds the kd-tree.
    ///
    /// # Errors
    /// As [`sample_surface`]: more than [`MAX_SAMPLES`](crate::sample::MAX_SAMPLES)
    /// `samples` ([`Error::TooManySamples`]), invalid soup, non-finite coordinates, no area; also
    /// [`Error::Empty`] when `samples`, `queries` or `vote_samples` is 0,
    /// [`Error::InvalidOption`] when `sigma` is not positive and finite or `vote_samples`
    /// exceeds [`MAX_VOTE_SAMPLES`], and [`Error::ZeroSize`] when the samples all lie at
    /// one point.
    pub fn new(soup: &PolygonSoup, opts: &SymmetryOptions) -> Result<Self, Error> {
        if !(opts.sigma > 0.0 && opts.sigma.is_finite()) {
            return Err(Error::InvalidOption {
                option: "sigma",
                value: opts.sigma,
                requirement: "positive and finite",
            });
        }
        if opts.vote_samples > MAX_VOTE_SAMPLES {
            return Err(Error::InvalidOption {
                option: "vote_samples",
                value: opts.vote_samples as f64,
                requirement: "at most MAX_VOTE_SAMPLES = 20000 (the vote is quadratic in it)",
            });
        }
        if opts.queries == 0 || opts.vote_samples == 0 {
            return Err(Error::Empty {
                what: "no query or vote sample asked for",
            });
        }
        let samples = sample_surface(soup, opts.samples, opts.seed)?;
        let m = samples.len();
        let mut mean = [0.0; 3];
        for p in &samples.points {
            mean = add(mean, *p);
        }
        mean = scale(mean, 1.0 / m as f64);
        let (mut ss, mut rmax) = (0.0, 0.0f64);
        for p in &samples.points {
            let d = sub(*p, mean);
            ss += dot(d, d);
            rmax = rmax.max(dot(d, d));
        }
        let rms = (ss / m as f64).sqrt();
        if !(rms > 0.0 && rms.is_finite()) {
            return Err(Error::ZeroSize { which: "input" });
        }
        let spread = |k: usize| -> Vec<usize> { (0..k.min(m)).map(|i| i * m / k.min(m)).collect() };
        Ok(Self {
            tree: KdTree::new(&samples.points)?,
            queries: spread(opts.queries),
            votes: spread(opts.vote_samples),
            disc: (samples.area / m as f64).sqrt(),
            samples,
            mean,
            rms,
            rmax: rmax.sqrt(),
            opts: *opts,
        })
    }

    /// The absolute `σ` of the scores, `sigma · ρ`.
    pub fn sigma(&self) -> f64 {
        self.opts.sigma * self.rms
    }

    /// The RMS distance `ρ` of the surface samples from their mean.
    pub fn rms_radius(&self) -> f64 {
        self.rms
    }

    /// The mean of the surface samples (≈ the area centroid).
    pub fn mean(&self) -> [f64; 3] {
        self.mean
    }

    /// The symmetry score `S(P)` of a plane (module notes), in `[0, 1]`.
    pub fn score(&self, plane: &Plane) -> f64 {
        self.score_with(plane, &self.queries, self.sigma())
    }

    fn score_with(&self, plane: &Plane, idx: &[usize], sigma: f64) -> f64 {
        let k = -0.5 / (sigma * sigma);
        let s: f64 = idx
            .iter()
            .filter_map(|&i| self.residual(plane.reflect(self.samples.points[i]), sigma))
            .map(|(_, _, d2)| (k * d2).exp())
            .sum();
        s / idx.len() as f64
    }

    /// For a reflected point `q`: the nearest sample's position and normal and `δ²`, the
    /// squared distance from `q` to that sample's disc; `None` when no sample is within
    /// `CUTOFF·σ + r` (then `δ > CUTOFF·σ`: the point counts 0).
    #[inline]
    fn residual(&self, q: [f64; 3], sigma: f64) -> Option<([f64; 3], [f64; 3], f64)> {
        let reach = CUTOFF * sigma + self.disc;
        let j = self.tree.nearest_within(q, reach)?.index as usize;
        let (y, m) = (self.samples.points[j], self.samples.normals[j]);
        let e = sub(q, y);
        let h = dot(e, m);
        let t = (dot(e, e) - h * h).max(0.0).sqrt();
        let out = (t - self.disc).max(0.0);
        Some((y, m, h * h + out * out))
    }

    /// Refines a plane to a local maximum of the score by reweighted Gauss–Newton on the
    /// point-to-plane residuals at `σ' = 4σ, 2σ` (on the vote samples) and `σ` (on the query
    /// samples; module notes), within `constraint`
    /// (for [`Constraint::PerpendicularTo`] the start's normal should be perpendicular
    /// already; it is projected). Returns the refined plane (canonical sign) and its score.
    pub fn refine(&self, plane: Plane, constraint: Constraint) -> ScoredPlane {
        self.refine_fine(self.refine_coarse(plane, constraint), constraint)
    }

    /// The wide stages, `4σ` and `2σ` on the vote samples: they only bring the plane into
    /// the final basin.
    fn refine_coarse(&self, plane: Plane, constraint: Constraint) -> Plane {
        let p = constrain(plane, constraint);
        let p = self.iterate(p, &self.votes, 4.0 * self.sigma(), constraint);
        self.iterate(p, &self.votes, 2.0 * self.sigma(), constraint)
    }

    /// The final stage at `σ` on the queries, and the score.
    fn refine_fine(&self, plane: Plane, constraint: Constraint) -> ScoredPlane {
        let p = self.iterate(plane, &self.queries, self.sigma(), constraint);
        let plane = p.canonical();
        ScoredPlane {
            plane,
            score: self.score(&plane),
        }
    }

    /// Gauss–Newton steps at one `σ` until the step is below 1e-6 (radians, and offset
    /// in units of ρ: far below what the samples determine), or stops shrinking after the
    /// third (the iteration no longer contracts: on a plane of poor symmetry the matches
    /// keep switching and further steps only wander), or `max_iterations`.
    fn iterate(&self, mut p: Plane, idx: &[usize], sigma: f64, constraint: Constraint) -> Plane {
        let mut last = f64::INFINITY;
        for k in 0..self.opts.max_iterations {
            let Some((next, change)) = self.step(&p, idx, sigma, constraint) else {
                break;
            };
            p = next;
            if change < 1e-6 || (k >= 2 && change >= last) {
                break;
            }
            last = change;
        }
        p
    }

    /// Refines every start through the coarse stages, and the one that then scores best
    /// (on the vote samples at `σ`; ties: the earlier) through the final stage.
    fn best_of(&self, starts: &[Plane], constraint: Constraint) -> Option<ScoredPlane> {
        let mut best: Option<(f64, Plane)> = None;
        for &start in starts {
            let p = self.refine_coarse(start, constraint);
            let s = self.score_with(&p, &self.votes, self.sigma());
            if best.is_none_or(|(b, _)| s > b) {
                best = Some((s, p));
            }
        }
        best.map(|(_, p)| self.refine_fine(p, constraint))
    }

    /// One Gauss–Newton step; the new plane and the size of the change (radians + offset
    /// change / ρ), or `None` when no query matches.
    fn step(
        &self,
        p: &Plane,
        idx: &[usize],
        sigma: f64,
        constraint: Constraint,
    ) -> Option<(Plane, f64)> {
        let n = p.normal;
        let u = match constraint {
            Constraint::PerpendicularTo(a) => normalized(cross(a, n)),
            _ => any_perpendicular(n),
        };
        let w = cross(n, u);
        // parameters (a, b, c): n ← n + a u + b w, d ← d + c·ρ (scaled so that the three
        // are comparable); the constraint zeroes the columns it freezes
        let free = match constraint {
            Constraint::Free => [true, true, true],
            Constraint::PerpendicularTo(_) => [true, false, true],
            Constraint::FixedNormal => [false, false, true],
        };
        // the plane about the sample mean, `n·(x − c) = e`, keeps the normal's rotation
        // from moving the plane far away when the shape is far from the origin
        let c = self.mean;
        let e = p.offset - dot(n, c);
        let k = -0.5 / (sigma * sigma);
        let mut jtj: Mat3 = [[0.0; 3]; 3];
        let mut jtr = [0.0; 3];
        let mut total = 0.0;
        for &i in idx {
            let x = sub(self.samples.points[i], c);
            let s = dot(n, x) - e;
            let q = add(c, sub(x, scale(n, 2.0 * s)));
            let Some((y, m, d2)) = self.residual(q, sigma) else {
                continue;
            };
            let wt = (k * d2).exp();
            let r = dot(sub(q, y), m);
            // dR = −2[(x·dn − de) n + s dn]: its component along m per parameter
            let (nm, um, wm) = (dot(n, m), dot(u, m), dot(w, m));
            let g = [
                -2.0 * (dot(x, u) * nm + s * um),
                -2.0 * (dot(x, w) * nm + s * wm),
                2.0 * self.rms * nm,
            ];
            let g = [0, 1, 2].map(|c| if free[c] { g[c] } else { 0.0 });
            for a in 0..3 {
                jtr[a] += wt * g[a] * r;
                for b in 0..3 {
                    jtj[a][b] += wt * g[a] * g[b];
                }
            }
            total += wt;
        }
        if total <= 0.0 {
            return None;
        }
        let delta = solve_psd(&jtj, scale(jtr, -1.0));
        // a Gauss–Newton step far outside the linear range is cut back
        let len = norm(delta);
        let delta = if len > 0.1 {
            scale(delta, 0.1 / len)
        } else {
            delta
        };
        let moved = add(n, add(scale(u, delta[0]), scale(w, delta[1])));
        let normal = normalized(moved);
        let next = Plane {
            normal,
            offset: e + delta[2] * self.rms + dot(normal, c),
        };
        Some((constrain(next, constraint), len))
    }

    /// The three principal symmetry planes and the centre of symmetry (module notes).
    pub fn detect(&self) -> Symmetry {
        let first = self.best_first();
        let n1 = first.plane.normal;
        let second = self.best_perpendicular(n1);
        let n3 = normalized(cross(n1, second.plane.normal));
        let third = self.refine(Plane::through(self.mean, n3), Constraint::FixedNormal);
        let mut planes = [first, second, third];
        // stable: equal scores keep the construction order
        planes.sort_by(|a, b| b.score.total_cmp(&a.score));
        let center = planes.iter().fold([0.0; 3], |c, p| {
            add(c, scale(p.plane.normal, p.plane.offset))
        });
        Symmetry {
            planes,
            center,
            sigma: self.sigma(),
        }
    }

    /// The plane of maximal symmetry: candidates from votes and PCA, the best refined.
    fn best_first(&self) -> ScoredPlane {
        let mut cands = self.vote();
        cands.extend(self.pca_planes());
        let coarse = 2.0 * self.sigma();
        let mut scored: Vec<(f64, usize)> = cands
            .iter()
            .enumerate()
            .map(|(i, p)| (self.score_with(p, &self.votes, coarse), i))
            .collect();
        scored.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
        let starts: Vec<Plane> = scored
            .iter()
            .take(self.opts.refine.max(1))
            .map(|&(_, i)| cands[i])
            .collect();
        self.best_of(&starts, Constraint::Free)
            .unwrap_or(ScoredPlane {
                plane: Plane::through(self.mean, [1.0, 0.0, 0.0]),
                score: 0.0,
            })
    }

    /// The best plane whose normal is perpendicular to `n1`.
    fn best_perpendicular(&self, n1: [f64; 3]) -> ScoredPlane {
        let u = any_perpendicular(n1);
        let w = cross(n1, u);
        let coarse = 2.0 * self.sigma();
        let planes: Vec<Plane> = (0..SCAN)
            .map(|k| {
                let t = std::f64::consts::PI * k as f64 / SCAN as f64;
                Plane::through(self.mean, add(scale(u, t.cos()), scale(w, t.sin())))
            })
            .collect();
        let s: Vec<f64> = planes
            .iter()
            .map(|p| self.score_with(p, &self.votes, coarse))
            .collect();
        // local maxima on the circle of normals (k = SCAN is k = 0 again)
        let mut peaks: Vec<usize> = (0..SCAN)
            .filter(|&k| s[k] >= s[(k + SCAN - 1) % SCAN] && s[k] >= s[(k + 1) % SCAN])
            .collect();
        peaks.sort_by(|&a, &b| s[b].total_cmp(&s[a]).then(a.cmp(&b)));
        let starts: Vec<Plane> = peaks
            .iter()
            .take(self.opts.refine.clamp(1, 3))
            .map(|&k| planes[k])
            .collect();
        self.best_of(&starts, Constraint::PerpendicularTo(n1))
            .unwrap_or(ScoredPlane {
                plane: planes[0].canonical(),
                score: s[0],
            })
    }

    /// The planes through the sample mean perpendicular to the principal axes.
    fn pca_planes(&self) -> Vec<Plane> {
        let mut c: Mat3 = [[0.0; 3]; 3];
        for p in &self.samples.points {
            let d = sub(*p, self.mean);
            for a in 0..3 {
                for b in 0..3 {
                    c[a][b] += d[a] * d[b];
                }
            }
        }
        symmetric_eigen(&c)
            .vectors
            .iter()
            .map(|e| Plane::through(self.mean, *e))
            .collect()
    }

    /// The peaks of the bisector-plane histogram of the vote samples' pairs.
    fn vote(&self) -> Vec<Plane> {
        let [nz, np, nd] = BINS;
        let mut hist = vec![0u32; nz * np * nd];
        let bin = |n: [f64; 3], d: f64| -> usize {
            let iz = (((n[2] + 1.0) * 0.5 * nz as f64) as usize).min(nz - 1);
            let phi = n[1].atan2(n[0]) + std::f64::consts::PI;
            let ip = ((phi / std::f64::consts::TAU * np as f64) as usize).min(np - 1);
            let t = (d / self.rmax + 1.0) * 0.5 * nd as f64;
            let id = (t.max(0.0) as usize).min(nd - 1);
            (iz * np + ip) * nd + id
        };
        let (pts, nrm) = (&self.samples.points, &self.samples.normals);
        let tiny = 1e-9 * self.rms;
        for (a, &i) in self.votes.iter().enumerate() {
            for &j in &self.votes[a + 1..] {
                let v = sub(pts[j], pts[i]);
                let len = norm(v);
                if len <= tiny {
                    continue;
                }
                let n = scale(v, 1.0 / len);
                let rm = sub(nrm[i], scale(n, 2.0 * dot(n, nrm[i])));
                if dot(rm, nrm[j]).abs() < NORMAL_COMPAT {
                    continue;
                }
                let mid = scale(add(pts[i], pts[j]), 0.5);
                let d = dot(n, sub(mid, self.mean));
                hist[bin(n, d)] += 1;
                hist[bin(scale(n, -1.0), -d)] += 1;
            }
        }
        let smooth = smooth_histogram(&hist);
        let mut peaks: Vec<(u32, usize)> = (0..hist.len())
            .filter(|&b| smooth[b] > 0 && is_peak(&smooth, b))
            .map(|b| (smooth[b], b))
            .collect();
        peaks.sort_by(|a, b| b.0.cmp(&a.0).then(a.1.cmp(&b.1)));
        let mut out: Vec<Plane> = Vec::new();
        for &(_, b) in &peaks {
            let p = self.bin_plane(b).canonical();
            let dup = out
                .iter()
                .any(|q| p.angle_to(q) < 0.1 && (p.offset - q.offset).abs() < 0.1 * self.rms);
            if !dup {
                out.push(p);
            }
            if out.len() == PEAKS {
                break;
            }
        }
        out
    }

    /// The plane at the centre of histogram bin `b`.
    fn bin_plane(&self, b: usize) -> Plane {
        let [_, np, nd] = BINS;
        let (iz, ip, id) = (b / (np * nd), (b / nd) % np, b % nd);
        let z = -1.0 + (iz as f64 + 0.5) * 2.0 / BINS[0] as f64;
        let phi = -std::f64::consts::PI + (ip as f64 + 0.5) * std::f64::consts::TAU / np as f64;
        let r = (1.0 - z * z).max(0.0).sqrt();
        let n = [r * phi.cos(), r * phi.sin(), z];
        let d = (-1.0 + (id as f64 + 0.5) * 2.0 / nd as f64) * self.rmax;
        Plane {
            normal: n,
            offset: dot(n, self.mean) + d,
        }
    }
}

/// Finds the principal symmetry planes and the centre of symmetry of a surface: samples it
/// ([`SymmetryMeasure::new`]) and searches ([`SymmetryMeasure::detect`]); see the module
/// notes for the measure and the search. Faces are fan-triangulated from their first corner;
/// unreferenced vertices take no part. ~0.5 s for 100 k faces with the default options
/// (2.9 G instructions; the cost is set by the sample counts, hardly by the mesh size).
///
/// # Errors
/// As [`SymmetryMeasure::new`].
pub fn symmetry(soup: &PolygonSoup, opts: &SymmetryOptions) -> Result<Symmetry, Error> {
    Ok(SymmetryMeasure::new(soup, opts)?.detect())
}

/// The plane moved back into the constraint after rounding.
fn constrain(p: Plane, c: Constraint) -> Plane {
    match c {
        Constraint::PerpendicularTo(a) => {
            let n = sub(p.normal, scale(a, dot(a, p.normal)));
            Plane {
                normal: normalized(n),
                offset: p.offset,
            }
        }
        _ => p,
    }
}

/// Solves `A x = b` for a symmetric positive semi-definite `A`, ignoring directions whose
/// eigenvalue is below `1e-12` of the largest (the frozen or unobservable parameters).
fn solve_psd(a: &Mat3, b: [f64; 3]) -> [f64; 3] {
    let e = symmetric_eigen(a);
    let top = e.values[0];
    let mut x = [0.0; 3];
    if top.is_nan() || top <= 0.0 {
        return x;
    }
    for k in 0..3 {
        if e.values[k] > 1e-12 * top {
            x = add(x, scale(e.vectors[k], dot(e.vectors[k], b) / e.values[k]));
        }
    }
    x
}

/// The histogram summed over each bin's 3×3×3 neighbourhood (azimuth wraps).
fn smooth_histogram(h: &[u32]) -> Vec<u32> {
    let [nz, np, nd] = BINS;
    let mut out = vec![0u32; h.len()];
    for iz in 0..nz {
        for ip in 0..np {
            for id in 0..nd {
                let mut s = 0u32;
                for (jz, jp, jd) in neighbours(iz, ip, id) {
                    s += h[(jz * np + jp) * nd + jd];
                }
                out[(iz * np + ip) * nd + id] = s;
            }
        }
    }
    out
}

/// Whether bin `b` is a local maximum of `s` (ties: the lower index wins).
fn is_peak(s: &[u32], b: usize) -> bool {
    let [_, np, nd] = BINS;
    let (iz, ip, id) = (b / (np * nd), (b / nd) % np, b % nd);
    neighbours(iz, ip, id).all(|(jz, jp, jd)| {
        let c = (jz * np + jp) * nd + jd;
        c == b || s[c] < s[b] || (s[c] == s[b] && b < c)
    })
}

/// The bins of the 3×3×3 neighbourhood (itself included), azimuth wrapping, `z` and
/// offset clamped.
fn neighbours(iz: usize, ip: usize, id: usize) -> impl Iterator<Item = (usize, usize, usize)> {
    let [nz, np, nd] = BINS;
    let range = |i: usize, n: usize| i.saturating_sub(1)..(i + 2).min(n);
    range(iz, nz).flat_map(move |jz| {
        (0..3).flat_map(move |dp| {
            let jp = (ip + np + dp - 1) % np;
            range(id, nd).map(move |jd| (jz, jp, jd))
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reflection_and_angles() {
        let p = Plane::through([1.0, 0.0, 0.0], [2.0, 0.0, 0.0]);
        assert_eq!(p.reflect([3.0, 1.0, 2.0]), [-1.0, 1.0, 2.0]);
        assert_eq!(p.signed_distance([3.0, 1.0, 2.0]), 2.0);
        let q = Plane::through([0.0; 3], [-1.0, 1e-9, 0.0]);
        assert!((p.angle_to(&q) - 1e-9).abs() < 1e-20);
        let c = q.canonical();
        assert!(c.normal[0] > 0.0);
        assert_eq!(c.offset, -q.offset);
    }

    #[test]
    fn psd_solve_ignores_frozen_directions() {
        let a = [[2.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 4.0]];
        assert_eq!(solve_psd(&a, [2.0, 5.0, 2.0]), [1.0, 0.0, 0.5]);
    }
}
