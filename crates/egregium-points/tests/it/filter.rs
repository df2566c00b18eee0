use egregium_points::{
    PointCloud, k_nearest, radius_neighbours, radius_outliers, statistical_outliers,
    voxel_downsample,
};

use crate::fibonacci_sphere;

#[test]
fn neighbours_match_brute_force() {
    let p = fibonacci_sphere(500);
    let b = k_nearest(&p, 7).unwrap();
    assert_eq!(b.k, 7);
    for i in [0, 17, 499] {
        let mut d: Vec<(f64, u32)> = p
            .iter()
            .enumerate()
            .map(|(j, q)| ((0..3).map(|k| (q[k] - p[i][k]).powi(2)).sum(), j as u32))
            .collect();
        d.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let want: Vec<u32> = d[..7].iter().map(|x| x.1).collect();
        assert_eq!(b.row(i).0, want.as_slice());
        assert_eq!(b.row(i).0[0], i as u32);
    }
    let (off, idx) = radius_neighbours(&p, 0.2).unwrap();
    assert_eq!(off.len(), 501);
    assert_eq!(idx[off[3] as usize], 3);
    assert!(k_nearest(&p, 0).is_err() && radius_neighbours(&p, f64::NAN).is_err());
    // k > n: rows of n
    assert_eq!(k_nearest(&p[..4], 10).unwrap().k, 4);
}

#[test]
fn outliers_are_removed() {
    let mut p = fibonacci_sphere(2000);
    p.push([5.0, 5.0, 5.0]);
    p.push([-4.0, 0.0, 0.0]);
    let keep = statistical_outliers(&p, 10, 2.0).unwrap();
    assert!(!keep.contains(&2000) && !keep.contains(&2001));
    assert!(keep.len() >= 1990, "{}", keep.len());
    let keep = radius_outliers(&p, 0.2, 3).unwrap();
    assert_eq!(keep, (0..2000).collect::<Vec<u32>>());
    assert_eq!(statistical_outliers(&p[..1], 5, 1.0).unwrap(), [0]);
}

#[test]
fn voxel_grid_averages_and_keeps_first_appearance_order() {
    let mut c = PointCloud::new(vec![
        [0.9, 0.1, 0.1],
        [0.1, 0.1, 0.1],
        [0.2, 0.3, 0.4],
        [0.95, 0.05, 0.15],
    ]);
    c.set_field("t", vec![1.0, 2.0, 3.0, 4.0]).unwrap();
    let d = voxel_downsample(&c, 0.5).unwrap();
    assert_eq!(d.len(), 2);
    // first cell: points 0 and 3; second: 1 and 2
    assert!((d.positions[0][0] - 0.925).abs() < 1e-15);
    assert_eq!(d.field("t").unwrap().values, [2.5, 2.5]);
    assert!(voxel_downsample(&c, 0.0).is_err());
    assert!(voxel_downsample(&c, 1e-300).is_err());
}
