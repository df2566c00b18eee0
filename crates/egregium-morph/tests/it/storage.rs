//! The `.npz` model file: exact round trips, numpy's own archives, lying files.

use egregium_morph::npz::{NpyArray, NpyData, npz_bytes, read_npz};
use egregium_morph::{Align, BuildOptions, MorphableModel};

use crate::*;

fn model() -> MorphableModel {
    MorphableModel::build(
        synthetic(12, 9),
        &BuildOptions {
            align: Align::Similarity,
            ..Default::default()
        },
    )
    .unwrap()
}

#[test]
fn round_trip_is_exact() {
    let m = model();
    let dir = std::env::temp_dir().join(format!("egregium-morph-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("m.npz");
    m.save(&path).unwrap();
    let back = MorphableModel::load(&path).unwrap();
    assert_eq!(back, m);
    // and again, byte for byte
    assert_eq!(back.to_npz().unwrap(), std::fs::read(&path).unwrap());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn polygons_round_trip() {
    let quads = egregium_testkit::cube_quads();
    let mut set = egregium_morph::TrainingSet::new();
    let mut rng = Rng(4);
    for i in 0..5 {
        let mut s = quads.clone();
        for p in &mut s.positions {
            for c in p.iter_mut() {
                *c += 0.1 * rng.normal();
            }
        }
        set.push(&i.to_string(), &s).unwrap();
    }
    let m = MorphableModel::build(set, &BuildOptions::default()).unwrap();
    let bytes = m.to_npz().unwrap();
    let names: Vec<String> = read_npz(&bytes)
        .unwrap()
        .into_iter()
        .map(|(n, _)| n)
        .collect();
    assert!(
        names.contains(&"polygon_offsets".to_string()) && !names.contains(&"faces".to_string())
    );
    assert_eq!(MorphableModel::from_npz(&bytes).unwrap(), m);
}

#[test]
fn reads_numpy_savez_and_savez_compressed() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data");
    // np.savez (stored, zip64 local headers as numpy writes them)
    let r = read_npz(&std::fs::read(dir.join("simpop_sklearn.npz")).unwrap()).unwrap();
    let sigma = &r.iter().find(|(n, _)| n == "sigma").unwrap().1;
    assert_eq!(sigma.shape, vec![44]);
    let v = &r.iter().find(|(n, _)| n == "sklearn_version").unwrap().1;
    assert_eq!(v.data, NpyData::Str("1.9.1".into()));
    // np.savez_compressed (deflate)
    let c = read_npz(&std::fs::read(dir.join("small_compressed.npz")).unwrap()).unwrap();
    let a = &c.iter().find(|(n, _)| n == "a").unwrap().1;
    assert_eq!(a.shape, vec![3, 4]);
    let NpyData::F64(v) = &a.data else { panic!() };
    for (i, x) in v.iter().enumerate() {
        assert_eq!(*x, i as f64 / 7.0);
    }
    let i = &c.iter().find(|(n, _)| n == "i").unwrap().1;
    assert_eq!(i.data, NpyData::I64(vec![0, 1, 2, 2, 1, 3]));
    let s = &c.iter().find(|(n, _)| n == "s").unwrap().1;
    assert_eq!(s.data, NpyData::Str("similarity".into()));
}

/// Rewrites one array of a model file and expects the error to name it.
fn lie(name: &str, a: NpyArray, expect: &str) {
    let m = model();
    let mut arrays = read_npz(&m.to_npz().unwrap()).unwrap();
    let slot = arrays.iter_mut().find(|(n, _)| n == name).unwrap();
    slot.1 = a;
    let refs: Vec<(&str, NpyArray)> = arrays
        .iter()
        .map(|(n, a)| (n.as_str(), a.clone()))
        .collect();
    let e = MorphableModel::from_npz(&npz_bytes(&refs).unwrap())
        .unwrap_err()
        .to_string();
    assert!(e.contains(expect), "{name}: {e}");
}

#[test]
fn lying_files_are_clear_errors() {
    let m = model();
    let (n3, k) = (m.mean().len(), m.n_components());
    let f = |shape: Vec<usize>, v: Vec<f64>| NpyArray {
        shape,
        data: NpyData::F64(v),
    };
    lie(
        "sigma",
        f(vec![k - 1], m.sigma()[1..].to_vec()),
        &format!("array 'sigma': {} values, 'basis' has {k} columns", k - 1),
    );
    lie(
        "basis",
        f(vec![n3 - 3, k], m.basis()[3 * k..].to_vec()),
        &format!("array 'basis': {} rows, 'mean' has {n3}", n3 - 3),
    );
    let mut s = m.sigma().to_vec();
    s.swap(0, 1);
    lie(
        "sigma",
        f(vec![k], s),
        "array 'sigma': increases at element 1",
    );
    let mut s = m.sigma().to_vec();
    s[2] = -1.0;
    lie(
        "sigma",
        f(vec![k], s),
        "array 'sigma': element 2 is not positive",
    );
    let mut mean = m.mean().to_vec();
    mean[5] = f64::INFINITY;
    lie(
        "mean",
        f(vec![n3], mean),
        "array 'mean': element 5 is not finite",
    );
    lie(
        "weights",
        f(vec![3], vec![1.0; 3]),
        "array 'weights': 3 weights",
    );
    lie(
        "faces",
        NpyArray {
            shape: vec![1, 3],
            data: NpyData::I64(vec![0, 1, 99]),
        },
        "array 'faces': corner 2 refers to vertex 99 of 36",
    );
    lie(
        "alignment",
        NpyArray::string("affine"),
        "'affine' is not none, rigid or similarity",
    );
    lie(
        "n_samples",
        NpyArray::scalar_i64(2),
        "2 training shapes cannot give",
    );
    lie(
        "format",
        NpyArray::string("something"),
        "array 'format': not 'egregium-morph'",
    );
    // a missing array
    let arrays = read_npz(&m.to_npz().unwrap()).unwrap();
    let refs: Vec<(&str, NpyArray)> = arrays
        .iter()
        .filter(|(n, _)| n != "sigma")
        .map(|(n, a)| (n.as_str(), a.clone()))
        .collect();
    let e = MorphableModel::from_npz(&npz_bytes(&refs).unwrap())
        .unwrap_err()
        .to_string();
    assert!(e.contains("no array 'sigma'"), "{e}");
    // not a zip at all, with the path
    let p = std::env::temp_dir().join(format!("egregium-morph-bad-{}.npz", std::process::id()));
    std::fs::write(&p, b"hello").unwrap();
    let e = MorphableModel::load(&p).unwrap_err().to_string();
    assert!(
        e.starts_with(&p.display().to_string()) && e.contains("not a valid .npz"),
        "{e}"
    );
    std::fs::remove_file(&p).unwrap();
}
