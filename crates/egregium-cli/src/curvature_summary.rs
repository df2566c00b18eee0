//! The curvature summary that `curvature --json` prints and `analyze` reports under
//! `curvature`: one definition for both.

use egregium_geom::{NormalFallback, PointClass, SoupCurvatures, Undefined};
use serde::Serialize;

use crate::numbers::num;
use crate::report::Section;
use crate::stats::Stats;

/// The discrete Gauss–Bonnet check.
#[derive(Debug, Serialize)]
pub struct GaussBonnet {
    total_angle_defect: f64,
    euler_characteristic: i64,
    two_pi_chi: f64,
    error: f64,
}

/// What `curvature --json` prints (and `analyze` reports under `curvature`).
#[derive(Debug, Serialize)]
pub struct CurvatureSummary {
    input: String,
    n_vertices: usize,
    n_unreferenced_vertices: usize,
    n_zero_area_vertices: usize,
    n_normal_fallbacks: usize,
    /// The vertices counted in `n_normal_fallbacks`, ascending, with the normal taken.
    normal_fallbacks: Vec<FallbackVertex>,
    n_split_vertices: usize,
    gaussian: Stats,
    mean: Stats,
    angle_defect: Stats,
    area: Stats,
    k1: Stats,
    k2: Stats,
    classes: ClassCounts,
    gauss_bonnet: GaussBonnet,
}

/// How many vertices fall in each point class (`undefined`: k1/k2 are NaN).
#[derive(Debug, Default, Serialize)]
pub struct ClassCounts {
    elliptic: usize,
    hyperbolic: usize,
    parabolic: usize,
    planar: usize,
    umbilic: usize,
    undefined: usize,
}

impl ClassCounts {
    /// The counts as one line of a human report.
    fn line(&self) -> String {
        format!(
            "{} elliptic, {} hyperbolic, {} parabolic, {} planar, {} umbilic, {} undefined",
            self.elliptic,
            self.hyperbolic,
            self.parabolic,
            self.planar,
            self.umbilic,
            self.undefined
        )
    }

    fn of(classes: &[Option<PointClass>]) -> Self {
        let mut c = Self::default();
        for k in classes {
            *match k {
                Some(PointClass::Elliptic) => &mut c.elliptic,
                Some(PointClass::Hyperbolic) => &mut c.hyperbolic,
                Some(PointClass::Parabolic) => &mut c.parabolic,
                Some(PointClass::Planar) => &mut c.planar,
                Some(PointClass::Umbilic) => &mut c.umbilic,
                None => &mut c.undefined,
            } += 1;
        }
        c
    }
}

/// A vertex whose mean curvature used a fallback normal.
#[derive(Debug, Serialize)]
pub struct FallbackVertex {
    vertex: u32,
    /// `angle_weighted`, `largest_face` or `no_face`.
    normal: &'static str,
}

impl CurvatureSummary {
    /// The summary of a soup's curvatures.
    pub fn new(input: String, sc: &SoupCurvatures) -> Self {
        let c = &sc.curvatures;
        let count = |w: Undefined| c.undefined.iter().filter(|(_, x)| *x == w).count();
        let (total, chi) = (sc.total_angle_defect, sc.euler_characteristic);
        let two_pi_chi = std::f64::consts::TAU * chi as f64;
        Self {
            input,
            n_vertices: c.mean.len(),
            n_unreferenced_vertices: count(Undefined::Isolated),
            n_zero_area_vertices: count(Undefined::ZeroArea),
            n_normal_fallbacks: c.normal_fallbacks.len(),
            normal_fallbacks: c
                .normal_fallbacks
                .iter()
                .map(|&(v, why)| FallbackVertex {
                    vertex: v.0,
                    normal: match why {
                        NormalFallback::AngleWeighted => "angle_weighted",
                        NormalFallback::LargestFace => "largest_face",
                        NormalFallback::NoFace => "no_face",
                    },
                })
                .collect(),
            n_split_vertices: sc.n_split_vertices,
            gaussian: Stats::of(&c.gaussian),
            mean: Stats::of(&c.mean),
            angle_defect: Stats::of(&c.angle_defect),
            area: Stats::of(&c.area),
            k1: Stats::of(&sc.principal.k1),
            k2: Stats::of(&sc.principal.k2),
            classes: ClassCounts::of(&sc.class),
            gauss_bonnet: GaussBonnet {
                total_angle_defect: total,
                euler_characteristic: chi,
                two_pi_chi,
                error: total - two_pi_chi,
            },
        }
    }

    /// The "Curvature" section of a human report.
    pub fn section(&self) -> Section {
        let range = |s: &Stats| match (s.min, s.p50, s.max) {
            (Some(lo), Some(mid), Some(hi)) => {
                format!("{} / {} / {}", num(lo), num(mid), num(hi))
            }
            _ => "none".to_owned(),
        };
        let g = &self.gauss_bonnet;
        Section::new("Curvature")
            .line("Gaussian min / median / max", range(&self.gaussian))
            .line("mean min / median / max", range(&self.mean))
            .line("k1 min / median / max", range(&self.k1))
            .line("k2 min / median / max", range(&self.k2))
            .line("point classes", self.classes.line())
            .line(
                "Gauss-Bonnet",
                format!(
                    "total angle defect {} = 2π·χ {} (χ = {}, error {})",
                    num(g.total_angle_defect),
                    num(g.two_pi_chi),
                    g.euler_characteristic,
                    num(g.error)
                ),
            )
            .line(
                "vertices without a value",
                format!(
                    "{} unreferenced, {} zero-area",
                    self.n_unreferenced_vertices, self.n_zero_area_vertices,
                ),
            )
            .line(
                "fallback normals",
                format!(
                    "{} vertices (area-weighted normal cancels)",
                    self.n_normal_fallbacks
                ),
            )
    }
}
