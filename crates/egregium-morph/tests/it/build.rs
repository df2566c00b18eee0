//! Building, fitting, synthesis: scikit-learn's values, exactness, invariance, weights.

use egregium_morph::npz::{NpyData, read_npz};
use egregium_morph::{
    Align, BuildOptions, Components, Error, FitOptions, MorphableModel, TrainingSet,
};

use crate::*;

fn reference() -> Vec<(String, egregium_morph::npz::NpyArray)> {
    let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/simpop_sklearn.npz");
    read_npz(&std::fs::read(p).unwrap()).unwrap()
}

fn floats(r: &[(String, egregium_morph::npz::NpyArray)], name: &str) -> (Vec<usize>, Vec<f64>) {
    let a = &r.iter().find(|(n, _)| n == name).unwrap().1;
    match &a.data {
        NpyData::F64(v) => (a.shape.clone(), v.clone()),
        NpyData::I64(v) => (a.shape.clone(), v.iter().map(|&x| x as f64).collect()),
        _ => panic!("{name}"),
    }
}

#[test]
fn agrees_with_scikit_learn_on_simpop() {
    let Some(set) = simpop(45) else { return };
    let model = MorphableModel::build(set, &BuildOptions::default()).unwrap();
    let r = reference();
    let (_, sigma) = floats(&r, "sigma");
    let (_, ratio) = floats(&r, "explained_variance_ratio");
    assert_eq!(model.n_components(), 44);
    // scikit-learn 1.9.1 PCA(svd_solver='full') on the unaligned 45 × 21480 matrix
    assert!(
        max_rel(model.sigma(), &sigma) < 1e-9,
        "{}",
        max_rel(model.sigma(), &sigma)
    );
    let rr = max_rel(model.explained_variance_ratio(), &ratio);
    assert!(rr < 1e-9, "{rr}");
    let (_, mean) = floats(&r, "mean");
    let scale = mean.iter().fold(0.0f64, |a, b| a.max(b.abs()));
    for (a, b) in model.mean().iter().zip(&mean) {
        assert!((a - b).abs() <= 1e-12 * scale);
    }
    // basis: unit vectors, equal up to sign to 1e-9 (entries are ~1/√21480 ≈ 7e-3)
    let (_, rows) = floats(&r, "rows");
    let (shape, basis_rows) = floats(&r, "basis_rows");
    assert_eq!(shape, vec![1000, 44]);
    let k = model.n_components();
    let mut worst = 0.0f64;
    for j in 0..44 {
        let dot: f64 = (0..1000)
            .map(|i| model.basis()[rows[i] as usize * k + j] * basis_rows[i * 44 + j])
            .sum();
        let s = dot.signum();
        for i in 0..1000 {
            let d = model.basis()[rows[i] as usize * k + j] - s * basis_rows[i * 44 + j];
            worst = worst.max(d.abs());
        }
    }
    assert!(worst < 1e-9, "basis differs by {worst}");
    let (shape, first) = floats(&r, "components_first");
    assert_eq!(shape, vec![2, 21480]);
    for j in 0..2 {
        let e = model.mode(j);
        let s = e
            .iter()
            .zip(&first[j * 21480..])
            .map(|(a, b)| a * b)
            .sum::<f64>()
            .signum();
        for (a, b) in e.iter().zip(&first[j * 21480..(j + 1) * 21480]) {
            assert!((a - s * b).abs() < 1e-9);
        }
        // the documented sign rule: the entry of largest magnitude is positive
        let big = e
            .iter()
            .copied()
            .fold(0.0f64, |m, v| if v.abs() > m.abs() { v } else { m });
        assert!(big > 0.0);
    }
}

#[test]
fn the_basis_is_orthonormal_and_sorted() {
    let model = MorphableModel::build(synthetic(20, 1), &BuildOptions::default()).unwrap();
    let k = model.n_components();
    assert_eq!(k, 19);
    for a in 0..k {
        for b in 0..k {
            let d: f64 = model.basis().chunks_exact(k).map(|r| r[a] * r[b]).sum();
            let want = if a == b { 1.0 } else { 0.0 };
            assert!((d - want).abs() < 1e-12, "{a} {b} {d}");
        }
    }
    assert!(model.sigma().windows(2).all(|w| w[0] >= w[1]));
    let c = model.compactness();
    assert!(
        (c[k - 1] - 1.0).abs() < 1e-12,
        "all components explain everything"
    );
}

#[test]
fn synthesis_is_exact_and_fit_recovers_it() {
    let model = MorphableModel::build(synthetic(20, 2), &BuildOptions::default()).unwrap();
    assert_eq!(model.synthesize(&[]).unwrap(), model.mean());
    let b = [1.5, -0.5, 2.0, 0.25, -1.0];
    let s = model.synthesize(&b).unwrap();
    // s = mean + Σ e_j σ_j b_j, coordinate by coordinate
    let k = model.n_components();
    for (r, v) in s.iter().enumerate() {
        let want = model.mean()[r]
            + (0..5)
                .map(|j| model.basis()[r * k + j] * model.sigma()[j] * b[j])
                .sum::<f64>();
        assert!((v - want).abs() <= 1e-15 * (1.0 + want.abs()));
    }
    let fit = model.fit(&positions(&s), &FitOptions::default()).unwrap();
    for j in 0..k {
        let want = if j < 5 { b[j] } else { 0.0 };
        assert!((fit.b[j] - want).abs() < 1e-9, "b{j} = {}", fit.b[j]);
    }
    assert!((fit.mahalanobis - MorphableModel::mahalanobis(&b)).abs() < 1e-9);
    assert!(fit.rms_error < 1e-12);
    // a prior pulls b toward 0 by σ²/(σ² + λ)
    let lam = model.sigma()[0].powi(2);
    let fp = model
        .fit(
            &positions(&s),
            &FitOptions {
                components: Some(2),
                prior: lam,
            },
        )
        .unwrap();
    assert_eq!(fp.b.len(), 2);
    assert!((fp.b[0] - 0.5 * b[0]).abs() < 1e-9);
    assert!(fp.mahalanobis < fit.mahalanobis);
    assert!(model.synthesize(&vec![0.0; k + 1]).is_err());
    assert!(model.synthesize(&[f64::NAN]).is_err());
    assert!(
        model
            .fit(
                &positions(&s),
                &FitOptions {
                    components: Some(0),
                    prior: 0.0
                }
            )
            .is_err()
    );
    assert!(
        model
            .fit(
                &positions(&s),
                &FitOptions {
                    components: None,
                    prior: -1.0
                }
            )
            .is_err()
    );
    assert!(matches!(
        model.fit(&positions(&s)[1..], &FitOptions::default()),
        Err(Error::VertexCount { .. })
    ));
}

#[test]
fn fitting_a_training_shape_with_all_components_reproduces_it() {
    let Some(set) = simpop(45) else { return };
    for align in [Align::None, Align::Rigid, Align::Similarity] {
        let shapes: Vec<Vec<f64>> = [0, 17, 44].iter().map(|&i| set.shape(i).to_vec()).collect();
        let opts = BuildOptions {
            align,
            ..Default::default()
        };
        let model = MorphableModel::build(set.clone(), &opts).unwrap();
        assert!(model.alignment().converged, "{align:?}");
        for s in &shapes {
            let fit = model.fit(&positions(s), &FitOptions::default()).unwrap();
            let size = rms_radius(s);
            let worst = s
                .iter()
                .zip(&fit.fitted)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            // to 1e-9 of the face's size (its RMS radius, ~50 mm)
            assert!(worst < 1e-9 * size, "{align:?}: {worst} vs size {size}");
            assert!(fit.rms_error < 1e-9 * size);
        }
    }
}

/// The SIMPOP faces each moved by a random similarity (rotation, scale in [0.2, 5],
/// translation up to 1000) give the same σ's under similarity alignment as the originals;
/// random rigid motions the same σ's under rigid alignment.
#[test]
fn alignment_is_invariant_under_similarities() {
    let Some(files) = simpop_files() else { return };
    let n = 45;
    let mut rng = Rng(18);
    for (align, scaled) in [(Align::Similarity, true), (Align::Rigid, false)] {
        let mut orig = TrainingSet::new();
        let mut moved = TrainingSet::new();
        for f in &files[..n] {
            let soup = egregium_io::read(f).unwrap().soup;
            orig.push(&f.display().to_string(), &soup).unwrap();
            let r = rng.rotation();
            let s = if scaled {
                (rng.range(-1.6, 1.6)).exp()
            } else {
                1.0
            };
            let t = [
                rng.range(-1e3, 1e3),
                rng.range(-1e3, 1e3),
                rng.range(-1e3, 1e3),
            ];
            let mut m = soup.clone();
            for p in &mut m.positions {
                *p = similarity(&r, s, t, *p);
            }
            moved.push(&f.display().to_string(), &m).unwrap();
        }
        let opts = BuildOptions {
            align,
            ..Default::default()
        };
        let a = MorphableModel::build(orig, &opts).unwrap();
        let b = MorphableModel::build(moved, &opts).unwrap();
        assert_eq!(a.n_components(), b.n_components());
        // Every σ agrees to 1e-12 σ₁ (near the backward-stability level); relative to itself to
        // 1e-9 wherever σⱼ ≥ 1e-6 σ₁. Below that (after alignment SIMPOP's last modes are
        // 1e-7 σ₁: the 6-decimal rounding of the files) the rounding of the moved
        // coordinates themselves, ε·|x| ≈ 1e-14 σ₁, is more than 1e-9 σⱼ: no algorithm
        // can do better on these inputs.
        let s1 = a.sigma()[0];
        let mut resolved = 0;
        for (j, (x, y)) in a.sigma().iter().zip(b.sigma()).enumerate() {
            assert!((x - y).abs() < 1e-12 * s1, "{align:?} σ{j}: {x} vs {y}");
            if *x >= 1e-6 * s1 {
                resolved += 1;
                assert!((x - y).abs() < 1e-9 * x, "{align:?} σ{j}: {x} vs {y}");
            }
        }
        eprintln!(
            "{align:?}: {resolved} of {} σ's ≥ 1e-6 σ₁",
            a.n_components()
        );
        assert!(resolved >= 20, "{resolved}");
        let d = max_rel(
            &b.explained_variance_ratio()[..resolved],
            &a.explained_variance_ratio()[..resolved],
        );
        assert!(d < 1e-9, "{align:?}: ratios differ by {d}");
        if align == Align::Similarity {
            // the documented gauge: the alignment target has unit RMS radius
            assert!((rms_radius(a.alignment_target()) - 1.0).abs() < 1e-12);
        }
    }
}

/// Zero weights leave vertices out of the alignment and the PCA: the σ's are those of the
/// model of the remaining vertices alone, and the left-out vertices still follow the modes.
#[test]
fn zero_weights_ignore_vertices() {
    let set = synthetic(15, 3);
    let nv = set.n_vertices();
    let weights: Vec<f64> = (0..nv)
        .map(|v| if v % 3 == 0 { 0.0 } else { 1.0 })
        .collect();
    let keep: Vec<usize> = (0..nv).filter(|v| v % 3 != 0).collect();
    for align in [Align::None, Align::Similarity] {
        let mut sub = TrainingSet::new();
        for i in 0..set.len() {
            let p = positions(set.shape(i));
            let q: Vec<[f64; 3]> = keep.iter().map(|&v| p[v]).collect();
            sub.push_positions(&i.to_string(), &q).unwrap();
        }
        let w = MorphableModel::build(
            set.clone(),
            &BuildOptions {
                align,
                weights: Some(weights.clone()),
                ..Default::default()
            },
        )
        .unwrap();
        let s = MorphableModel::build(
            sub,
            &BuildOptions {
                align,
                ..Default::default()
            },
        )
        .unwrap();
        let d = max_rel(w.sigma(), s.sigma());
        assert!(d < 1e-9, "{align:?}: {d}");
        // training shapes still fit exactly with all components, zero-weight vertices too
        let x = set.shape(4);
        let fit = w.fit(&positions(x), &FitOptions::default()).unwrap();
        let worst = x
            .iter()
            .zip(&fit.fitted)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(worst < 1e-9, "{align:?}: {worst}");
    }
    let bad = |w: Vec<f64>| {
        MorphableModel::build(
            synthetic(4, 1),
            &BuildOptions {
                weights: Some(w),
                ..Default::default()
            },
        )
    };
    assert!(matches!(bad(vec![1.0; 3]), Err(Error::Weights { .. })));
    assert!(matches!(bad(vec![0.0; nv]), Err(Error::Weights { .. })));
    let mut w = vec![1.0; nv];
    w[7] = f64::NAN;
    let e = bad(w).unwrap_err().to_string();
    assert!(e.contains("vertex 7"), "{e}");
}

#[test]
fn component_choices() {
    let set = synthetic(20, 4);
    let all = MorphableModel::build(set.clone(), &BuildOptions::default()).unwrap();
    let c = all.compactness();
    let f = 0.9;
    let want = c.iter().position(|&x| x > f).unwrap() + 1;
    let m = MorphableModel::build(
        set.clone(),
        &BuildOptions {
            components: Components::Variance(f),
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(m.n_components(), want);
    // the Gram path (2 components) and the SVD path (all, ill-conditioned) agree to rounding
    assert!(max_rel(m.sigma(), &all.sigma()[..want]) < 1e-12);
    let m3 = MorphableModel::build(
        set.clone(),
        &BuildOptions {
            components: Components::Count(3),
            ..Default::default()
        },
    )
    .unwrap();
    let t = all.truncated(3).unwrap();
    assert!(max_rel(m3.sigma(), t.sigma()) < 1e-12);
    assert_eq!(m3.n_components(), 3);
    for bad in [
        Components::Count(0),
        Components::Count(20),
        Components::Variance(0.0),
        Components::Variance(1.5),
    ] {
        let e = MorphableModel::build(
            set.clone(),
            &BuildOptions {
                components: bad,
                ..Default::default()
            },
        );
        assert!(matches!(e, Err(Error::Invalid(_))), "{bad:?}");
    }
    assert!(matches!(
        MorphableModel::build(synthetic(1, 1), &BuildOptions::default()),
        Err(Error::TooFewSamples { n: 1 })
    ));
}

#[test]
fn random_samples_are_seeded_and_standard() {
    let model = MorphableModel::build(synthetic(20, 5), &BuildOptions::default()).unwrap();
    let a = model.sample(3, 7);
    assert_eq!(a, model.sample(3, 7));
    assert_ne!(a[0].0, model.sample(1, 8)[0].0);
    // the iterator gives the same vectors, one at a time
    let it: Vec<Vec<f64>> = model.random_coefficients_iter(7).take(3).collect();
    assert_eq!(it, model.random_coefficients(3, 7));
    for (b, s) in &a {
        assert_eq!(s, &model.synthesize(b).unwrap());
    }
    // 4000 vectors: mean ~0 and variance ~1 per coefficient (5 standard errors)
    let bs = model.random_coefficients(4000, 1);
    for j in 0..model.n_components() {
        let m: f64 = bs.iter().map(|b| b[j]).sum::<f64>() / 4000.0;
        let v: f64 = bs.iter().map(|b| (b[j] - m).powi(2)).sum::<f64>() / 3999.0;
        assert!(m.abs() < 5.0 / 4000f64.sqrt(), "{j}: mean {m}");
        assert!(
            (v - 1.0).abs() < 5.0 * (2.0 / 4000f64).sqrt(),
            "{j}: var {v}"
        );
    }
}

#[test]
fn connectivity_differences_name_the_file_and_the_face() {
    let grid = egregium_testkit::grid(3, 3);
    let mut set = TrainingSet::new();
    set.push("a.obj", &grid).unwrap();
    let mut other = grid.clone();
    other.indices.swap(7, 8);
    let e = set.push("b.obj", &other).unwrap_err().to_string();
    assert!(
        e.starts_with("b.obj: connectivity differs from a.obj's: face 2 (0-based)"),
        "{e}"
    );
    let mut fewer = grid.clone();
    fewer.positions.pop();
    let e = set.push("c.obj", &fewer).unwrap_err().to_string();
    assert!(
        e.contains("c.obj") && e.contains("15 vertices instead of 16"),
        "{e}"
    );
    let mut nf = grid.clone();
    nf.offsets.pop();
    nf.indices.truncate(*nf.offsets.last().unwrap() as usize);
    let e = set.push("d.obj", &nf).unwrap_err().to_string();
    assert!(e.contains("faces instead of"), "{e}");
    let mut nan = grid.clone();
    nan.positions[5][1] = f64::NAN;
    let e = set.push("e.obj", &nan).unwrap_err().to_string();
    assert_eq!(e, "e.obj: vertex 5 has a non-finite coordinate");
    assert_eq!(set.len(), 1);
}

#[test]
fn a_set_from_a_coordinate_buffer_is_the_set_of_its_shapes() {
    let set = synthetic(8, 21);
    let nv = set.n_vertices();
    let data: Vec<f64> = (0..8).flat_map(|i| set.shape(i).to_vec()).collect();
    let b = TrainingSet::from_coordinates(nv, vec![0], vec![], data.clone()).unwrap();
    assert_eq!(b.len(), 8);
    let m1 = MorphableModel::build(set, &BuildOptions::default()).unwrap();
    let m2 = MorphableModel::build(b, &BuildOptions::default()).unwrap();
    assert_eq!(m1.sigma(), m2.sigma());
    assert_eq!(m1.basis(), m2.basis());
    let e = TrainingSet::from_coordinates(nv, vec![0], vec![], data[1..].to_vec()).unwrap_err();
    assert!(
        e.to_string().contains("not a whole number of shapes"),
        "{e}"
    );
    let mut bad = data.clone();
    bad[3 * nv + 7] = f64::NAN;
    let e = TrainingSet::from_coordinates(nv, vec![0], vec![], bad)
        .unwrap_err()
        .to_string();
    assert_eq!(e, "shape 2: vertex 2 has a non-finite coordinate");
    assert!(TrainingSet::from_coordinates(nv, vec![0, 3], vec![0, 1, 99], vec![]).is_err());
}
