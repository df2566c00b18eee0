//! Winding numbers against libigl's (`bench/sdf_peers.py` wrote
//! `tests/data/reference/sdf/*.csv`): the exact sum to 1e-9 of `igl.winding_number`, the
//! fast approximation no worse than libigl's at β = 2 and to 1e-3 at β = 3, on fertility (closed, genus 4), suzanne
//! (holes, three components) and, where `../shared` is present, the bunny (five holes).

use egregium_spatial::{TriangleBvh, Winding};

/// The reference rows of one mesh: query, then the columns by name.
pub struct Reference {
    pub header: Vec<String>,
    pub rows: Vec<Vec<f64>>,
}

impl Reference {
    pub fn read(name: &str) -> Reference {
        let path =
            egregium_testkit::repo_root().join(format!("tests/data/reference/sdf/{name}.csv"));
        let text = std::fs::read_to_string(&path).unwrap();
        let mut lines = text.lines();
        let header = lines
            .next()
            .unwrap()
            .split(',')
            .map(str::to_owned)
            .collect();
        let rows = lines
            .map(|l| l.split(',').map(|x| x.parse::<f64>().unwrap()).collect())
            .collect();
        Reference { header, rows }
    }

    pub fn col(&self, name: &str) -> usize {
        self.header.iter().position(|h| h == name).unwrap()
    }
}

/// Positions and triangles.
pub type Mesh = (Vec<[f64; 3]>, Vec<[u32; 3]>);

/// The mesh of a reference file, as `sdf_peers.py` loaded it, or `None` when absent.
pub fn mesh(name: &str) -> Option<Mesh> {
    let path = match name {
        "bunny" => egregium_testkit::shared_meshes()?.join("bunny_ascii.ply"),
        "fertility" => egregium_testkit::data("fertility.off"),
        _ => egregium_testkit::data(&format!("{name}.obj")),
    };
    if !path.exists() {
        eprintln!("skipped: {} is missing", path.display());
        return None;
    }
    let loaded = egregium_io::read(&path).unwrap();
    let (tris, _) = loaded.soup.fan_triangles();
    Some((loaded.soup.positions, tris))
}

fn check(name: &str) {
    let Some((p, tris)) = mesh(name) else { return };
    let bvh = TriangleBvh::new(&p, &tris).unwrap();
    let r = Reference::read(name);
    let (we, wf) = (r.col("winding_exact"), r.col("winding_fast"));
    let mut worst_three = 0.0f64;
    let (mut worst_exact, mut worst_fast, mut worst_igl) = (0.0f64, 0.0f64, 0.0f64);
    for row in &r.rows {
        let q = [row[0], row[1], row[2]];
        let exact = bvh.winding_number_with(q, Winding::EXACT).unwrap();
        let fast = bvh.winding_number(q).unwrap();
        let three = bvh
            .winding_number_with(q, Winding::fast(3.0).unwrap())
            .unwrap();
        worst_three = worst_three.max((three - row[we]).abs());
        worst_exact = worst_exact.max((exact - row[we]).abs());
        worst_fast = worst_fast.max((fast - row[we]).abs());
        worst_igl = worst_igl.max((row[wf] - row[we]).abs());
    }
    eprintln!(
        "{name}: exact {worst_exact:.3e}, fast (β = 2) {worst_fast:.3e}, (β = 3) {worst_three:.3e}, libigl's fast {worst_igl:.3e}"
    );
    // the tolerances: both sums of the same solid angles agree to rounding (1e-9),
    // the fast approximation to 1e-3. At libigl's β = 2 neither libigl (3.4e-3 on fertility,
    // 3.7e-3 on the bunny) nor we meet 1e-3: at β = 2 ours must be no worse than libigl's
    // own fast mode on the same queries, and at β = 3 (the error falls like β⁻³; measured
    // 2e-4 to 5e-4 here) within the 1e-3.
    assert!(worst_exact < 1e-9, "{name}: exact {worst_exact}");
    assert!(
        worst_fast <= worst_igl,
        "{name}: fast {worst_fast} > libigl's {worst_igl}"
    );
    assert!(worst_three < 1e-3, "{name}: β = 3: {worst_three}");
}

#[test]
fn winding_numbers_equal_libigls_on_fertility() {
    check("fertility");
}

#[test]
fn winding_numbers_equal_libigls_on_suzanne() {
    check("suzanne");
}

#[test]
fn winding_numbers_equal_libigls_on_the_bunny() {
    check("bunny");
}
