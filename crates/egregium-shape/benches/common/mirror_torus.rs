//! The mirror-symmetric test mesh shared by the symmetry bench, example and tests
//! (included with `#[path]`: benches, examples and tests cannot share a module otherwise).

use egregium_core::PolygonSoup;

/// A testkit torus of `n × n/2` quads split into `n²` triangles, deformed so that its only
/// reflection symmetry is `y → −y`: the new x and z are even in y, the new y is odd (the
/// tessellation, at angles `2πi/n`, is symmetric in y too, so the polygonal surface is
/// exactly symmetric).
pub fn mirror_torus(n: u32) -> PolygonSoup {
    let mut s = egregium_testkit::torus(n, n / 2);
    for p in &mut s.positions {
        let [x, y, z] = *p;
        *p = [
            1.3 * x + 0.12 * x * x + 0.2 * z,
            0.8 * y * (1.0 + 0.1 * x),
            0.6 * z + 0.05 * x * x + 0.1 * x * z + 0.05 * y * y,
        ];
    }
    s
}
