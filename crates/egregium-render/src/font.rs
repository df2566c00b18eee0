//! A tiny built-in bitmap font: 5×7 glyphs for the characters of numbers (`0-9 . - + e`),
//! so that colour-bar labels need no font dependency.

use crate::image::Image;

/// Glyph width in font pixels.
pub const GLYPH_W: u32 = 5;
/// Glyph height in font pixels.
pub const GLYPH_H: u32 = 7;
/// Horizontal advance per character in font pixels (one column of spacing).
pub const ADVANCE: u32 = 6;

/// The rows of a glyph, top first; bit 4 is the leftmost column. `None` for characters the
/// font does not have.
fn glyph(c: char) -> Option<[u8; 7]> {
    Some(match c {
        '0' => [0x0E, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0E],
        '1' => [0x04, 0x0C, 0x04, 0x04, 0x04, 0x04, 0x0E],
        '2' => [0x0E, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1F],
        '3' => [0x1F, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0E],
        '4' => [0x02, 0x06, 0x0A, 0x12, 0x1F, 0x02, 0x02],
        '5' => [0x1F, 0x10, 0x1E, 0x01, 0x01, 0x11, 0x0E],
        '6' => [0x06, 0x08, 0x10, 0x1E, 0x11, 0x11, 0x0E],
        '7' => [0x1F, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08],
        '8' => [0x0E, 0x11, 0x11, 0x0E, 0x11, 0x11, 0x0E],
        '9' => [0x0E, 0x11, 0x11, 0x0F, 0x01, 0x02, 0x0C],
        '.' => [0x00, 0x00, 0x00, 0x00, 0x00, 0x0C, 0x0C],
        '-' => [0x00, 0x00, 0x00, 0x1F, 0x00, 0x00, 0x00],
        '+' => [0x00, 0x04, 0x04, 0x1F, 0x04, 0x04, 0x00],
        'e' => [0x00, 0x00, 0x0E, 0x11, 0x1F, 0x10, 0x0E],
        ' ' => [0; 7],
        _ => return None,
    })
}

/// Width in pixels of `text` drawn at `scale` (the last character without its spacing).
pub fn text_width(text: &str, scale: u32) -> u32 {
    let n = text.chars().count() as u32;
    if n == 0 {
        0
    } else {
        (n * ADVANCE - (ADVANCE - GLYPH_W)) * scale
    }
}

/// Draws `text` with its top-left corner at `(x, y)`, each font pixel a `scale`×`scale`
/// square. Characters the font lacks are drawn as a small box; pixels outside the image are
/// clipped.
pub fn draw_text(img: &mut Image, x: i64, y: i64, scale: u32, text: &str, color: [u8; 3]) {
    let s = i64::from(scale.max(1));
    for (k, c) in text.chars().enumerate() {
        let rows = glyph(c).unwrap_or([0x1F, 0x11, 0x11, 0x11, 0x11, 0x11, 0x1F]);
        let gx = x + k as i64 * i64::from(ADVANCE) * s;
        for (r, bits) in rows.iter().enumerate() {
            for col in 0..GLYPH_W as i64 {
                if bits & (0x10 >> col) == 0 {
                    continue;
                }
                for dy in 0..s {
                    for dx in 0..s {
                        let (px, py) = (gx + col * s + dx, y + r as i64 * s + dy);
                        if px >= 0 && py >= 0 {
                            img.set_pixel(px as u32, py as u32, color);
                        }
                    }
                }
            }
        }
    }
}

/// A short label for a value: `0`, three significant digits between 0.001 and 99 999
/// (`0.125`, `-3.5`, `1230`), scientific notation otherwise (`1.23e-5`, `-4.00e+7`).
/// Uses only characters the font has.
pub fn format_value(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return "0".to_owned();
    }
    let a = v.abs();
    if (1e-3..1e5).contains(&a) {
        let digits = (2 - a.log10().floor() as i32).clamp(0, 5) as usize;
        let s = format!("{v:.digits$}");
        let s = if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_owned()
        } else {
            s
        };
        if s == "-0" { "0".to_owned() } else { s }
    } else {
        let s = format!("{v:.2e}");
        match s.split_once('e') {
            Some((m, e)) if !e.starts_with('-') => format!("{m}e+{e}"),
            _ => s,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels_are_short_and_use_the_font() {
        let cases = [
            (0.0, "0"),
            (0.125, "0.125"),
            (-3.5, "-3.5"),
            (1234.0, "1234"),
            (0.5, "0.5"),
            (1.23456e-5, "1.23e-5"),
            (-4.0e7, "-4.00e+7"),
            (2.0, "2"),
            (99.95, "100"),
        ];
        for (v, want) in cases {
            let s = format_value(v);
            assert_eq!(s, want, "{v}");
            assert!(s.chars().all(|c| glyph(c).is_some()), "{s}");
        }
    }

    #[test]
    fn digits_are_drawn_distinctly() {
        let mut seen = std::collections::HashSet::new();
        for c in "0123456789.-+e".chars() {
            let g = glyph(c).unwrap();
            assert!(g.iter().any(|&r| r != 0), "{c} is blank");
            assert!(g.iter().all(|&r| r < 0x20), "{c} wider than 5");
            assert!(seen.insert(g), "{c} looks like another glyph");
        }
        let mut img = Image::filled(20, 9, [255; 3]);
        draw_text(&mut img, 1, 1, 1, "1", [0; 3]);
        // The "1" glyph: its stem is column 2 of the glyph, the foot row spans columns 1-3.
        assert_eq!(img.pixel(3, 2), [0; 3]);
        assert_eq!(img.pixel(2, 7), [0; 3]);
        assert_eq!(img.pixel(1, 1), [255; 3]);
        assert_eq!(text_width("12", 2), 22);
    }
}
