//! Fan triangulation of the soup for drawing, and the per-triangle edge flags of the
//! wireframe and defect overlays.

use egregium_core::PolygonSoup;

use crate::{Highlight, Wireframe};

/// Bit `k` (0..3): local edge `k` of the triangle is drawn by the wireframe. Local edge 0
/// joins corners 0 and 1, edge 1 corners 1 and 2, edge 2 corners 2 and 0.
pub(crate) const WIRE: u16 = 0b111;
/// Bit `3 + k`: local edge `k` is a boundary edge (one incident polygon).
pub(crate) const BOUNDARY_SHIFT: u16 = 3;
/// Bit `6 + k`: local edge `k` is non-manifold (more than two incident polygons).
pub(crate) const NONMANIFOLD_SHIFT: u16 = 6;

/// The triangles that can be drawn.
pub(crate) struct TriMesh {
    /// Drawable triangles, corners in polygon order (fan from the first corner).
    pub tris: Vec<[u32; 3]>,
    /// Edge flags per drawable triangle; empty when no overlay is asked for.
    pub flags: Vec<u16>,
    /// Triangles of the fan triangulation, drawable or not.
    pub n_fan_triangles: usize,
    /// For each fan triangle, its index in `tris` or `u32::MAX` if skipped; empty unless
    /// defects are highlighted.
    fan_to_drawn: Vec<u32>,
}

/// Whether a triangle can be drawn: indices in range and distinct, corners finite, area
/// not zero.
fn drawable(pos: &[[f64; 3]], t: [u32; 3]) -> bool {
    let n = pos.len();
    let out_of_range = t[0] as usize >= n || t[1] as usize >= n || t[2] as usize >= n;
    if out_of_range || t[0] == t[1] || t[1] == t[2] || t[0] == t[2] {
        return false;
    }
    let [a, b, c] = t.map(|v| pos[v as usize]);
    // Sums of finite numbers can overflow to infinity but never turn NaN; a NaN or an
    // infinity anywhere makes the sum non-finite (or NaN), so one test covers all nine.
    let s = (a[0] + a[1] + a[2]) + (b[0] + b[1] + b[2]) + (c[0] + c[1] + c[2]);
    if !s.is_finite()
        && !(a[0].is_finite()
            && a[1].is_finite()
            && a[2].is_finite()
            && b[0].is_finite()
            && b[1].is_finite()
            && b[2].is_finite()
            && c[0].is_finite()
            && c[1].is_finite()
            && c[2].is_finite())
    {
        return false;
    }
    let u = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
    let w = [c[0] - a[0], c[1] - a[1], c[2] - a[2]];
    let n = [
        u[1] * w[2] - u[2] * w[1],
        u[2] * w[0] - u[0] * w[2],
        u[0] * w[1] - u[1] * w[0],
    ];
    (n[0].is_finite() && n[1].is_finite() && n[2].is_finite())
        && (n[0] != 0.0 || n[1] != 0.0 || n[2] != 0.0)
}

/// Fan-triangulates every polygon from its first corner and keeps the drawable triangles,
/// with wireframe flags when asked for.
pub(crate) fn triangulate(
    soup: &PolygonSoup,
    wireframe: Wireframe,
    highlight: Highlight,
) -> TriMesh {
    let flags_wanted = wireframe != Wireframe::None || highlight != Highlight::None;
    let defects = highlight == Highlight::Defects;
    let n_idx = soup.indices.len();
    // Offsets are not trusted: clamped to the indices exactly as the loop below clamps them,
    // so that huge offsets cannot ask for a huge allocation.
    let n_fan: usize = soup
        .offsets
        .windows(2)
        .map(|w| {
            ((w[1] as usize).min(n_idx))
                .saturating_sub(w[0] as usize)
                .saturating_sub(2)
        })
        .sum();
    let mut tris = Vec::with_capacity(n_fan);
    let mut flags = Vec::with_capacity(if flags_wanted { n_fan } else { 0 });
    let mut fan_to_drawn = Vec::with_capacity(if defects { n_fan } else { 0 });
    for w in soup.offsets.windows(2) {
        // Offsets are not trusted: a malformed soup gives no triangle, never a panic.
        let (s, e) = (w[0] as usize, (w[1] as usize).min(n_idx));
        if e < s + 3 {
            continue;
        }
        let p = &soup.indices[s..e];
        let m = p.len();
        for j in 1..m - 1 {
            let t = [p[0], p[j], p[j + 1]];
            if drawable(&soup.positions, t) {
                if defects {
                    fan_to_drawn.push(tris.len() as u32);
                }
                tris.push(t);
                if flags_wanted {
                    let f = match wireframe {
                        Wireframe::None => 0,
                        Wireframe::Triangles => WIRE,
                        Wireframe::Polygons => {
                            0b010 | u16::from(j == 1) | (u16::from(j == m - 2) << 2)
                        }
                    };
                    flags.push(f);
                }
            } else if defects {
                fan_to_drawn.push(u32::MAX);
            }
        }
    }
    TriMesh {
        tris,
        flags,
        n_fan_triangles: n_fan,
        fan_to_drawn,
    }
}

/// Finds the boundary and non-manifold edges of the polygons by sorting their edge keys and
/// flags them on the drawable triangles that carry them. Returns how many of each there are.
pub(crate) fn mark_defects(soup: &PolygonSoup, mesh: &mut TriMesh) -> (usize, usize) {
    let n = soup.n_vertices();
    let n_idx = soup.indices.len();
    // (edge key, drawn triangle * 3 + local edge, or u64::MAX when not drawn)
    let mut keys: Vec<(u64, u64)> = Vec::with_capacity(n_idx);
    let mut fan_base = 0usize;
    for w in soup.offsets.windows(2) {
        let (s, e) = (w[0] as usize, (w[1] as usize).min(n_idx));
        if e < s + 3 {
            continue;
        }
        let p = &soup.indices[s..e];
        let m = p.len();
        for k in 0..m {
            let (a, b) = (p[k], p[(k + 1) % m]);
            if a == b || a as usize >= n || b as usize >= n {
                continue;
            }
            // Which fan triangle carries polygon edge k, and as which local edge.
            let (j, local) = if k == 0 {
                (1, 0)
            } else if k == m - 1 {
                (m - 2, 2)
            } else {
                (k, 1)
            };
            let drawn = mesh.fan_to_drawn[fan_base + j - 1];
            let slot = if drawn == u32::MAX {
                u64::MAX
            } else {
                u64::from(drawn) * 3 + local
            };
            let key = (u64::from(a.min(b)) << 32) | u64::from(a.max(b));
            keys.push((key, slot));
        }
        fan_base += m - 2;
    }
    keys.sort_unstable();
    let (mut n_boundary, mut n_nonmanifold) = (0, 0);
    let mut i = 0;
    while i < keys.len() {
        let mut j = i + 1;
        while j < keys.len() && keys[j].0 == keys[i].0 {
            j += 1;
        }
        let shift = match j - i {
            1 => {
                n_boundary += 1;
                Some(BOUNDARY_SHIFT)
            }
            2 => None,
            _ => {
                n_nonmanifold += 1;
                Some(NONMANIFOLD_SHIFT)
            }
        };
        if let Some(shift) = shift {
            for &(_, slot) in &keys[i..j] {
                if slot != u64::MAX {
                    let (t, local) = ((slot / 3) as usize, (slot % 3) as u16);
                    mesh.flags[t] |= 1 << (shift + local);
                }
            }
        }
        i = j;
    }
    (n_boundary, n_nonmanifold)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn polygon_wireframe_skips_fan_diagonals() {
        let soup = PolygonSoup::from_polygons(
            vec![
                [0.0, 0.0, 0.0],
                [1.0, 0.0, 0.0],
                [1.0, 1.0, 0.0],
                [0.0, 1.0, 0.0],
                [-1.0, 0.5, 0.0],
            ],
            &[vec![0u32, 1, 2, 3, 4]],
        );
        let m = triangulate(&soup, Wireframe::Polygons, Highlight::None);
        assert_eq!(m.tris, vec![[0, 1, 2], [0, 2, 3], [0, 3, 4]]);
        // Triangle 0: edges 0-1 and 1-2; 1: edge 2-3 only; 2: edges 3-4 and 4-0.
        assert_eq!(m.flags, vec![0b011, 0b010, 0b110]);
    }

    #[test]
    fn bad_triangles_are_skipped_not_fatal() {
        let nan = f64::NAN;
        let soup = PolygonSoup::from_polygons(
            vec![
                [0.0; 3],
                [1.0, 0.0, 0.0],
                [0.0, 1.0, 0.0],
                [nan, 0.0, 0.0],
                [2.0, 0.0, 0.0],
            ],
            &[
                vec![0u32, 1, 2], // fine
                vec![0, 1, 9],    // index out of range
                vec![0, 0, 1],    // repeated index
                vec![0, 1, 3],    // NaN corner
                vec![0, 1, 4],    // collinear: zero area
                vec![0, 1],       // not a polygon
            ],
        );
        let mut m = triangulate(&soup, Wireframe::None, Highlight::Defects);
        assert_eq!((m.n_fan_triangles, m.tris.len()), (5, 1));
        let (nb, nm) = mark_defects(&soup, &mut m);
        // Edge 0-1 is in five polygons (non-manifold), the rest once each.
        assert_eq!(nm, 1);
        assert!(nb >= 3, "{nb}");
        assert_eq!(
            m.flags[0] >> NONMANIFOLD_SHIFT & 0b111,
            0b001,
            "edge 0-1 of the drawn one"
        );
        assert_eq!(
            m.flags[0] >> BOUNDARY_SHIFT & 0b111,
            0b110,
            "edges 1-2 and 2-0"
        );
    }

    #[test]
    fn huge_offsets_allocate_nothing() {
        // Offsets far past the indices (a defective soup) give no triangle and no huge
        // reservation.
        let mut soup = PolygonSoup::from_triangles(
            vec![[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
            &[[0, 1, 2]],
        );
        soup.offsets = vec![0, 3, u32::MAX, 3, u32::MAX, 3, u32::MAX];
        let mut m = triangulate(&soup, Wireframe::Triangles, Highlight::Defects);
        assert_eq!((m.n_fan_triangles, m.tris.len()), (1, 1));
        assert_eq!(mark_defects(&soup, &mut m), (3, 0));
    }

    #[test]
    fn closed_quad_cube_has_no_defects() {
        let soup = egregium_testkit::cube_quads();
        let mut m = triangulate(&soup, Wireframe::None, Highlight::Defects);
        assert_eq!(mark_defects(&soup, &mut m), (0, 0));
        assert!(m.flags.iter().all(|&f| f == 0));
    }
}
