//! Intrinsic mollification (Sharp and Crane 2020, §4.5): add the smallest constant to every
//! edge length so that each triangle satisfies the strict triangle inequality with margin δ.

/// The constant `ε = max(0, max over triangles and corners of (l_c − l_a − l_b + δ))`,
/// `δ = factor · mean_edge_length`, for triangles given by their three side lengths.
/// After adding ε to every length, `l_a + l_b ≥ l_c + δ + ε` holds in every triangle.
pub(crate) fn mollify_shift(sides: &[[f64; 3]], mean_edge_length: f64, factor: f64) -> f64 {
    let delta = factor * mean_edge_length;
    sides.iter().fold(0.0f64, |eps, s| {
        let worst = (s[0] - s[1] - s[2])
            .max(s[1] - s[2] - s[0])
            .max(s[2] - s[0] - s[1]);
        eps.max(worst + delta)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robust::intrinsic::heron;

    #[test]
    fn fixes_needles_and_spares_good_triangles() {
        // An equilateral triangle needs nothing; a collinear one (1, 1, 2) needs δ.
        assert_eq!(mollify_shift(&[[1.0, 1.0, 1.0]], 1.0, 1e-5), 0.0);
        let eps = mollify_shift(&[[1.0, 1.0, 1.0], [1.0, 1.0, 2.0]], 1.0, 1e-5);
        assert!((eps - 1e-5).abs() < 1e-18);
        let [a, b, c] = [1.0 + eps, 1.0 + eps, 2.0 + eps];
        assert!(a + b >= c + 1e-5 - 1e-15);
        assert!(heron(a, b, c) > 0.0);
    }
}
