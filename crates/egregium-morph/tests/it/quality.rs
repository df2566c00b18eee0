//! Compactness, generalization and specificity.

use egregium_morph::{Align, BuildOptions, QualityOptions, evaluate};

use crate::*;

#[test]
fn curves_have_their_shapes() {
    let set = synthetic(12, 11);
    let q = evaluate(
        &set,
        &QualityOptions {
            specificity_samples: 50,
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(q.compactness.len(), 10); // n − 2
    assert_eq!(q.generalization.len(), 10);
    assert_eq!(q.specificity.len(), 10);
    assert!(q.compactness.windows(2).all(|w| w[1] >= w[0]));
    assert!(q.compactness[9] < 1.0 && q.compactness[9] > 0.99);
    // more components generalize better (leave-one-out error non-increasing)
    assert!(
        q.generalization.windows(2).all(|w| w[1] <= w[0] + 1e-12),
        "{:?}",
        q.generalization
    );
    // 5 strong modes: with them the left-out shapes fit to about the noise level 1e-3
    assert!(
        q.generalization[4] < 0.1 * q.generalization[0],
        "{:?}",
        q.generalization
    );
    assert!(q.specificity.iter().all(|s| s.is_finite() && *s > 0.0));
    // the same seed, the same curves
    let again = evaluate(
        &set,
        &QualityOptions {
            specificity_samples: 50,
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(q, again);
}

/// Generalization by hand for one k: rebuild without shape i, fit it, mean vertex error.
#[test]
fn generalization_is_leave_one_out() {
    let set = synthetic(6, 12);
    let opts = QualityOptions {
        build: BuildOptions {
            align: Align::Rigid,
            ..Default::default()
        },
        max_components: Some(2),
        specificity_samples: 5,
        seed: 3,
    };
    let q = evaluate(&set, &opts).unwrap();
    assert_eq!(q.generalization.len(), 2);
    let mut want = 0.0;
    for i in 0..6 {
        let m = egregium_morph::MorphableModel::build(set.without(i), &opts.build).unwrap();
        let fit = m
            .fit(
                &positions(set.shape(i)),
                &egregium_morph::FitOptions {
                    components: Some(2),
                    prior: 0.0,
                },
            )
            .unwrap();
        let d: f64 = fit
            .aligned
            .chunks_exact(3)
            .zip(fit.fitted_model.chunks_exact(3))
            .map(|(a, b)| {
                ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
            })
            .sum::<f64>()
            / 36.0;
        want += d / 6.0;
    }
    assert!(
        (q.generalization[1] - want).abs() < 1e-12 * want,
        "{} {want}",
        q.generalization[1]
    );
    assert!(evaluate(&synthetic(2, 1), &QualityOptions::default()).is_err());
}

#[test]
fn simpop_quality() {
    let Some(set) = simpop(12) else { return };
    let q = evaluate(
        &set,
        &QualityOptions {
            build: BuildOptions {
                align: Align::Similarity,
                ..Default::default()
            },
            max_components: Some(5),
            specificity_samples: 20,
            seed: 1,
        },
    )
    .unwrap();
    assert_eq!(q.generalization.len(), 5);
    assert!(q.generalization.windows(2).all(|w| w[1] <= w[0]));
    assert!(q.compactness.windows(2).all(|w| w[1] > w[0]));
}
