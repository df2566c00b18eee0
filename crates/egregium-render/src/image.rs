//! The picture: 8-bit sRGB pixels, written and read as PNG.

use std::io::Cursor;
use std::path::{Path, PathBuf};

/// Errors of writing or reading a picture.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The PNG encoder or decoder failed.
    #[error("PNG: {0}")]
    Png(String),
    /// A PNG other than 8-bit RGB or RGBA was given to [`Image::from_png_bytes`].
    #[error("unsupported PNG: {0} (8-bit RGB or RGBA expected)")]
    UnsupportedPng(String),
    /// Writing or reading a file failed.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// What went wrong.
        source: std::io::Error,
    },
}

/// An RGB picture, 8 bits per channel, rows from the top, no padding.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Image {
    width: u32,
    height: u32,
    rgb: Vec<u8>,
}

impl Image {
    /// A picture of one colour.
    ///
    /// # Panics
    /// If `width` or `height` is 0.
    pub fn filled(width: u32, height: u32, color: [u8; 3]) -> Self {
        assert!(width > 0 && height > 0, "an image needs at least one pixel");
        let n = width as usize * height as usize;
        let mut rgb = Vec::with_capacity(3 * n);
        for _ in 0..n {
            rgb.extend_from_slice(&color);
        }
        Self { width, height, rgb }
    }

    /// Width in pixels.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height in pixels.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// The pixels, `3 * width * height` bytes, row-major from the top-left.
    pub fn pixels(&self) -> &[u8] {
        &self.rgb
    }

    /// The colour at `(x, y)`, `(0, 0)` being the top-left pixel.
    ///
    /// # Panics
    /// If `(x, y)` is outside the picture.
    pub fn pixel(&self, x: u32, y: u32) -> [u8; 3] {
        assert!(x < self.width && y < self.height, "pixel out of range");
        let i = 3 * (y as usize * self.width as usize + x as usize);
        [self.rgb[i], self.rgb[i + 1], self.rgb[i + 2]]
    }

    /// Sets the colour at `(x, y)`; outside the picture does nothing.
    pub fn set_pixel(&mut self, x: u32, y: u32, color: [u8; 3]) {
        if x < self.width && y < self.height {
            let i = 3 * (y as usize * self.width as usize + x as usize);
            self.rgb[i..i + 3].copy_from_slice(&color);
        }
    }

    /// The picture encoded as an 8-bit RGB PNG.
    ///
    /// # Errors
    /// [`Error::Png`] if the encoder fails (it does not for a well-formed picture).
    pub fn to_png_bytes(&self) -> Result<Vec<u8>, Error> {
        let mut out = Vec::new();
        {
            let mut enc = png::Encoder::new(&mut out, self.width, self.height);
            enc.set_color(png::ColorType::Rgb);
            enc.set_depth(png::BitDepth::Eight);
            enc.set_compression(png::Compression::Fast);
            let mut writer = enc.write_header().map_err(|e| Error::Png(e.to_string()))?;
            writer
                .write_image_data(&self.rgb)
                .map_err(|e| Error::Png(e.to_string()))?;
            writer.finish().map_err(|e| Error::Png(e.to_string()))?;
        }
        Ok(out)
    }

    /// Writes the picture as an 8-bit RGB PNG file (replacing it).
    ///
    /// # Errors
    /// [`Error::Io`] naming the file, or [`Error::Png`].
    pub fn write_png(&self, path: impl AsRef<Path>) -> Result<(), Error> {
        let path = path.as_ref();
        let bytes = self.to_png_bytes()?;
        std::fs::write(path, bytes).map_err(|source| Error::Io {
            path: path.to_path_buf(),
            source,
        })
    }

    /// Decodes an 8-bit RGB or RGBA PNG (alpha dropped), e.g. a golden picture.
    ///
    /// # Errors
    /// [`Error::Png`] for a broken file, [`Error::UnsupportedPng`] for other colour types or
    /// bit depths.
    pub fn from_png_bytes(bytes: &[u8]) -> Result<Self, Error> {
        let decoder = png::Decoder::new(Cursor::new(bytes));
        let mut reader = decoder.read_info().map_err(|e| Error::Png(e.to_string()))?;
        let size = reader
            .output_buffer_size()
            .ok_or_else(|| Error::Png("image too large".into()))?;
        let mut buf = vec![0; size];
        let info = reader
            .next_frame(&mut buf)
            .map_err(|e| Error::Png(e.to_string()))?;
        if info.bit_depth != png::BitDepth::Eight {
            return Err(Error::UnsupportedPng(format!("{:?}", info.bit_depth)));
        }
        let channels = match info.color_type {
            png::ColorType::Rgb => 3,
            png::ColorType::Rgba => 4,
            other => return Err(Error::UnsupportedPng(format!("{other:?}"))),
        };
        let (w, h) = (info.width, info.height);
        let stride = info.line_size;
        let mut rgb = Vec::with_capacity(3 * w as usize * h as usize);
        for row in buf.chunks(stride).take(h as usize) {
            for px in row[..channels * w as usize].chunks(channels) {
                rgb.extend_from_slice(&px[..3]);
            }
        }
        Ok(Self {
            width: w,
            height: h,
            rgb,
        })
    }

    /// Reads a PNG file (see [`from_png_bytes`](Self::from_png_bytes)).
    ///
    /// # Errors
    /// [`Error::Io`] naming the file, or a decoding error.
    pub fn read_png(path: impl AsRef<Path>) -> Result<Self, Error> {
        let path = path.as_ref();
        let bytes = std::fs::read(path).map_err(|source| Error::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Self::from_png_bytes(&bytes)
    }

    /// The bounding box `(x0, y0, x1, y1)` (inclusive) of the pixels inside
    /// `[x_from, x_to)` that differ from `background`, or `None` if there are none.
    pub fn content_bounds(
        &self,
        background: [u8; 3],
        x_from: u32,
        x_to: u32,
    ) -> Option<(u32, u32, u32, u32)> {
        let mut b: Option<(u32, u32, u32, u32)> = None;
        for y in 0..self.height {
            for x in x_from..x_to.min(self.width) {
                if self.pixel(x, y) != background {
                    b = Some(match b {
                        None => (x, y, x, y),
                        Some((x0, y0, x1, y1)) => (x0.min(x), y0.min(y), x1.max(x), y1.max(y)),
                    });
                }
            }
        }
        b
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn png_round_trip_is_exact() {
        let mut img = Image::filled(5, 3, [10, 20, 30]);
        img.set_pixel(4, 2, [255, 0, 128]);
        img.set_pixel(9, 9, [1, 1, 1]); // outside: ignored
        let bytes = img.to_png_bytes().unwrap();
        let back = Image::from_png_bytes(&bytes).unwrap();
        assert_eq!(back, img);
        assert_eq!(back.pixel(4, 2), [255, 0, 128]);
        assert_eq!(img.content_bounds([10, 20, 30], 0, 5), Some((4, 2, 4, 2)));
    }

    #[test]
    fn broken_png_is_an_error() {
        assert!(Image::from_png_bytes(b"\x89PNG\r\n\x1a\nnot really").is_err());
        assert!(Image::from_png_bytes(b"").is_err());
    }
}
