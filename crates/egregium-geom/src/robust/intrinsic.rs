//! An intrinsic triangulation: connectivity as glued triangle sides plus one length per
//! side, and Delaunay edge flips on the lengths alone (no positions, no signposts: the
//! Laplacian only needs lengths and connectivity).
//!
//! Side (halfedge) slot `s` belongs to triangle `s / 3` and runs from `tail[s]` to the tail
//! of the next slot `s − s%3 + (s%3 + 1)%3`; `twin[s]` is the slot glued to it (every side
//! is glued: the tufted cover is closed). Several edges may join the same two vertices and a
//! triangle may have a repeated vertex; both are valid intrinsic triangulations.

/// A closed intrinsic triangulation (every side glued to another).
#[derive(Clone, Debug)]
pub(crate) struct Intrinsic {
    pub tail: Vec<u32>,
    pub twin: Vec<u32>,
    pub len: Vec<f64>,
}

#[inline]
pub(crate) fn next(s: usize) -> usize {
    s - s % 3 + (s % 3 + 1) % 3
}

/// Area of a triangle from its side lengths (Kahan's stable Heron formula); 0 when the
/// lengths violate the triangle inequality by rounding.
pub(crate) fn heron(a: f64, b: f64, c: f64) -> f64 {
    let (mut x, mut y, mut z) = (a, b, c);
    // Sort descending: x ≥ y ≥ z.
    if x < y {
        std::mem::swap(&mut x, &mut y);
    }
    if y < z {
        std::mem::swap(&mut y, &mut z);
    }
    if x < y {
        std::mem::swap(&mut x, &mut y);
    }
    let p = (x + (y + z)) * (z - (x - y)) * (z + (x - y)) * (x + (y - z));
    0.25 * p.max(0.0).sqrt()
}

impl Intrinsic {
    /// The three side lengths of the triangle of slot `s`, starting with `s`.
    fn sides(&self, s: usize) -> (f64, f64, f64) {
        let s1 = next(s);
        (self.len[s], self.len[s1], self.len[next(s1)])
    }

    /// Area of triangle `t`.
    pub fn area(&self, t: usize) -> f64 {
        let (a, b, c) = self.sides(3 * t);
        heron(a, b, c)
    }

    /// Cotangent of the corner opposite side `s` in its triangle (0 for a zero-area one).
    pub fn cot_opposite(&self, s: usize) -> f64 {
        let (a, b, c) = self.sides(s);
        let area = heron(a, b, c);
        if area > 0.0 {
            (b * b + c * c - a * a) / (4.0 * area)
        } else {
            0.0
        }
    }

    /// The cotangent weight `½(cot α + cot β)` of the edge of slot `s`.
    pub fn weight(&self, s: usize) -> f64 {
        0.5 * (self.cot_opposite(s) + self.cot_opposite(self.twin[s] as usize))
    }

    /// Flips the edge of slot `h` (its two triangles must differ), replacing it by the
    /// other diagonal of the quad they form; the four outer sides move to new slots,
    /// `h` and its twin hold the new edge. Returns the four outer slots.
    fn flip(&mut self, h: usize) -> [usize; 4] {
        let g = self.twin[h] as usize;
        let (h1, g1) = (next(h), next(g));
        let (h2, g2) = (next(h1), next(g1));
        // h: a→b, h1: b→c, h2: c→a;  g: b→a, g1: a→d, g2: d→b.
        let (a, b, c, d) = (self.tail[h], self.tail[h1], self.tail[h2], self.tail[g2]);
        let new_len = self.diagonal(h);
        // Old content of each new slot: h1 ← h2, h2 ← g1, g1 ← g2, g2 ← h1.
        let moved = |s: usize| match s {
            x if x == h2 => h1,
            x if x == g1 => h2,
            x if x == g2 => g1,
            x if x == h1 => g2,
            x => x,
        };
        let old = [h2, g1, g2, h1];
        let new = [h1, h2, g1, g2];
        let twins: Vec<usize> = old.iter().map(|&o| moved(self.twin[o] as usize)).collect();
        let lens: Vec<f64> = old.iter().map(|&o| self.len[o]).collect();
        for k in 0..4 {
            self.twin[new[k]] = twins[k] as u32;
            self.len[new[k]] = lens[k];
        }
        for k in 0..4 {
            self.twin[twins[k]] = new[k] as u32;
        }
        // New triangles (d, c, a) on h's slots and (c, d, b) on g's.
        self.tail[h] = d;
        self.tail[h1] = c;
        self.tail[h2] = a;
        self.tail[g] = c;
        self.tail[g1] = d;
        self.tail[g2] = b;
        self.twin[h] = g as u32;
        self.twin[g] = h as u32;
        self.len[h] = new_len;
        self.len[g] = new_len;
        new
    }

    /// Length of the other diagonal of the quad around slot `h`: both triangles laid out
    /// in the plane on either side of the edge, heights from their areas.
    fn diagonal(&self, h: usize) -> f64 {
        let g = self.twin[h] as usize;
        let (ab, bc, ca) = self.sides(h);
        let (_, ad, db) = self.sides(g);
        let cx = (ab * ab + ca * ca - bc * bc) / (2.0 * ab);
        let cy = 2.0 * heron(ab, bc, ca) / ab;
        let dx = (ab * ab + ad * ad - db * db) / (2.0 * ab);
        let dy = -2.0 * heron(ab, ad, db) / ab;
        (cx - dx).hypot(cy - dy)
    }

    /// Flips edges until every edge's cotangent weight is ≥ −`tol` (intrinsic Delaunay),
    /// processing a stack of suspect edges (all at first, then the four outer edges of
    /// every flip). Returns the number of flips and whether it finished within `max_flips`
    /// (Delaunay flipping terminates in theory; the cap guards against rounding cycles).
    pub fn flip_to_delaunay(&mut self, tol: f64, max_flips: usize) -> (usize, bool) {
        let n = self.tail.len();
        let mut queued = vec![false; n];
        let mut stack: Vec<usize> = Vec::with_capacity(n / 2);
        for (s, q) in queued.iter_mut().enumerate() {
            if s < self.twin[s] as usize {
                *q = true;
                stack.push(s);
            }
        }
        let mut flips = 0;
        while let Some(s) = stack.pop() {
            queued[s] = false;
            let g = self.twin[s] as usize;
            // Two sides of one triangle glued together: not a flippable edge.
            if s / 3 == g / 3 || self.weight(s) >= -tol {
                continue;
            }
            if flips == max_flips {
                return (flips, false);
            }
            for o in self.flip(s) {
                if !queued[o] && !queued[self.twin[o] as usize] {
                    queued[o] = true;
                    stack.push(o);
                }
            }
            flips += 1;
        }
        (flips, true)
    }
}
