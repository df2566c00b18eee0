//! Loop against libigl's `igl.loop` (tests/make_loop_reference.py): the same vertex set to
//! 1e-12 of the bounding box, the same faces up to the vertex renumbering, on a closed
//! (genus 1) and two open meshes, one and two levels.

use std::collections::BTreeSet;

use egregium_subdivision::{LoopWeights, Scheme, SubdivideOptions, subdivide};

use crate::{bbox_diagonal, data, dist, load};

/// Our vertex `i` is libigl's `map[i]`; the largest distance of a matched pair.
fn match_vertices(ours: &[[f64; 3]], theirs: &[[f64; 3]]) -> (Vec<usize>, f64) {
    let mut worst = 0.0f64;
    let map = ours
        .iter()
        .map(|&p| {
            let (j, d) = theirs
                .iter()
                .enumerate()
                .map(|(j, &q)| (j, dist(p, q)))
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .unwrap();
            worst = worst.max(d);
            j
        })
        .collect();
    (map, worst)
}

/// A triangle as a set element: rotated so its smallest index comes first (winding kept).
fn canonical(t: &[u32]) -> [u32; 3] {
    let k = (0..3).min_by_key(|&i| t[i]).unwrap();
    [t[k], t[(k + 1) % 3], t[(k + 2) % 3]]
}

fn compare(name: &str, levels: u32, weights: LoopWeights) -> f64 {
    let input = load(&data(&format!("loop/{name}.obj")));
    let theirs = load(&data(&format!("loop/{name}_igl_{levels}.obj")));
    let opts = SubdivideOptions {
        levels,
        loop_weights: weights,
        ..Default::default()
    };
    let ours = subdivide(&input, Scheme::Loop, &opts).unwrap().soup;
    assert_eq!(ours.n_vertices(), theirs.n_vertices(), "{name} {levels}");
    assert_eq!(ours.n_faces(), theirs.n_faces(), "{name} {levels}");
    let (map, worst) = match_vertices(&ours.positions, &theirs.positions);
    let scale = bbox_diagonal(&theirs.positions);
    if worst > 1e-9 * scale {
        return worst / scale;
    }
    // a bijection that keeps the input's vertices where they were (both libraries number
    // them first)
    let distinct: BTreeSet<usize> = map.iter().copied().collect();
    assert_eq!(distinct.len(), map.len(), "{name} {levels}: not one to one");
    for (i, &j) in map.iter().enumerate().take(input.n_vertices()) {
        assert_eq!(i, j, "{name} {levels}: input vertex {i}");
    }
    let mapped: BTreeSet<[u32; 3]> = ours
        .polygons()
        .map(|t| {
            canonical(&[
                map[t[0] as usize] as u32,
                map[t[1] as usize] as u32,
                map[t[2] as usize] as u32,
            ])
        })
        .collect();
    let want: BTreeSet<[u32; 3]> = theirs.polygons().map(canonical).collect();
    assert_eq!(mapped, want, "{name} {levels}: faces differ");
    worst / scale
}

#[test]
fn loop_matches_libigl_on_closed_and_open_meshes() {
    for name in ["toroidal_tet", "xord_boundary", "bumpy_cap"] {
        for levels in [1, 2] {
            let err = compare(name, levels, LoopWeights::Warren);
            eprintln!("{name}, {levels} level(s): {err:.1e} of the bounding box");
            // 1e-12 of the bounding box: a few ulps of the coordinates after two levels of
            // sums in a different order
            assert!(err <= 1e-12, "{name} {levels}: {err:e} of the bounding box");
        }
    }
}

#[test]
fn loops_own_weights_are_not_libigls() {
    // the comparison can fail: Loop's β differs from Warren's at valences other than 3 and 6
    let err = compare("toroidal_tet", 1, LoopWeights::Loop);
    assert!(err > 1e-4, "{err:e}");
}
