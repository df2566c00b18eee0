//! RBF interpolation against SciPy's `RBFInterpolator` (degree-1 polynomial, the same
//! kernels; reference values made by `bench/rbf_peers.py`).

use egregium_implicit::{Implicit, Rbf, RbfKernel, RbfOptions};

fn npy(name: &str) -> (Vec<usize>, Vec<f64>) {
    let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name);
    let a = egregium_io::npy::read_npy(&std::fs::read(p).unwrap()).unwrap();
    (a.shape, a.values)
}

fn rows(v: &[f64]) -> Vec<[f64; 3]> {
    v.chunks(3).map(|c| [c[0], c[1], c[2]]).collect()
}

#[test]
fn interpolants_equal_scipy() {
    let (_, c) = npy("rbf_centres.npy");
    let (_, values) = npy("rbf_values.npy");
    let (_, q) = npy("rbf_queries.npy");
    let (centres, queries) = (rows(&c), rows(&q));
    for (name, kernel) in [
        ("linear", RbfKernel::Linear),
        ("cubic", RbfKernel::Cubic),
        ("thin_plate_spline", RbfKernel::ThinPlate),
        ("gaussian", RbfKernel::Gaussian { epsilon: 2.0 }),
        ("multiquadric", RbfKernel::Multiquadric { epsilon: 1.5 }),
    ] {
        let s = Rbf::fit(
            &centres,
            &values,
            &RbfOptions {
                kernel,
                ..RbfOptions::default()
            },
        )
        .unwrap();
        let (shape, want) = npy(&format!("rbf_scipy_{name}.npy"));
        assert_eq!(shape, [queries.len()]);
        let worst = queries
            .iter()
            .zip(&want)
            .map(|(p, w)| (s.value(*p) - w).abs())
            .fold(0.0, f64::max);
        assert!(worst < 1e-8, "{name}: largest difference {worst}");
    }
}
