//! The labelled colour bar drawn on the right of a scalar-field picture.

use crate::colormap::{ColorMap, Resolved};
use crate::font::{GLYPH_H, draw_text, format_value, text_width};
use crate::image::Image;

/// Where the bar goes and what it says.
pub(crate) struct Layout {
    /// Width of the strip the bar takes on the right of the picture.
    pub width: u32,
    height: u32,
    scale: u32,
    pad: u32,
    bar_w: u32,
    gap: u32,
    /// (position 0..1 from the bottom, text)
    labels: Vec<(f64, String)>,
}

impl Layout {
    /// The layout for a picture `width`×`height`, or `None` when there is no finite range
    /// or the picture is too small to hold a readable bar beside the views.
    pub fn new(width: u32, height: u32, colors: &Resolved) -> Option<Self> {
        let (lo, hi) = colors.range?;
        let labels = if colors.map == ColorMap::Diverging {
            vec![(0.0, lo), (0.5, 0.0), (1.0, hi)]
        } else if hi > lo {
            vec![(0.0, lo), (0.5, 0.5 * (lo + hi)), (1.0, hi)]
        } else {
            vec![(0.5, lo)]
        };
        let labels: Vec<(f64, String)> = labels
            .into_iter()
            .map(|(t, v)| (t, format_value(v)))
            .collect();
        let scale = (height / 180).max(1);
        let pad = (height / 40).max(3);
        let bar_w = (height / 20).max(6);
        let gap = 2 * scale + 1;
        let label_w = labels
            .iter()
            .map(|(_, s)| text_width(s, scale))
            .max()
            .unwrap_or(0);
        let strip = pad + bar_w + gap + label_w + pad;
        let bar_h = height.saturating_sub(2 * (pad + GLYPH_H * scale));
        if strip.saturating_mul(2) > width || bar_h < 16 {
            return None;
        }
        Some(Self {
            width: strip,
            height,
            scale,
            pad,
            bar_w,
            gap,
            labels,
        })
    }

    /// Draws the bar in the strip starting at column `x0`.
    pub fn draw(&self, img: &mut Image, colors: &Resolved, x0: u32, background: [u8; 3]) {
        let luma = 0.299 * f64::from(background[0])
            + 0.587 * f64::from(background[1])
            + 0.114 * f64::from(background[2]);
        let ink = if luma > 128.0 {
            [32, 32, 32]
        } else {
            [224, 224, 224]
        };
        let top = self.pad + GLYPH_H * self.scale;
        let bottom = self.height - top; // exclusive
        let h = f64::from(bottom - top);
        let (bx0, bx1) = (x0 + self.pad, x0 + self.pad + self.bar_w); // exclusive
        for y in top..bottom {
            // The top row is the high end exactly, the bottom row the low end.
            let t = 1.0 - f64::from(y - top) / (h - 1.0);
            let c = colors.lut[(t * 255.0 + 0.5) as usize].map(|v| (v + 0.5) as u8);
            for x in bx0..bx1 {
                img.set_pixel(x, y, c);
            }
        }
        // Outline.
        for x in bx0 - 1..=bx1 {
            img.set_pixel(x, top - 1, ink);
            img.set_pixel(x, bottom, ink);
        }
        for y in top - 1..=bottom {
            img.set_pixel(bx0 - 1, y, ink);
            img.set_pixel(bx1, y, ink);
        }
        // Ticks and labels, centred on their values.
        for (t, text) in &self.labels {
            let yi = bottom - 1 - (t * (h - 1.0)).round() as u32;
            for x in bx1..bx1 + self.gap - self.scale {
                img.set_pixel(x, yi, ink);
            }
            let ty = i64::from(yi) - i64::from(GLYPH_H * self.scale / 2);
            draw_text(img, i64::from(bx1 + self.gap), ty, self.scale, text, ink);
        }
    }
}
