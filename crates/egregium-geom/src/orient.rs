//! Consistent winding for the curvature estimators: which triangles to flip so that every
//! side shared by exactly two triangles is traversed in opposite directions.
//!
//! The half-edge build cuts a side that two triangles traverse the same way (a winding
//! conflict), so a vertex there becomes two open fans and each fan's mean and principal
//! curvatures pick up one-sided boundary terms (measured: H ≈ 0.8 instead of 1 at the
//! corners of one flipped face of a unit icosphere). Curvature only needs a consistent
//! orientation, not the file's: [`consistent_flips`] finds one per orientable component,
//! keeping the orientation of the larger area (so one wrongly wound face of an outward mesh
//! is the one flipped, and the mesh stays outward).

/// For each triangle, whether to flip it. Triangles are joined through the sides that
/// exactly two of them hold (sides of one triangle are boundary, of three or more
/// non-manifold: they join nothing); in each joined component one triangle's orientation
/// decides the others' by a breadth-first walk, and the component is then turned over as a
/// whole if the triangles to flip have more than half of its area. On a non-orientable
/// component (a Möbius band) the walk's first choice stands and the sides it cannot satisfy
/// stay cut.
///
/// Cost: one sort of the 3F sides and one walk over the triangles.
pub(crate) fn consistent_flips(tri: &[[u32; 3]], area: &[f64]) -> Vec<bool> {
    let nf = tri.len();
    // (side key, triangle << 1 | whether it runs from the smaller to the larger end)
    let mut sides: Vec<(u64, u32)> = Vec::with_capacity(3 * nf);
    for (f, t) in tri.iter().enumerate() {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            let key = u64::from(a.min(b)) << 32 | u64::from(a.max(b));
            sides.push((key, (f as u32) << 1 | u32::from(a < b)));
        }
    }
    sides.sort_unstable();
    // Links between the two triangles of each two-triangle side: `odd` when they traverse
    // it the same way (one of them must flip).
    let mut degree = vec![0u32; nf + 1];
    let mut links: Vec<(u32, u32, bool)> = Vec::new();
    let mut i = 0;
    while i < sides.len() {
        let mut j = i + 1;
        while j < sides.len() && sides[j].0 == sides[i].0 {
            j += 1;
        }
        if j - i == 2 {
            let (f, g) = (sides[i].1, sides[i + 1].1);
            links.push((f >> 1, g >> 1, (f & 1) == (g & 1)));
            degree[(f >> 1) as usize + 1] += 1;
            degree[(g >> 1) as usize + 1] += 1;
        }
        i = j;
    }
    drop(sides);
    for f in 0..nf {
        degree[f + 1] += degree[f];
    }
    let mut fill = degree.clone();
    let mut adj = vec![(0u32, false); 2 * links.len()];
    for &(f, g, odd) in &links {
        adj[fill[f as usize] as usize] = (g, odd);
        fill[f as usize] += 1;
        adj[fill[g as usize] as usize] = (f, odd);
        fill[g as usize] += 1;
    }
    drop(links);
    let mut flip = vec![false; nf];
    let mut seen = vec![false; nf];
    let mut queue = Vec::new();
    for root in 0..nf {
        if seen[root] {
            continue;
        }
        seen[root] = true;
        queue.clear();
        queue.push(root as u32);
        let (mut total, mut flipped) = (0.0, 0.0);
        let mut head = 0;
        while head < queue.len() {
            let f = queue[head] as usize;
            head += 1;
            total += area[f];
            if flip[f] {
                flipped += area[f];
            }
            for &(g, odd) in &adj[degree[f] as usize..degree[f + 1] as usize] {
                if !seen[g as usize] {
                    seen[g as usize] = true;
                    flip[g as usize] = flip[f] ^ odd;
                    queue.push(g);
                }
            }
        }
        if flipped > 0.5 * total {
            for &f in &queue {
                flip[f as usize] = !flip[f as usize];
            }
        }
    }
    flip
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_flipped_triangle_of_a_square_is_the_one_flipped() {
        // Two triangles of a square, the second wound against the first, and a far triangle.
        let tri = [[0, 1, 2], [0, 3, 2], [5, 6, 7]];
        assert_eq!(
            consistent_flips(&tri, &[1.0, 0.5, 1.0]),
            [false, true, false]
        );
        // The larger one wrongly wound: it keeps its orientation, the other flips.
        assert_eq!(
            consistent_flips(&tri, &[0.5, 1.0, 1.0]),
            [true, false, false]
        );
        // Consistent already: nothing flips.
        let tri = [[0, 1, 2], [0, 2, 3]];
        assert_eq!(consistent_flips(&tri, &[1.0, 1.0]), [false, false]);
    }

    #[test]
    fn non_manifold_sides_join_nothing() {
        // Three triangles on side 0–1, wound every way: no side has exactly two triangles.
        let tri = [[0, 1, 2], [0, 1, 3], [1, 0, 4]];
        assert_eq!(consistent_flips(&tri, &[1.0; 3]), [false; 3]);
    }
}
