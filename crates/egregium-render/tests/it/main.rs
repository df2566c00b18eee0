//! Integration tests of the renderer: golden pictures with a per-pixel tolerance, and
//! properties every picture must have (determinism, framing, depth order, colours, the
//! colour bar, robustness on bad input).

mod golden;
mod properties;

use egregium_render::Image;

/// The pixel of `img` at `(x, y)` as signed channels, for differences.
pub fn px(img: &Image, x: u32, y: u32) -> [i32; 3] {
    img.pixel(x, y).map(i32::from)
}

/// Largest channel difference between two colours.
pub fn diff(a: [i32; 3], b: [i32; 3]) -> i32 {
    (0..3).map(|k| (a[k] - b[k]).abs()).max().unwrap_or(0)
}
