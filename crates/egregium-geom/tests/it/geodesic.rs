//! Geodesic distances: the heat method against analytic distances (plane, sphere) with the
//! error falling under refinement, its boundary treatment, multiple sources, components,
//! and its accuracy against libigl's exact (MMP) distances next to potpourri3d's.

use egregium_core::{PolygonSoup, VertexId};
use egregium_geom::{
    GeodesicMethod, HeatBoundary, HeatGeodesics, HeatLaplacian, HeatOptions, RobustOptions,
    TriangleMesh, graph_distances, heat_distances, robust_intrinsic, soup_geodesic,
};
use egregium_testkit::{grid, icosphere};

use crate::read;

/// The `n × n` grid of [`grid`] scaled onto the square [−1, 1]², with the centre vertex.
fn square(n: u32) -> (PolygonSoup, VertexId) {
    let mut s = grid(n, n);
    let k = 2.0 / n as f64;
    for p in &mut s.positions {
        *p = [p[0] * k - 1.0, p[1] * k - 1.0, 0.0];
    }
    (s, VertexId((n / 2) * (n + 1) + n / 2))
}

fn mean(x: impl Iterator<Item = f64>) -> f64 {
    let (s, c) = x.fold((0.0, 0usize), |(s, c), v| (s + v, c + 1));
    s / c as f64
}

/// Mean and max |d − exact| over the vertices where `keep` holds.
fn errors(d: &[f64], exact: &[f64], keep: impl Fn(usize) -> bool) -> (f64, f64) {
    let e: Vec<f64> = (0..d.len())
        .filter(|&v| keep(v))
        .map(|v| (d[v] - exact[v]).abs())
        .collect();
    (
        mean(e.iter().copied()),
        e.iter().copied().fold(0.0, f64::max),
    )
}

/// Least-squares slope of log(err) against log(h).
fn slope(h: &[f64], e: &[f64]) -> f64 {
    let x: Vec<f64> = h.iter().map(|v| v.ln()).collect();
    let y: Vec<f64> = e.iter().map(|v| v.ln()).collect();
    let (mx, my) = (mean(x.iter().copied()), mean(y.iter().copied()));
    let sxy: f64 = x.iter().zip(&y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx).powi(2)).sum();
    sxy / sxx
}

fn heat(tm: &TriangleMesh, sources: &[u32], boundary: HeatBoundary) -> Vec<f64> {
    let g = tm.geometry().unwrap();
    let opts = HeatOptions {
        boundary,
        ..HeatOptions::default()
    };
    let src: Vec<VertexId> = sources.iter().map(|&s| VertexId(s)).collect();
    heat_distances(&g, &src, &opts).unwrap()
}

fn mean_edge(tm: &TriangleMesh) -> f64 {
    let g = tm.geometry().unwrap();
    g.edge_lengths().iter().sum::<f64>() / g.edge_lengths().len() as f64
}

/// Heat distance from the centre of the square against the Euclidean distance.
fn plane_errors(n: u32, b: HeatBoundary) -> ((f64, f64), (f64, f64)) {
    let (s, c) = square(n);
    let tm = TriangleMesh::from_soup(&s).unwrap();
    let exact: Vec<f64> = tm.positions.iter().map(|q| q[0].hypot(q[1])).collect();
    let d = heat(&tm, &[c.0], b);
    assert_eq!(d[c.idx()], 0.0, "the source is the minimum");
    let on_boundary = |v: usize| tm.mesh.is_boundary_vertex(VertexId(v as u32));
    (
        errors(&d, &exact, |_| true),
        errors(&d, &exact, on_boundary),
    )
}

#[test]
fn plane_distance_converges_to_euclidean() {
    let ns = [16u32, 32, 64, 128];
    let e: Vec<f64> = ns
        .iter()
        .map(|&n| plane_errors(n, HeatBoundary::Average).0.0)
        .collect();
    let h: Vec<f64> = ns.iter().map(|&n| 2.0 / n as f64).collect();
    // Observed mean errors 0.020, 0.0137, 0.0108, 0.0095 (distances up to √2): falling at
    // every step, slope ≈ 0.36 (t = h² smooths the cone tip at the source, whose error
    // decays slowly on this anisotropic grid, all diagonals one way).
    assert!(e.windows(2).all(|w| w[1] < w[0]), "{e:?}");
    let k = slope(&h, &e);
    assert!(k > 0.3, "slope {k}, errors {e:?}");
    assert!(e[3] < 0.01, "{e:?}");
}

#[test]
fn average_boundary_beats_neumann_near_the_boundary() {
    for n in [16, 32, 64] {
        let (_, avg) = plane_errors(n, HeatBoundary::Average);
        let (_, neu) = plane_errors(n, HeatBoundary::Neumann);
        // Observed mean boundary errors 0.028 vs 0.042 (n = 16), 0.020 vs 0.029, 0.017 vs
        // 0.021: the paper's averaging cancels much of the Neumann bias.
        assert!(
            avg.0 < 0.9 * neu.0,
            "n = {n}: average {avg:?}, Neumann {neu:?}"
        );
    }
}

/// Great-circle distances r·acos(p·q / r²) from vertex 0 of an icosphere of radius `r`.
fn sphere_error(level: u32, r: f64) -> (f64, f64) {
    let tm = TriangleMesh::from_soup(&icosphere(level, r)).unwrap();
    let p0 = tm.positions[0];
    let exact: Vec<f64> = tm
        .positions
        .iter()
        .map(|q| {
            let c = (q[0] * p0[0] + q[1] * p0[1] + q[2] * p0[2]) / (r * r);
            r * c.clamp(-1.0, 1.0).acos()
        })
        .collect();
    let d = heat(&tm, &[0], HeatBoundary::Average);
    (errors(&d, &exact, |_| true).0 / r, mean_edge(&tm) / r)
}

#[test]
fn sphere_distance_converges_to_great_circles() {
    for r in [1.0, 3.5] {
        let (e, h): (Vec<f64>, Vec<f64>) = (1..=5).map(|l| sphere_error(l, r)).unzip();
        // Observed mean errors / r: 0.096, 0.045, 0.023, 0.013, 0.0086, slope ≈ 0.9.
        assert!(e.windows(2).all(|w| w[1] < w[0]), "{e:?}");
        let k = slope(&h, &e);
        assert!(k > 0.75, "slope {k}, errors {e:?}");
        assert!(e[4] < 0.01, "{e:?}");
    }
}

#[test]
fn distances_scale_with_the_mesh() {
    let base = icosphere(3, 1.0);
    let d1 = heat(
        &TriangleMesh::from_soup(&base).unwrap(),
        &[5],
        HeatBoundary::Average,
    );
    for s in [1e-8, 1e8] {
        let mut soup = base.clone();
        for p in &mut soup.positions {
            *p = p.map(|x| x * s);
        }
        let ds = heat(
            &TriangleMesh::from_soup(&soup).unwrap(),
            &[5],
            HeatBoundary::Average,
        );
        for (a, b) in d1.iter().zip(&ds) {
            // Every step is scale-covariant; only rounding differs.
            assert!((b / s - a).abs() < 1e-9 * (1.0 + a), "{a} vs {}", b / s);
        }
    }
}

#[test]
fn many_sources_give_the_minimum() {
    let tm = TriangleMesh::from_soup(&icosphere(4, 1.0)).unwrap();
    let g = tm.geometry().unwrap();
    let solver = HeatGeodesics::new(&g, &HeatOptions::default()).unwrap();
    let (a, b) = (VertexId(0), VertexId(1500));
    let da = solver.distance(&[a]).unwrap();
    let db = solver.distance(&[b]).unwrap();
    let dab = solver.distance(&[a, b, a]).unwrap();
    // The solver object and the one-shot wrapper agree exactly.
    assert_eq!(
        da,
        heat_distances(&g, &[a], &HeatOptions::default()).unwrap()
    );
    let h = mean_edge(&tm);
    let err = (0..da.len())
        .map(|v| (dab[v] - da[v].min(db[v])).abs())
        .fold(0.0, f64::max);
    // The heat method is not exactly a minimum: the heat of the two sources mixes where
    // their fronts meet, which rounds the ridge of the distance over about √t = h;
    // observed max deviation 1.2 h there (mean edge h = 0.075 on the unit sphere).
    assert!(err < 2.0 * h, "max |d_ab − min(d_a, d_b)| = {err}, h = {h}");
    // Symmetry: d_a(b) ≈ d_b(a) to discretization error.
    assert!((da[b.idx()] - db[a.idx()]).abs() < 0.5 * h);
    // Dijkstra: exactly the minimum.
    let ga = graph_distances(&g, &[a]).unwrap();
    let gb = graph_distances(&g, &[b]).unwrap();
    let gab = graph_distances(&g, &[b, a]).unwrap();
    for v in 0..ga.len() {
        assert_eq!(gab[v], ga[v].min(gb[v]));
        // The edge path is never shorter than the true geodesic, which the heat distance
        // approximates to within a few percent here.
        assert!(ga[v] >= da[v] * 0.95 - h);
    }
    // Same path both ways, its lengths summed in opposite orders: equal up to rounding.
    assert!((ga[b.idx()] - gb[a.idx()]).abs() < 1e-12 * ga[b.idx()]);
}

#[test]
fn other_components_are_unreachable() {
    let (mut s, _) = square(8);
    let n = s.positions.len() as u32;
    let second = square(8).0;
    s.positions
        .extend(second.positions.iter().map(|p| [p[0] + 5.0, p[1], p[2]]));
    let tris: Vec<[u32; 3]> = (0..second.n_faces())
        .map(|f| {
            let p = second.polygon(f);
            [p[0] + n, p[1] + n, p[2] + n]
        })
        .collect();
    let mut all: Vec<[u32; 3]> = (0..s.n_faces())
        .map(|f| {
            let p = s.polygon(f);
            [p[0], p[1], p[2]]
        })
        .collect();
    all.extend(tris);
    let soup = PolygonSoup::from_triangles(s.positions, &all);
    let tm = TriangleMesh::from_soup(&soup).unwrap();
    for b in [
        HeatBoundary::Average,
        HeatBoundary::Dirichlet,
        HeatBoundary::Neumann,
    ] {
        let d = heat(&tm, &[3], b);
        assert!(d[..n as usize].iter().all(|x| x.is_finite()));
        assert!(d[n as usize..].iter().all(|x| *x == f64::INFINITY));
        // Sources in both components: both finite.
        let d2 = heat(&tm, &[3, n + 3], b);
        assert!(d2.iter().all(|x| x.is_finite()));
        assert_eq!(d2[n as usize + 3], 0.0);
    }
    let g = tm.geometry().unwrap();
    let d = graph_distances(&g, &[VertexId(3)]).unwrap();
    assert!(d[n as usize..].iter().all(|x| *x == f64::INFINITY));
}

/// Two squares touching at one corner (a non-manifold vertex): the robust heat method
/// (on the soup's own vertices) reaches the second square through the shared corner, the
/// cotan one (on the half-edge mesh, which splits that vertex into two fans) does not.
#[test]
fn robust_heat_passes_through_a_nonmanifold_vertex() {
    let (a, _) = square(8);
    let n = a.positions.len() as u32;
    let corner = n - 1;
    let mut positions = a.positions.clone();
    positions.extend(a.positions.iter().map(|p| [p[0] + 2.0, p[1] + 2.0, p[2]]));
    assert_eq!(positions[corner as usize], positions[n as usize]);
    let shift = |v: u32| if v == 0 { corner } else { v + n };
    let mut tris: Vec<[u32; 3]> = (0..a.n_faces())
        .map(|f| [a.polygon(f)[0], a.polygon(f)[1], a.polygon(f)[2]])
        .collect();
    let second: Vec<[u32; 3]> = tris.iter().map(|t| t.map(shift)).collect();
    tris.extend(second);
    let soup = PolygonSoup::from_triangles(positions, &tris);
    let far = (2 * n - 1) as usize;
    let robust = soup_heat(&soup, HeatLaplacian::Robust);
    assert!(
        robust[n as usize].is_nan(),
        "the replaced corner is unreferenced"
    );
    let exact = 4.0 * 2f64.sqrt();
    assert!(
        (robust[far] - exact).abs() < 0.05 * exact,
        "{}",
        robust[far]
    );
    // The cotangent Laplacian of the file's vertices joins the pinch too (libigl's
    // operator); on the split mesh the second square is a component of its own.
    let cotan = soup_heat(&soup, HeatLaplacian::Cotan);
    assert!((cotan[far] - exact).abs() < 0.05 * exact, "{}", cotan[far]);
    let tm = TriangleMesh::from_soup(&soup).unwrap();
    let g = tm.geometry().unwrap();
    let opts = HeatOptions {
        laplacian: HeatLaplacian::Cotan,
        ..HeatOptions::default()
    };
    let split = heat_distances(g.split(), &[VertexId(0)], &opts).unwrap();
    assert_eq!(split[far], f64::INFINITY);
    for v in 0..n as usize {
        assert!(
            (robust[v] - cotan[v]).abs() < 0.05,
            "{v}: {} {}",
            robust[v],
            cotan[v]
        );
    }
}

#[test]
fn boundary_sources_and_degenerate_faces_give_no_nan() {
    // A source on the boundary: the Dirichlet heat vanishes, Neumann's is used.
    let (s, _) = square(8);
    let tm = TriangleMesh::from_soup(&s).unwrap();
    let exact: Vec<f64> = tm
        .positions
        .iter()
        .map(|q| (q[0] + 1.0).hypot(q[1] + 1.0))
        .collect();
    for b in [HeatBoundary::Dirichlet, HeatBoundary::Average] {
        let d = heat(&tm, &[0], b);
        let (mean_err, _) = errors(&d, &exact, |_| true);
        // Observed ≈ 0.05 on distances up to 2√2 with h = 1/4.
        assert!(mean_err < 0.1, "{b:?}: {mean_err}");
    }
    // A zero-area triangle hanging on a boundary edge: its midpoint vertex is in no
    // non-degenerate face: +∞ with the cotangent Laplacian (documented); the robust one
    // (the default) mollifies the face and reaches it. Everything else is finite.
    let mut s = grid(3, 3);
    s.positions.push([0.5, 0.0, 0.0]);
    let mut f: Vec<[u32; 3]> = (0..s.n_faces())
        .map(|i| {
            let p = s.polygon(i);
            [p[0], p[1], p[2]]
        })
        .collect();
    f.push([1, 16, 0]);
    let tm = TriangleMesh::from_soup(&PolygonSoup::from_triangles(s.positions, &f)).unwrap();
    let d = heat(&tm, &[5], HeatBoundary::Average);
    assert!(d.iter().all(|x| x.is_finite()), "{d:?}");
    let g = tm.geometry().unwrap();
    let cotan = HeatOptions {
        laplacian: HeatLaplacian::Cotan,
        ..HeatOptions::default()
    };
    let d = heat_distances(&g, &[VertexId(5)], &cotan).unwrap();
    assert!(d[..16].iter().all(|x| x.is_finite()));
    assert_eq!(d[16], f64::INFINITY);
    let bad = HeatOptions {
        time_factor: 0.0,
        ..HeatOptions::default()
    };
    assert!(matches!(
        HeatGeodesics::new(&g, &bad),
        Err(egregium_geom::Error::HeatInput { .. })
    ));
    // Shifts that are not definite in floating point, or that make it no distance.
    for poisson_shift in [-1.0, 1e-20, 1e-300, 0.5, 1e300, f64::NAN] {
        let bad = HeatOptions {
            poisson_shift,
            ..HeatOptions::default()
        };
        match HeatGeodesics::new(&g, &bad) {
            Err(e @ egregium_geom::Error::HeatInput { .. }) => {
                assert!(e.to_string().contains("Poisson shift"), "{e}")
            }
            r => panic!("{poisson_shift}: {r:?}"),
        }
    }
}

/// Heat distances from input vertex 0 of `soup` with `laplacian` and default options.
fn soup_heat(soup: &PolygonSoup, laplacian: HeatLaplacian) -> Vec<f64> {
    let opts = HeatOptions {
        laplacian,
        ..HeatOptions::default()
    };
    soup_geodesic(soup, &[0], &GeodesicMethod::Heat(opts)).unwrap()
}

/// Exact (libigl MMP) and potpourri3d heat distances from several sources, on a sample of
/// the input vertices (`tests/data/reference/geom/geodesic_<mesh>.csv`).
struct PeerReference {
    soup: PolygonSoup,
    /// The sampled input vertices.
    rows: Vec<usize>,
    /// Per source: (source vertex, exact distances on `rows`, potpourri3d's on `rows`).
    sources: Vec<(u32, Vec<f64>, Vec<f64>)>,
}

/// The reference of `mesh` (in `tests/data` or `../shared/meshes`; `None` when absent).
fn peer_reference(mesh: &str) -> Option<PeerReference> {
    let shared = egregium_testkit::shared_meshes().map(|d| d.join(mesh));
    let path = std::iter::once(egregium_testkit::data(mesh))
        .chain(shared)
        .find(|p| p.is_file())?;
    let stem = mesh.rsplit_once('.').unwrap().0;
    let csv = egregium_testkit::data(&format!("reference/geom/geodesic_{stem}.csv"));
    let text = std::fs::read_to_string(&csv).unwrap_or_else(|e| panic!("{csv:?}: {e}"));
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let mut columns = vec![vec![]; header.len()];
    for line in lines {
        for (c, x) in line.split(',').enumerate() {
            columns[c].push(x.parse::<f64>().unwrap());
        }
    }
    let rows = columns[0].iter().map(|&v| v as usize).collect();
    let sources = (1..header.len())
        .step_by(2)
        .map(|c| {
            let s = header[c].strip_prefix("exact_").unwrap().parse().unwrap();
            (s, columns[c].clone(), columns[c + 1].clone())
        })
        .collect();
    Some(PeerReference {
        soup: read(&path),
        rows,
        sources,
    })
}

impl PeerReference {
    /// The values of `d` (one per input vertex) on the sampled rows.
    fn sample(&self, d: &[f64]) -> Vec<f64> {
        self.rows.iter().map(|&v| d[v]).collect()
    }
}

/// Mean and max relative error of `d` against `exact` (aligned slices) where the exact
/// distance is positive.
fn relative_errors(d: &[f64], exact: &[f64]) -> (f64, f64) {
    let r: Vec<f64> = d
        .iter()
        .zip(exact)
        .filter(|(_, e)| **e > 0.0)
        .map(|(x, e)| (x - e).abs() / e)
        .collect();
    (mean(r.iter().copied()), max_or_nan(r.iter().copied()))
}

/// The largest value, NaN if any is NaN (where `f64::max` would drop it).
fn max_or_nan(x: impl Iterator<Item = f64>) -> f64 {
    x.fold(0.0, |m, v| {
        if v.is_nan() || m.is_nan() {
            f64::NAN
        } else {
            m.max(v)
        }
    })
}

/// The meshes with exact reference distances: spot and fertility are those of the peers'
/// own results (`../shared/peers/results`); the rest were added for boundaries (bunny's
/// holes, face's long boundary), genus (torus), a non-manifold vertex (cow), needles
/// (adis16480) and size (igea, 134 k vertices, one source: MMP took 27 min).
const PEER_MESHES: [&str; 8] = [
    "spot.obj",
    "fertility.off",
    "torus_binary.stl",
    "cow.obj",
    "adis16480_ascii.stl",
    "bunny_ascii.ply",
    "face.obj",
    "igea.ply",
];

/// Per source, the (mean, max) relative errors of ours with `opts` and of potpourri3d's.
fn errors_per_source(r: &PeerReference, opts: HeatOptions) -> Vec<[(f64, f64); 2]> {
    let solver = SoupSolver::new(&r.soup, opts);
    r.sources
        .iter()
        .map(|(s, exact, pp3d)| {
            let d = r.sample(&solver.distance(*s));
            [relative_errors(&d, exact), relative_errors(pp3d, exact)]
        })
        .collect()
}

/// One robust heat factorization of a soup on its own vertices, as [`soup_geodesic`] does
/// it, queried once per source.
struct SoupSolver(HeatGeodesics);

impl SoupSolver {
    fn new(soup: &PolygonSoup, opts: HeatOptions) -> Self {
        assert_eq!(opts.laplacian, HeatLaplacian::Robust);
        let (tris, _) = soup.fan_triangles();
        let idt = robust_intrinsic(&soup.positions, &tris, &RobustOptions::default()).unwrap();
        Self(HeatGeodesics::from_operators(&idt.heat_operators(), &opts).unwrap())
    }

    /// Distances per input vertex from input vertex `s` (unreferenced ones are not read).
    fn distance(&self, s: u32) -> Vec<f64> {
        self.0.distance(&[VertexId(s)]).unwrap()
    }
}

/// With geometry-central's Poisson shift and the Neumann heat, our robust heat method is
/// potpourri3d's: the same distances to 1e-8 of the largest one (measured: at most
/// 4.6e-9, the reference's 9 digits) on all 8 sources of the clean meshes. This checks the
/// whole pipeline against theirs (tufted cover, mollification, flips, time step, gradient,
/// divergence).
#[test]
fn shifted_neumann_reproduces_potpourri3d() {
    let opts = HeatOptions {
        boundary: HeatBoundary::Neumann,
        poisson_shift: 1e-6,
        ..HeatOptions::default()
    };
    for mesh in ["spot.obj", "fertility.off", "torus_binary.stl", "cow.obj"] {
        let r = peer_reference(mesh).unwrap();
        let solver = SoupSolver::new(&r.soup, opts);
        for (s, exact, pp3d) in &r.sources {
            let d = solver.distance(*s);
            let scale = exact.iter().copied().fold(0.0, f64::max);
            let worst = max_or_nan(
                r.sample(&d)
                    .iter()
                    .zip(pp3d)
                    .filter(|(_, p)| p.is_finite())
                    .map(|(x, p)| (x - p).abs()),
            );
            eprintln!(
                "{mesh} source {s}: max |ours − potpourri3d| = {:.2e} of the largest distance",
                worst / scale
            );
            assert!(
                worst <= 1e-8 * scale,
                "{mesh} source {s}: {worst} vs {scale}"
            );
        }
    }
}

/// Mean over the sources of each (mean, max) relative error: ours with `opts`, potpourri3d.
fn mean_errors(r: &PeerReference, opts: HeatOptions) -> [(f64, f64); 2] {
    let e = errors_per_source(r, opts);
    let avg = |k: usize| {
        let n = e.len() as f64;
        (
            e.iter().map(|x| x[k].0).sum::<f64>() / n,
            e.iter().map(|x| x[k].1).sum::<f64>() / n,
        )
    };
    [avg(0), avg(1)]
}

/// Our default heat distances against libigl's exact (MMP) ones next to potpourri3d's: per
/// mesh, the mean over its sources of the mean and of the max relative error on the
/// sampled rows. Measured (mean %, max; ours / potpourri3d):
///
/// | mesh | ours | potpourri3d |
/// |---|---|---|
/// | spot | 1.58103, 0.21224 | 1.58216, 0.21223 |
/// | cow | 2.78270, 0.20639 | 2.78349, 0.20638 |
/// | adis16480 (needles) | 10.86719, 0.67114 | 10.90392, 0.68926 |
/// | face (long boundary) | 1.63910, 0.09963 | 1.64536, 0.10021 |
/// | igea (134 k vertices) | 0.50346, 0.04418 | 0.64946, 0.04491 |
/// | fertility | 2.77959, 0.16903 | 2.77348, 0.16903 |
/// | torus | 2.36656, 0.17465 | 2.36375, 0.17465 |
/// | bunny (five holes) | 0.86629, 0.08588 | 0.83771, 0.08651 |
///
/// The two differ only in the Poisson step (potpourri3d's `L + 1e-6 I`, see
/// [`shifted_neumann_reproduces_potpourri3d`]) and the boundary condition (potpourri3d's
/// is Neumann, ours the paper's average). The shift damps the distance's smooth part, by
/// more on finer meshes: it happens to help where the heat method overestimates
/// (fertility, torus: potpourri3d ahead by 0.22 % and 0.12 % of the error) and costs it
/// 29 % on igea. On bunny the average boundary condition is what trails (by 3.4 %; with
/// Neumann ours is 0.84254, 0.6 % behind): sources near its holes lose heat to the
/// Dirichlet half. Asserted: at least as accurate on the first five (the max error is the
/// source's first ring, a tie to 1e-4 on the closed meshes), and the measured gap as a
/// ceiling on the last three, so that it cannot grow unnoticed.
#[test]
fn accuracy_against_exact_distances_next_to_potpourri3d() {
    let ceiling = |mesh: &str| match mesh {
        "fertility.off" => 1.0025,
        "torus_binary.stl" => 1.0015,
        "bunny_ascii.ply" => 1.036,
        _ => 1.0,
    };
    let mut worse = vec![];
    for mesh in PEER_MESHES {
        let Some(r) = peer_reference(mesh) else {
            continue;
        };
        let [ours, pp3d] = mean_errors(&r, HeatOptions::default());
        eprintln!(
            "{mesh}: ours {:.5} %, {:.5}; potpourri3d {:.5} %, {:.5}",
            100.0 * ours.0,
            ours.1,
            100.0 * pp3d.0,
            pp3d.1
        );
        let c = ceiling(mesh);
        if !(ours.0 <= c * pp3d.0 && ours.1 <= c.max(1.0 + 1e-4) * pp3d.1) {
            worse.push(format!("{mesh}: {ours:?} vs {pp3d:?}"));
        }
    }
    assert!(worse.is_empty(), "{worse:?}");
}

/// The exact Poisson solve keeps converging under refinement where geometry-central's
/// shift `L + 1e-6 I` stalls: on icospheres (levels 3–7, 642 to 163 842 vertices) the
/// mean relative error against the great-circle distance falls at every level with the
/// exact solve, while with the shift it rises from level 6 on and ends above ours
/// (measured: 0.393 % vs 0.623 % at level 7).
#[test]
fn exact_poisson_converges_where_the_shift_stalls() {
    let error = |level: u32, poisson_shift: f64| {
        let soup = icosphere(level, 1.0);
        let opts = HeatOptions {
            poisson_shift,
            ..HeatOptions::default()
        };
        let d = SoupSolver::new(&soup, opts).distance(0);
        let s = soup.positions[0];
        mean(soup.positions.iter().zip(&d).skip(1).map(|(p, d)| {
            let exact = (p[0] * s[0] + p[1] * s[1] + p[2] * s[2])
                .clamp(-1.0, 1.0)
                .acos();
            (d - exact).abs() / exact
        }))
    };
    let exact: Vec<f64> = (3..=7).map(|l| error(l, 0.0)).collect();
    let shifted: Vec<f64> = (3..=7).map(|l| error(l, 1e-6)).collect();
    eprintln!("exact {exact:?}\nshifted {shifted:?}");
    assert!(exact.windows(2).all(|w| w[1] < w[0]), "{exact:?}");
    assert!(shifted[4] > shifted[3], "{shifted:?}");
    assert!(shifted[4] > 1.5 * exact[4], "{shifted:?} {exact:?}");
}

/// On a mesh that is already intrinsic Delaunay and needs no mollification (an
/// icosphere, closed; the flat grid, with boundary) the robust triangulation is the mesh
/// itself, twice: the distances equal the cotan ones to rounding, which checks the
/// factor 2 of the doubled cover and the boundary and time step carried over.
#[test]
fn robust_equals_cotan_on_a_delaunay_mesh() {
    let sphere = TriangleMesh::from_soup(&icosphere(3, 1.0)).unwrap();
    let (plane, centre) = square(12);
    let plane = TriangleMesh::from_soup(&plane).unwrap();
    for (tm, src) in [(&sphere, VertexId(0)), (&plane, centre)] {
        let g = tm.geometry().unwrap();
        for boundary in [HeatBoundary::Average, HeatBoundary::Dirichlet] {
            let run = |laplacian| {
                let opts = HeatOptions {
                    laplacian,
                    boundary,
                    ..HeatOptions::default()
                };
                heat_distances(&g, &[src], &opts).unwrap()
            };
            let (c, r) = (run(HeatLaplacian::Cotan), run(HeatLaplacian::Robust));
            let scale = c.iter().copied().fold(0.0, f64::max);
            for v in 0..c.len() {
                assert!(
                    (c[v] - r[v]).abs() <= 1e-12 * scale,
                    "{v}: {} vs {}",
                    c[v],
                    r[v]
                );
            }
        }
    }
}

/// The bad meshes of `../shared/meshes` (when present): needle and zero-area faces
/// (adis16480), non-manifold edges and vertices with many components (truck, suzanne,
/// cow): no NaN, +∞ exactly where the edge graph does not reach, and the heat distance
/// below the edge-path length (up to discretization error).
#[test]
fn bad_meshes_give_finite_or_infinite_values() {
    for name in ["adis16480_ascii.stl", "truck.obj", "suzanne.obj", "cow.obj"] {
        let Some(tm) = crate::shared_mesh(name) else {
            continue;
        };
        let g = tm.geometry().unwrap();
        let d = heat_distances(&g, &[VertexId(0)], &HeatOptions::default()).unwrap();
        let e = graph_distances(&g, &[VertexId(0)]).unwrap();
        let h = mean_edge(&tm);
        for v in 0..d.len() {
            assert!(!d[v].is_nan(), "{name}: vertex {v}");
            assert_eq!(d[v].is_finite(), e[v].is_finite(), "{name}: vertex {v}");
            if e[v].is_finite() {
                // Observed heat / graph ≤ 1.0 on these meshes, plus a few h at the source.
                assert!(
                    d[v] <= 1.05 * e[v] + 2.0 * h,
                    "{name}: {v}: {} vs {}",
                    d[v],
                    e[v]
                );
            }
        }
    }
}

/// A closed surface whose file winds one face the other way is still closed: the file's
/// cotangent Laplacian and mass do not depend on the winding (libigl's neither, nor its
/// `boundary_facets`), so the cotan heat method must give the distances of the consistently
/// wound surface, with no boundary (the half-edge mesh cuts the flipped face's edges and
/// splits its corners into fans of their own, which are open: no file vertex is on the
/// boundary for that).
#[test]
fn a_flipped_face_is_no_boundary() {
    let s = icosphere(3, 1.0);
    let mut flipped = s.clone();
    let k = flipped.offsets[7] as usize;
    flipped.indices.swap(k + 1, k + 2);
    let (a, b) = (
        TriangleMesh::from_soup(&s).unwrap(),
        TriangleMesh::from_soup(&flipped).unwrap(),
    );
    assert!(b.report.n_split_vertices > 0, "the flip is cut in the mesh");
    let (ga, gb) = (a.geometry().unwrap(), b.geometry().unwrap());
    assert!(gb.boundary_vertices().iter().all(|&x| !x), "closed");
    let opts = HeatOptions {
        laplacian: HeatLaplacian::Cotan,
        ..HeatOptions::default()
    };
    let src = [VertexId(0)];
    let da = heat_distances(&ga, &src, &opts).unwrap();
    let db = heat_distances(&gb, &src, &opts).unwrap();
    for (v, (x, y)) in da.iter().zip(&db).enumerate() {
        // The same operators summed in another order: rounding of the two solves only.
        assert!((x - y).abs() <= 1e-12, "vertex {v}: {x} vs {y}");
    }
    // On an open grid the boundary stays the outer one, with a face flipped inside or at
    // the border.
    let s = grid(6, 5);
    let ga_mesh = TriangleMesh::from_soup(&s).unwrap();
    let want = ga_mesh.geometry().unwrap().boundary_vertices().to_vec();
    assert_eq!(want.iter().filter(|&&x| x).count(), 2 * (6 + 5));
    for f in [0, 27] {
        let mut flipped = s.clone();
        let k = flipped.offsets[f] as usize;
        flipped.indices.swap(k + 1, k + 2);
        let tm = TriangleMesh::from_soup(&flipped).unwrap();
        assert_eq!(tm.geometry().unwrap().boundary_vertices(), want, "face {f}");
    }
}
