use egregium_points::{PoissonDiskOptions, sample_poisson_disk, sample_uniform, vertices_cloud};
use egregium_spatial::KdTree;
use egregium_testkit::icosphere;

#[test]
fn vertices_and_uniform_samples() {
    let soup = icosphere(3, 2.0);
    let v = vertices_cloud(&soup);
    assert_eq!(v.positions, soup.positions);
    let s = sample_uniform(&soup, 5000, 42).unwrap();
    assert!((4999..=5000).contains(&s.len()), "{}", s.len());
    // on the polyhedron inscribed in the sphere: radius ≤ 2, face normals outward
    let normals = s.normals.as_ref().unwrap();
    for (p, n) in s.positions.iter().zip(normals) {
        let r = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
        assert!(r <= 2.0 + 1e-12 && r > 1.9, "{r}");
        assert!(p[0] * n[0] + p[1] * n[1] + p[2] * n[2] > 0.0);
    }
    // the same seed gives the same samples; another seed others
    assert_eq!(sample_uniform(&soup, 5000, 42).unwrap(), s);
    assert_ne!(sample_uniform(&soup, 5000, 43).unwrap(), s);
    assert!(sample_uniform(&soup, 0, 1).is_err());
}

#[test]
fn poisson_disk_samples_are_spread_out() {
    let soup = icosphere(4, 1.0);
    let n = 2000;
    let pd = sample_poisson_disk(&soup, n, &PoissonDiskOptions::default()).unwrap();
    assert_eq!(pd.len(), n);
    let un = sample_uniform(&soup, n, 0).unwrap();
    // the smallest nearest-neighbour distance: Poisson-disk samples keep well apart
    // (Yuksel reports ≥ ~0.65 r_max), uniform ones come much closer
    let min_nn = |p: &[[f64; 3]]| {
        let t = KdTree::new(p).unwrap();
        p.iter()
            .map(|&q| t.k_nearest(q, 2)[1].distance())
            .fold(f64::INFINITY, f64::min)
    };
    let area = 4.0 * std::f64::consts::PI;
    let r_max = (area / (2.0 * 3f64.sqrt() * n as f64)).sqrt();
    let (d_pd, d_un) = (min_nn(&pd.positions), min_nn(&un.positions));
    assert!(d_pd > 0.5 * r_max, "{d_pd} vs r_max {r_max}");
    assert!(d_pd > 2.0 * d_un, "{d_pd} vs uniform {d_un}");
    assert_eq!(pd.normals.as_ref().unwrap().len(), n);
    assert!(
        sample_poisson_disk(
            &soup,
            n,
            &PoissonDiskOptions {
                oversampling: 0,
                seed: 0
            }
        )
        .is_err()
    );
}
