//! Limit positions: where the last level's vertices go after infinitely many more levels,
//! from the schemes' limit masks (the left eigenvectors of eigenvalue 1 of the local
//! subdivision matrices).
//!
//! | vertex | Loop (Loop 1987; Hoppe et al. 1994) | Catmull–Clark (Halstead et al. 1993) |
//! |---|---|---|
//! | smooth (≤ 1 sharp edge), valence n | `(ε v + Σ vᵢ)/(ε + n)`, `ε = 3/(8β)` | `(n² v + 4 Σ eᵢ + Σ dᵢ)/(n(n + 5))`, `dᵢ` the quads' opposite corners |
//! | crease (2 sharp edges to a, b) | `(a + 4v + b)/6`, the cubic B-spline's | the same |
//! | corner (≥ 3 sharp edges, or a sharp vertex) | `v` | `v` |
//! | dart (1 sharp edge) | the limit of the dart's own local subdivision matrix | the same |
//!
//! A dart's one sharp edge changes its ring's edge points, so neither the smooth mask nor a
//! closed form serves: its mask is the vertex's row of `Sᵏ` for the dart's local
//! subdivision matrix `S` (Loop: the vertex and its ring; Catmull–Clark: the vertex, its
//! ring and the quads' opposite corners), iterated until it stops changing (the error
//! falls as the subdominant eigenvalue, ≤ 0.7, per step; 200 steps), once per valence.
//!
//! Bilinear and midpoint are linear: their limit is the control mesh. Every sharpness left
//! must be infinite (a semi-sharp crease or corner changes its rule in a later level: an
//! error says so), and the Catmull–Clark mask needs quads around every smooth vertex (one
//! level makes them). Tested against deep subdivision (tests/it/limit.rs).
//!
//! Limit normals ([`Subdivision::limit_normals`](crate::Subdivision::limit_normals)) come
//! from the tangent masks of the same eigenanalysis at smooth interior vertices (no sharp edge, one closed fan of faces, valence ≥ 3): Loop
//! `t₁ = Σ cos(2πi/n) pᵢ`, `t₂ = Σ sin(2πi/n) pᵢ` over the ring in order (Hoppe et al.
//! 1994); Catmull–Clark `t₁ = Σ Aₙ cos(2πi/n) eᵢ + (cos(2πi/n) + cos(2π(i+1)/n)) fᵢ` and
//! `t₂` with sines, `Aₙ = 1 + cos(2π/n) + cos(π/n) √(2(9 + cos(2π/n)))` (Halstead et al.
//! 1993), `fᵢ` the quad corner between edges `i` and `i + 1`; the normal is `t₁ × t₂`
//! normalized, outward for counter-clockwise faces. Elsewhere (boundaries, creases,
//! corners, darts, where the limit surface is not smooth or needs another mask) it is NaN.

use crate::error::Error;
use crate::subdivide::{LoopWeights, Scheme, loop_beta};
use crate::tags::{Corner, Crease};
use crate::topology::{EdgeTable, Faces};

/// What is sharp in one level: its crease and corner tags and the vertices made corners.
#[derive(Clone, Copy)]
pub(crate) struct Sharp<'a> {
    pub creases: &'a [Crease],
    pub corners: &'a [Corner],
    pub forced: &'a [u32],
}

/// The limit positions of the vertices of one level (`t`: its edges).
pub(crate) fn limit_positions(
    p: &[[f64; 3]],
    faces: &Faces<'_>,
    t: &EdgeTable,
    tags: &Sharp<'_>,
    scheme: Scheme,
    weights: LoopWeights,
) -> Result<Vec<[f64; 3]>, Error> {
    let Sharp {
        creases,
        corners,
        forced,
    } = *tags;
    if matches!(scheme, Scheme::Bilinear | Scheme::Midpoint) {
        return Ok(p.to_vec());
    }
    if let Some(c) = creases.iter().find(|c| c.sharpness.is_finite()) {
        return Err(Error::NoLimit(format!(
            "edge {:?} has semi-sharp sharpness {} left; subdivide ⌈{}⌉ more level(s) first",
            c.edge, c.sharpness, c.sharpness
        )));
    }
    if let Some(c) = corners.iter().find(|c| c.sharpness.is_finite()) {
        return Err(Error::NoLimit(format!(
            "vertex {} has semi-sharp sharpness {} left; subdivide ⌈{}⌉ more level(s) first",
            c.vertex, c.sharpness, c.sharpness
        )));
    }
    let nv = p.len();
    let mut sharp: Vec<bool> = (0..t.n_edges())
        .map(|e| t.is_topologically_sharp(e))
        .collect();
    for c in creases {
        if let Some(e) = t.find(c.edge[0], c.edge[1]) {
            sharp[e as usize] = true;
        }
    }
    let mut corner = vec![false; nv];
    for c in corners {
        corner[c.vertex as usize] = true;
    }
    for &v in forced {
        corner[v as usize] = true;
    }
    // per vertex: Σ neighbours, Σ sharp neighbours, counts
    let mut nbr = vec![[0.0f64; 3]; nv];
    let mut sharp_sum = vec![[0.0f64; 3]; nv];
    let mut counts = vec![[0u32; 2]; nv];
    for (e, &[a, b]) in t.verts.iter().enumerate() {
        for (v, o) in [(a, b), (b, a)] {
            let (v, q) = (v as usize, p[o as usize]);
            counts[v][0] += 1;
            for i in 0..3 {
                nbr[v][i] += q[i];
            }
            if sharp[e] {
                counts[v][1] += 1;
                for i in 0..3 {
                    sharp_sum[v][i] += q[i];
                }
            }
        }
    }
    // Catmull–Clark: Σ of the opposite corners of the quads at each vertex, and whether a
    // face at it is not a quad
    let mut diag = Vec::new();
    let mut not_quad = Vec::new();
    if scheme == Scheme::CatmullClark {
        diag = vec![[0.0f64; 3]; nv];
        not_quad = vec![false; nv];
        for f in 0..faces.n_faces() {
            let q = faces.face(f);
            for (k, &v) in q.iter().enumerate() {
                if q.len() == 4 {
                    let d = p[q[(k + 2) % 4] as usize];
                    for i in 0..3 {
                        diag[v as usize][i] += d[i];
                    }
                } else {
                    not_quad[v as usize] = true;
                }
            }
        }
    }
    let mut out = Vec::with_capacity(nv);
    let darts: Vec<usize> = (0..nv)
        .filter(|&v| !corner[v] && counts[v][1] == 1 && counts[v][0] > 1)
        .collect();
    let dart_rings = rings(faces, &darts, t, &sharp, scheme)?;
    let mut masks: std::collections::BTreeMap<usize, Vec<f64>> = Default::default();
    let mut next_dart = 0;
    for v in 0..nv {
        let [deg, n_sharp] = counts[v];
        let pv = p[v];
        let x = if corner[v] || n_sharp > 2 || deg == 0 {
            pv
        } else if next_dart < darts.len() && darts[next_dart] == v {
            let ring = &dart_rings[next_dart];
            next_dart += 1;
            let n = deg as usize;
            let mask = masks
                .entry(n)
                .or_insert_with(|| dart_mask(n, scheme, weights));
            let mut x = [0.0; 3];
            for (w, &u) in mask.iter().zip(std::iter::once(&(v as u32)).chain(ring)) {
                for i in 0..3 {
                    x[i] += w * p[u as usize][i];
                }
            }
            x
        } else if n_sharp == 2 {
            let s = sharp_sum[v];
            [0, 1, 2].map(|i| (4.0 * pv[i] + s[i]) / 6.0)
        } else if scheme == Scheme::Loop {
            let n = f64::from(deg);
            let eps = 3.0 / (8.0 * loop_beta(deg, weights));
            [0, 1, 2].map(|i| (eps * pv[i] + nbr[v][i]) / (eps + n))
        } else {
            if not_quad[v] {
                return Err(Error::NoLimit(format!(
                    "vertex {v} has a face that is not a quad; the Catmull–Clark limit mask needs one level first"
                )));
            }
            let n = f64::from(deg);
            [0, 1, 2].map(|i| (n * n * pv[i] + 4.0 * nbr[v][i] + diag[v][i]) / (n * (n + 5.0)))
        };
        out.push(x);
    }
    Ok(out)
}

/// The limit normals of one level's vertices (control positions `p`, edges `t`): unit vectors at
/// smooth interior vertices, `[NaN; 3]` elsewhere (see the [module](self) docs).
pub(crate) fn limit_normals(
    p: &[[f64; 3]],
    faces: &Faces<'_>,
    t: &EdgeTable,
    tags: &Sharp<'_>,
    scheme: Scheme,
) -> Vec<[f64; 3]> {
    let Sharp {
        creases,
        corners,
        forced,
    } = *tags;
    let nv = p.len();
    let nan = [f64::NAN; 3];
    if !matches!(scheme, Scheme::Loop | Scheme::CatmullClark) {
        return vec![nan; nv];
    }
    let mut smooth = vec![true; nv];
    for (e, &[a, b]) in t.verts.iter().enumerate() {
        if t.is_topologically_sharp(e) {
            smooth[a as usize] = false;
            smooth[b as usize] = false;
        }
    }
    for c in creases {
        smooth[c.edge[0] as usize] = false;
        smooth[c.edge[1] as usize] = false;
    }
    for c in corners {
        smooth[c.vertex as usize] = false;
    }
    for &v in forced {
        smooth[v as usize] = false;
    }
    // per vertex: (after v, opposite corner or MAX, before v) of each face at it
    let mut sides: Vec<Vec<[u32; 3]>> = vec![Vec::new(); nv];
    for f in 0..faces.n_faces() {
        let q = faces.face(f);
        for (k, &v) in q.iter().enumerate() {
            if !smooth[v as usize] {
                continue;
            }
            if scheme == Scheme::CatmullClark && q.len() != 4 {
                smooth[v as usize] = false;
                continue;
            }
            let opposite = if q.len() == 4 {
                q[(k + 2) % 4]
            } else {
                u32::MAX
            };
            sides[v as usize].push([
                q[(k + 1) % q.len()],
                opposite,
                q[(k + q.len() - 1) % q.len()],
            ]);
        }
    }
    (0..nv)
        .map(|v| {
            let s = &sides[v];
            if !smooth[v] || s.len() < 3 {
                return nan;
            }
            let n = s.len();
            let Some((ring, opposite)) = fan(s, s[0][0]) else {
                return nan;
            };
            let (mut t1, mut t2) = ([0.0; 3], [0.0; 3]);
            let nf = n as f64;
            let angle = |i: usize| 2.0 * std::f64::consts::PI * i as f64 / nf;
            let an = 1.0
                + angle(1).cos()
                + (std::f64::consts::PI / nf).cos() * (2.0 * (9.0 + angle(1).cos())).sqrt();
            for i in 0..n {
                let (c, sn) = (angle(i).cos(), angle(i).sin());
                let e = p[ring[i] as usize];
                let (we1, we2) = if scheme == Scheme::Loop {
                    (c, sn)
                } else {
                    (an * c, an * sn)
                };
                for k in 0..3 {
                    t1[k] += we1 * e[k];
                    t2[k] += we2 * e[k];
                }
                if scheme == Scheme::CatmullClark {
                    let f = p[opposite[i] as usize];
                    let (wf1, wf2) = (c + angle(i + 1).cos(), sn + angle(i + 1).sin());
                    for k in 0..3 {
                        t1[k] += wf1 * f[k];
                        t2[k] += wf2 * f[k];
                    }
                }
            }
            let nrm = [
                t1[1] * t2[2] - t1[2] * t2[1],
                t1[2] * t2[0] - t1[0] * t2[2],
                t1[0] * t2[1] - t1[1] * t2[0],
            ];
            let len = (nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2]).sqrt();
            if len > 0.0 { nrm.map(|x| x / len) } else { nan }
        })
        .collect()
}

/// For each dart, its ring in order from its sharp neighbour (Loop: the n neighbours;
/// Catmull–Clark: the n neighbours, then the n quads' opposite corners, quad i between
/// neighbours i and i + 1).
fn rings(
    faces: &Faces<'_>,
    darts: &[usize],
    t: &EdgeTable,
    sharp: &[bool],
    scheme: Scheme,
) -> Result<Vec<Vec<u32>>, Error> {
    if darts.is_empty() {
        return Ok(Vec::new());
    }
    let mut slot = std::collections::HashMap::new();
    for (i, &v) in darts.iter().enumerate() {
        slot.insert(v as u32, i);
    }
    // per dart: (neighbour after v, the opposite corner, neighbour before v) per face
    let mut sides: Vec<Vec<[u32; 3]>> = vec![Vec::new(); darts.len()];
    for f in 0..faces.n_faces() {
        let q = faces.face(f);
        for (k, v) in q.iter().enumerate() {
            if let Some(&i) = slot.get(v) {
                let k1 = q[(k + 1) % q.len()];
                let km = q[(k + q.len() - 1) % q.len()];
                if scheme == Scheme::CatmullClark && q.len() != 4 {
                    return Err(Error::NoLimit(format!(
                        "vertex {v} has a face that is not a quad; the Catmull–Clark limit mask needs one level first"
                    )));
                }
                let opposite = if q.len() == 4 {
                    q[(k + 2) % 4]
                } else {
                    u32::MAX
                };
                sides[i].push([k1, opposite, km]);
            }
        }
    }
    let mut out = Vec::with_capacity(darts.len());
    for (i, &v) in darts.iter().enumerate() {
        let s = &sides[i];
        // the sharp neighbour
        let start = s
            .iter()
            .map(|x| x[0])
            .find(|&u| t.find(v as u32, u).is_some_and(|e| sharp[e as usize]));
        let bad = || {
            Error::NoLimit(format!(
                "vertex {v} (a dart) has no single cycle of faces around it"
            ))
        };
        let (mut ring, opposite) = start.and_then(|u| fan(s, u)).ok_or_else(bad)?;
        if scheme == Scheme::CatmullClark {
            ring.extend(opposite);
        }
        out.push(ring);
    }
    Ok(out)
}

/// The ring of a vertex from the sides `[after v, opposite corner, before v]` of its faces,
/// walked from neighbour `start` (the face whose side after v is u goes on to the neighbour
/// before v in it): the neighbours in order and the faces' opposite corners; `None` unless
/// the faces make one closed fan.
fn fan(sides: &[[u32; 3]], start: u32) -> Option<(Vec<u32>, Vec<u32>)> {
    let n = sides.len();
    let (mut ring, mut opposite) = (Vec::with_capacity(n), Vec::with_capacity(n));
    let mut u = start;
    for _ in 0..n {
        let side = sides.iter().find(|x| x[0] == u)?;
        ring.push(u);
        opposite.push(side[1]);
        u = side[2];
    }
    (u == start).then_some((ring, opposite))
}

/// The limit mask of a dart of valence `n` whose sharp edge goes to ring vertex 0: weights
/// of the vertex, then of its ring as [`rings`] orders it.
fn dart_mask(n: usize, scheme: Scheme, weights: LoopWeights) -> Vec<f64> {
    let size = if scheme == Scheme::Loop {
        1 + n
    } else {
        1 + 2 * n
    };
    let mut r = vec![0.0; size];
    r[0] = 1.0;
    let nf = n as f64;
    for _ in 0..200 {
        let mut o = vec![0.0; size];
        // o = r S: each new point's weight spread over the old points it is made of
        let put = |o: &mut [f64], w: f64, terms: &[(usize, f64)]| {
            for &(j, c) in terms {
                o[j] += w * c;
            }
        };
        if scheme == Scheme::Loop {
            let beta = loop_beta(n as u32, weights);
            put(&mut o, r[0], &[(0, 1.0 - nf * beta)]);
            for i in 0..n {
                put(&mut o, r[0], &[(1 + i, beta)]);
            }
            put(&mut o, r[1], &[(0, 0.5), (1, 0.5)]);
            for i in 1..n {
                let (a, b) = (1 + (i + n - 1) % n, 1 + (i + 1) % n);
                put(
                    &mut o,
                    r[1 + i],
                    &[(0, 0.375), (1 + i, 0.375), (a, 0.125), (b, 0.125)],
                );
            }
        } else {
            let e = |i: usize| 1 + i % n;
            let d = |i: usize| 1 + n + i % n;
            // face point i = (v + e_i + d_i + e_{i+1}) / 4
            let face = |i: usize, w: f64| {
                [
                    (0, w / 4.0),
                    (e(i), w / 4.0),
                    (d(i), w / 4.0),
                    (e(i + 1), w / 4.0),
                ]
            };
            // v' = (n−2)/n v + Σe/n² + ΣF/n²
            put(&mut o, r[0], &[(0, (nf - 2.0) / nf)]);
            for i in 0..n {
                put(&mut o, r[0], &[(e(i), 1.0 / (nf * nf))]);
                put(&mut o, r[0], &face(i, 1.0 / (nf * nf)));
            }
            // e_0' = (v + e_0)/2; e_i' = (v + e_i + F_{i−1} + F_i)/4
            put(&mut o, r[e(0)], &[(0, 0.5), (e(0), 0.5)]);
            for i in 1..n {
                put(&mut o, r[e(i)], &[(0, 0.25), (e(i), 0.25)]);
                put(&mut o, r[e(i)], &face(i + n - 1, 0.25));
                put(&mut o, r[e(i)], &face(i, 0.25));
            }
            // d_i' = F_i
            for i in 0..n {
                put(&mut o, r[d(i)], &face(i, 1.0));
            }
        }
        r = o;
    }
    r
}
