//! The rasterizer: triangles into a visibility buffer (depth and triangle id per sample).
//!
//! Positions are fixed point (8 sub-sample bits), edge functions are exact 64-bit integers
//! stepped incrementally over the triangle's bounding box, and the top-left rule decides the
//! samples that lie exactly on an edge, so two triangles sharing an edge never both cover a
//! sample and never both miss it. Samples sit at the centres of the sample cells.

use crate::Cull;
use crate::camera::{SUB_BITS, ScreenVertex};

/// No triangle covers the sample.
pub(crate) const EMPTY: u32 = u32::MAX;

/// The visibility buffer of one panel at sample resolution.
#[derive(Default)]
pub(crate) struct Buffers {
    /// Width in samples.
    pub w: u32,
    /// Height in samples.
    pub h: u32,
    /// Depth key of the nearest triangle so far (smaller is nearer).
    pub depth: Vec<f32>,
    /// Index of the nearest triangle so far, or [`EMPTY`].
    pub id: Vec<u32>,
}

impl Buffers {
    /// Clears to `w`×`h` empty samples.
    pub fn reset(&mut self, w: u32, h: u32) {
        let n = w as usize * h as usize;
        self.w = w;
        self.h = h;
        self.depth.clear();
        self.depth.resize(n, f32::INFINITY);
        self.id.clear();
        self.id.resize(n, EMPTY);
    }
}

/// Twice the signed area of `(a, b, c)` in fixed point; positive when the triangle turns
/// clockwise on screen (rows grow downwards), i.e. when it is seen from behind.
#[inline]
fn orient(a: &ScreenVertex, b: &ScreenVertex, c: &ScreenVertex) -> i64 {
    (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x)
}

/// Rasterizes every triangle whose corners all projected (`tris` index `verts`, checked
/// by the triangulation).
pub(crate) fn rasterize(tris: &[[u32; 3]], verts: &[ScreenVertex], cull: Cull, buf: &mut Buffers) {
    let one: i64 = 1 << SUB_BITS;
    let half: i64 = one / 2;
    let (w, h) = (i64::from(buf.w), i64::from(buf.h));
    if w == 0 || h == 0 {
        return;
    }
    for (t, tri) in tris.iter().enumerate() {
        let a = verts[tri[0] as usize];
        let mut b = verts[tri[1] as usize];
        let mut c = verts[tri[2] as usize];
        if !(a.ok && b.ok && c.ok) {
            continue;
        }
        // Quick rejection: bounding box in samples, off-screen or between sample centres.
        let min_x = a.x.min(b.x).min(c.x);
        let max_x = a.x.max(b.x).max(c.x);
        let min_y = a.y.min(b.y).min(c.y);
        let max_y = a.y.max(b.y).max(c.y);
        let x0 = ceil_div(min_x - half, one).max(0);
        let x1 = (max_x - half).div_euclid(one).min(w - 1);
        let y0 = ceil_div(min_y - half, one).max(0);
        let y1 = (max_y - half).div_euclid(one).min(h - 1);
        if x0 > x1 || y0 > y1 {
            continue;
        }
        let mut area = orient(&a, &b, &c);
        if area == 0 {
            continue;
        }
        if area < 0 {
            // Seen from the front (counter-clockwise in the view): make it clockwise on
            // screen so one inside test serves both sides.
            std::mem::swap(&mut b, &mut c);
            area = -area;
        } else if cull == Cull::BackFaces {
            continue;
        }
        // Edge u->v: E(p) = (v - u) x (p - u), >= 0 inside. E_bc weighs a, E_ca b, E_ab c.
        let edges = [(&b, &c), (&c, &a), (&a, &b)];
        let px = x0 * one + half;
        let py = y0 * one + half;
        let mut row = [0i64; 3];
        let mut step_x = [0i64; 3];
        let mut step_y = [0i64; 3];
        let mut exact = [0i64; 3];
        for (k, (u, v)) in edges.iter().enumerate() {
            let (dx, dy) = (v.x - u.x, v.y - u.y);
            let e = dx * (py - u.y) - dy * (px - u.x);
            exact[k] = e;
            // Top-left rule (clockwise on screen): a top edge runs exactly horizontally to
            // the right, a left edge upwards. Other edges exclude the samples on them.
            let top_left = (dy == 0 && dx > 0) || dy < 0;
            row[k] = if top_left { e } else { e - 1 };
            step_x[k] = -dy * one;
            step_y[k] = dx * one;
        }
        // Depth plane, from the exact edge values (barycentric weights times the area).
        let inv = 1.0 / area as f64;
        let (qa, qb, qc) = (f64::from(a.q), f64::from(b.q), f64::from(c.q));
        let plane = |e: [i64; 3]| (e[0] as f64 * qa + e[1] as f64 * qb + e[2] as f64 * qc) * inv;
        let q0 = plane(exact);
        let dqdx = plane(step_x) as f32;
        let dqdy = plane(step_y);
        let id = t as u32;
        let width = buf.w as usize;
        for y in y0..=y1 {
            let q_row = q0 + (y - y0) as f64 * dqdy;
            let [mut e0, mut e1, mut e2] = row;
            let mut q = q_row as f32;
            let base = y as usize * width;
            let mut seen = false;
            for x in x0..=x1 {
                if (e0 | e1 | e2) >= 0 {
                    seen = true;
                    let k = base + x as usize;
                    if q < buf.depth[k] {
                        buf.depth[k] = q;
                        buf.id[k] = id;
                    }
                } else if seen {
                    break; // convex: the row's span has ended
                }
                e0 += step_x[0];
                e1 += step_x[1];
                e2 += step_x[2];
                q += dqdx;
            }
            for k in 0..3 {
                row[k] += step_y[k];
            }
        }
    }
}

/// `ceil(a / b)` for `b > 0`.
#[inline]
fn ceil_div(a: i64, b: i64) -> i64 {
    -((-a).div_euclid(b))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f64, y: f64, q: f32) -> ScreenVertex {
        let one = f64::from(1u32 << SUB_BITS);
        ScreenVertex {
            x: (x * one) as i64,
            y: (y * one) as i64,
            q,
            inv_w: 1.0,
            ok: true,
        }
    }

    #[test]
    fn shared_edges_cover_each_sample_exactly_once() {
        // A square split along its diagonal, corners on sample centres, plus a fan of
        // triangles round a centre point: every covered sample is covered once.
        let verts = vec![
            v(0.5, 0.5, 0.0),
            v(8.5, 0.5, 0.0),
            v(8.5, 8.5, 0.0),
            v(0.5, 8.5, 0.0),
            v(4.5, 4.5, 0.0),
        ];
        for tris in [
            vec![[0u32, 1, 2], [0, 2, 3]],
            vec![[0, 1, 4], [1, 2, 4], [2, 3, 4], [3, 0, 4]],
            vec![[0, 2, 1], [0, 3, 2]], // the other winding
        ] {
            let mut count = vec![0u32; 100];
            for (k, t) in tris.iter().enumerate() {
                let mut buf = Buffers::default();
                buf.reset(10, 10);
                rasterize(std::slice::from_ref(t), &verts, Cull::None, &mut buf);
                for (i, &id) in buf.id.iter().enumerate() {
                    if id != EMPTY {
                        count[i] += 1;
                        assert_eq!(id, 0, "triangle {k}");
                    }
                }
            }
            assert!(count.iter().all(|&c| c <= 1), "{tris:?}: {count:?}");
            // The closed square [0.5, 8.5]² holds 8×8 sample centres under the top-left rule.
            assert_eq!(count.iter().sum::<u32>(), 64, "{tris:?}");
        }
    }

    #[test]
    fn nearer_triangle_wins_whatever_the_order() {
        let verts = vec![
            v(0.0, 0.0, 5.0),
            v(10.0, 0.0, 5.0),
            v(0.0, 10.0, 5.0),
            v(0.0, 0.0, 1.0),
            v(10.0, 0.0, 1.0),
            v(0.0, 10.0, 1.0),
        ];
        for (tris, near) in [
            (vec![[0u32, 1, 2], [3, 4, 5]], 1),
            (vec![[3, 4, 5], [0, 1, 2]], 0),
        ] {
            let mut buf = Buffers::default();
            buf.reset(10, 10);
            rasterize(&tris, &verts, Cull::None, &mut buf);
            assert_eq!(buf.id[2 * 10 + 2], near);
            assert_eq!(buf.depth[2 * 10 + 2], 1.0);
        }
    }

    #[test]
    fn culling_drops_back_faces_only() {
        // Counter-clockwise on screen (front) and clockwise (back).
        let verts = vec![v(0.0, 0.0, 0.0), v(0.0, 10.0, 0.0), v(10.0, 0.0, 0.0)];
        let mut buf = Buffers::default();
        buf.reset(10, 10);
        rasterize(&[[0, 1, 2]], &verts, Cull::BackFaces, &mut buf);
        assert_eq!(buf.id[11], 0, "front face drawn");
        buf.reset(10, 10);
        rasterize(&[[0, 2, 1]], &verts, Cull::BackFaces, &mut buf);
        assert!(buf.id.iter().all(|&i| i == EMPTY), "back face culled");
    }

    #[test]
    fn huge_and_tiny_triangles_are_safe() {
        let verts = vec![
            v(-1.0e6, -1.0e6, 0.0),
            v(1.0e6, -1.0e6, 0.0),
            v(0.0, 1.0e6, 0.0),
            v(3.1, 3.1, 0.0),
            v(3.2, 3.1, 0.0),
            v(3.1, 3.2, 0.0),
        ];
        let mut buf = Buffers::default();
        buf.reset(16, 16);
        rasterize(&[[3, 4, 5]], &verts, Cull::None, &mut buf);
        assert!(buf.id.iter().all(|&i| i == EMPTY), "between sample centres");
        rasterize(&[[0, 1, 2]], &verts, Cull::None, &mut buf);
        assert!(buf.id.iter().all(|&i| i == 0), "covers the screen");
    }
}
