//! The operators of the file's vertices (issue 13, point 2): the cotangent Laplacian and the
//! lumped (mixed Voronoi) and full masses equal libigl's `-cotmatrix`, `massmatrix(VORONOI)`
//! and `massmatrix(FULL)` on the same file entry for entry, pinched and non-manifold
//! vertices included, because both are the sums of the triangles' element matrices.
//!
//! References: `tests/data/reference/geom/operators_<mesh>.csv` (made by
//! `tests/make_operator_reference.py`: sampled rows plus every row at and around a
//! non-manifold vertex or edge), each entry as libigl computes it and as 60-digit decimal
//! arithmetic does from the same float coordinates. On needle triangles libigl's
//! length-based cotangents lose up to ~1e-10 of an entry (measured on adis16480_ascii.stl
//! and truck.obj); where libigl is that far from the exact value, ours is compared with the
//! exact one instead (to the same bound), and the count is printed. With `EGREGIUM_OPERATOR_REFERENCE=DIR` (files made by the
//! script's `--full` form, `DIR/<mesh file name>.csv`), every row of every mesh of
//! `../shared/meshes` is compared too.

use std::collections::BTreeMap;
use std::path::Path;

use egregium_geom::{
    Geometry, MassKind, SparseMatrix, TriangleMesh, full_mass_matrix, mass_matrix,
};

use crate::{data_mesh, read};

/// Relative tolerance of an entry, against the largest entry of its matrix: both sides sum
/// the same few element terms (≤ ~20 per entry) in different orders, so they differ by a few
/// ulps of the largest; 1e-12 is the bound and far below any real difference (a
/// missing element term is ≥ 1e-6 of the largest entry on these meshes).
const REL: f64 = 1e-12;

/// `(matrix, row) → [(col, libigl, exact)]` from a reference CSV.
type Rows = BTreeMap<(String, usize), Vec<(usize, f64, f64)>>;

fn reference(path: &Path) -> Rows {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path:?}: {e}"));
    let mut rows = Rows::new();
    for line in text.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        let num = |i: usize| f[i].parse::<f64>().unwrap();
        let entry = (f[2].parse().unwrap(), num(3), num(4));
        rows.entry((f[0].to_owned(), f[1].parse().unwrap()))
            .or_default()
            .push(entry);
    }
    rows
}

/// The worst relative difference of our matrices against the reference rows; panics on an
/// entry beyond [`REL`] or on a non-finite entry of ours.
fn compare(name: &str, g: &Geometry<'_>, rows: &Rows) -> f64 {
    let ours: [(&str, SparseMatrix); 3] = [
        ("L", g.cotan_laplacian().clone()),
        ("Mv", mass_matrix(g, MassKind::MixedVoronoi)),
        ("Mf", full_mass_matrix(g)),
    ];
    let mut worst = 0.0f64;
    let mut at = String::new();
    let (mut n_skipped, mut n_exact) = (0, 0);
    for (m, ours) in &ours {
        assert!(ours.val().iter().all(|x| x.is_finite()), "{name} {m}");
        let scale = rows
            .iter()
            .filter(|((k, _), _)| k == m)
            .flat_map(|(_, r)| r.iter().map(|(_, v, _)| v.abs()))
            .filter(|v| v.is_finite())
            .fold(0.0f64, f64::max);
        for ((k, r), entries) in rows.iter().filter(|((k, _), _)| k == m) {
            let mut want: BTreeMap<usize, (f64, f64)> =
                entries.iter().map(|&(c, l, e)| (c, (l, e))).collect();
            let (cols, vals) = ours.row(*r);
            for (&c, &v) in cols.iter().zip(vals) {
                let (w, e) = *want.entry(c as usize).or_insert((0.0, 0.0));
                if !w.is_finite() {
                    n_skipped += 1; // libigl's value on a zero-area face: ours is 0 there
                    continue;
                }
                let mut d = (v - w).abs() / scale;
                if d > REL && (w - e).abs() / scale > REL {
                    // libigl's rounding on a needle: the exact value decides.
                    d = (v - e).abs() / scale;
                    n_exact += 1;
                }
                if d > worst {
                    worst = d;
                    at = format!("{k}[{r},{c}]: ours {v:e}, libigl {w:e}");
                }
            }
            // Entries libigl stores that we do not are zeros of ours.
            for (&c, &(w, _)) in &want {
                if !cols.contains(&(c as u32)) && w.is_finite() {
                    assert!(
                        w.abs() / scale <= REL,
                        "{name} {k}[{r},{c}]: ours 0, libigl {w:e}"
                    );
                }
            }
        }
    }
    println!(
        "{name}: {} reference rows, worst relative difference {worst:.1e} ({at}); {n_exact} \
         entries against the exact value (libigl off by > {REL:e}), {n_skipped} non-finite \
         libigl entries skipped",
        rows.len(),
    );
    assert!(worst <= REL, "{name}: {worst:e} at {at}");
    worst
}

#[test]
fn the_file_operators_equal_libigl_on_non_manifold_meshes() {
    for mesh in [
        "cow.obj",
        "suzanne.obj",
        "truck.obj",
        "bowtie.off",
        "patch_holes.ply",
    ] {
        let stem = mesh.rsplit_once('.').unwrap().0;
        let rows = reference(&egregium_testkit::data(&format!(
            "reference/geom/operators_{stem}.csv"
        )));
        let tm = data_mesh(mesh);
        let g = tm.geometry().unwrap();
        assert_eq!(g.n_vertices(), tm.n_input_vertices());
        compare(mesh, &g, &rows);
    }
    // The pinched vertex of cow.obj splits in the half-edge mesh: there the split operator
    // has one row more and differs from libigl's, the file operator does not.
    let tm = data_mesh("cow.obj");
    let g = tm.geometry().unwrap();
    assert!(g.has_split_vertices());
    assert_eq!(g.split().cotan_laplacian().n(), g.cotan_laplacian().n() + 1);
}

#[test]
fn the_file_operators_equal_libigl_on_every_shared_mesh() {
    let Some(dir) = std::env::var_os("EGREGIUM_OPERATOR_REFERENCE") else {
        println!(
            "skipped: set EGREGIUM_OPERATOR_REFERENCE=DIR with the files of \
             make_operator_reference.py --full (DIR/<mesh>.csv)"
        );
        return;
    };
    let meshes = egregium_testkit::shared_meshes().expect("../shared/meshes");
    let (mut n, mut failed) = (0, false);
    for entry in std::fs::read_dir(&meshes).unwrap() {
        let path = entry.unwrap().path();
        let file = path.file_name().unwrap().to_string_lossy().into_owned();
        let reference_file = Path::new(&dir).join(format!("{file}.csv"));
        if !reference_file.is_file() {
            continue;
        }
        let tm = TriangleMesh::from_soup(&read(&path)).unwrap();
        let g = tm.geometry().unwrap();
        let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            compare(&file, &g, &reference(&reference_file))
        }));
        failed |= r.is_err();
        n += 1;
    }
    assert_eq!(n, 15, "a reference for each of the 15 shared meshes");
    assert!(!failed, "some mesh differs (above)");
}
