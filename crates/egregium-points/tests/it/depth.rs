//! Depth maps against Open3D: `create_from_depth_image` of the same 16-bit PNG with the
//! same intrinsics and scale (reference made by `bench/depth_peers.py`).

use egregium_points::{BackProjectOptions, Intrinsics, back_project, read_depth};

use crate::data;

#[test]
fn back_projection_equals_open3d() {
    let map = read_depth(data("depth_64x48.png"), 1000.0).unwrap();
    assert_eq!((map.width, map.height), (64, 48));
    let cam = Intrinsics::new(60.0, 55.0, 31.5, 23.5).unwrap();
    let cloud = back_project(&map, &cam, &BackProjectOptions::default()).to_cloud(None);
    let bytes = std::fs::read(data("depth_64x48_open3d_points.npy")).unwrap();
    let want = egregium_io::npy::read_npy(&bytes).unwrap();
    assert_eq!(want.shape, [cloud.len(), 3]);
    let mut worst = 0.0f64;
    for (p, q) in cloud.positions.iter().zip(want.values.chunks(3)) {
        for k in 0..3 {
            worst = worst.max((p[k] - q[k]).abs());
        }
    }
    // Open3D converts the depth to float32 first: differences of ~1e-8 here
    assert!(worst < 1e-6, "largest difference {worst}");
}
