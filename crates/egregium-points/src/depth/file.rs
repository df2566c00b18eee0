//! Depth image files: 16-bit grayscale PNG (`z · scale` stored as an integer, 0 for no
//! depth), float `.npy` (`(height, width)`, `z` itself) and PFM (read; `z` itself).

use std::io::Cursor;
use std::path::Path;

use egregium_io::npy::{Dtype, read_npy, write_npy};

use super::{DepthMap, MAX_PIXELS, check_size};
use crate::error::{Error, Result};

/// The default scale of 16-bit PNG depth: 1000 stored units per scene unit (millimetres
/// for a scene in metres, as Open3D's `depth_scale` and most depth cameras).
pub const DEFAULT_PNG_SCALE: f64 = 1000.0;

fn bad(path: &Path, reason: impl Into<String>) -> Error {
    Error::DepthFile {
        path: path.to_path_buf(),
        reason: reason.into(),
    }
}

fn check_scale(scale: f64) -> Result<()> {
    if !(scale.is_finite() && scale > 0.0) {
        return Err(Error::InvalidArgument(format!(
            "the depth scale {scale} must be positive and finite"
        )));
    }
    Ok(())
}

/// Reads a depth image, the format by extension: `.png` (16-bit grayscale; `z = value /
/// scale`, 0 for no depth), `.npy` (a 2D `(height, width)` array of `f4`, `f8` or `u2`;
/// floats are `z` itself, `u2` is divided by `scale` as a PNG) or `.pfm` (grayscale `Pf`;
/// `z` itself, rows stored bottom-up as the format says).
///
/// # Errors
/// [`Error::Io`] when the file cannot be read; [`Error::DepthFile`] naming it for a PNG
/// that is not 16-bit grayscale (the bit depth and colour type found), an array that is
/// not 2D or of another type, a broken file, negative or infinite depths; a bad `scale`
/// or size as [`DepthMap::new`].
pub fn read_depth(path: impl AsRef<Path>, scale: f64) -> Result<DepthMap> {
    let path = path.as_ref();
    let bytes = std::fs::read(path).map_err(|source| Error::Io {
        path: path.to_path_buf(),
        source,
    })?;
    read_depth_bytes(&bytes, path, scale)
}

/// [`read_depth`] of bytes already in memory (`path` names the file in errors and gives
/// the format by its extension).
///
/// # Errors
/// As [`read_depth`].
pub fn read_depth_bytes(bytes: &[u8], path: &Path, scale: f64) -> Result<DepthMap> {
    check_scale(scale)?;
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let (w, h, depth) = match ext.as_deref() {
        Some("png") => read_png(bytes, path, scale)?,
        Some("npy") => read_npy_depth(bytes, path, scale)?,
        Some("pfm") => read_pfm(bytes, path)?,
        _ => {
            return Err(bad(
                path,
                "unknown depth image format (known: .png, .npy, .pfm)",
            ));
        }
    };
    DepthMap::new(w, h, depth).map_err(|e| match e {
        Error::InvalidArgument(reason) => bad(path, reason),
        e => e,
    })
}

type Raw = (usize, usize, Vec<f64>);

fn read_png(bytes: &[u8], path: &Path, scale: f64) -> Result<Raw> {
    let mut decoder = png::Decoder::new(Cursor::new(bytes));
    decoder.set_transformations(png::Transformations::IDENTITY);
    let mut reader = decoder
        .read_info()
        .map_err(|e| bad(path, format!("not a readable PNG: {e}")))?;
    let info = reader.info();
    let (w, h) = (info.width as usize, info.height as usize);
    if info.color_type != png::ColorType::Grayscale || info.bit_depth != png::BitDepth::Sixteen {
        return Err(bad(
            path,
            format!(
                "a depth PNG must be 16-bit grayscale, this one is {:?} at {} bits",
                info.color_type, info.bit_depth as u8
            ),
        ));
    }
    check_size(w, h).map_err(|e| bad(path, e.to_string()))?;
    let size = reader
        .output_buffer_size()
        .ok_or_else(|| bad(path, "image too large"))?;
    let mut buf = vec![0u8; size];
    let frame = reader
        .next_frame(&mut buf)
        .map_err(|e| bad(path, format!("broken PNG data: {e}")))?;
    let mut depth = Vec::with_capacity(w * h);
    for row in buf.chunks(frame.line_size).take(h) {
        for px in row[..2 * w].chunks_exact(2) {
            let raw = u16::from_be_bytes([px[0], px[1]]);
            depth.push(f64::from(raw) / scale);
        }
    }
    Ok((w, h, depth))
}

fn read_npy_depth(bytes: &[u8], path: &Path, scale: f64) -> Result<Raw> {
    let a = read_npy(bytes).map_err(|e| bad(path, e))?;
    let [h, w] = a.shape[..] else {
        return Err(bad(
            path,
            format!(
                "a depth array must be 2D (height, width), not of shape {:?}",
                a.shape
            ),
        ));
    };
    let depth = match a.dtype {
        Dtype::F32 | Dtype::F64 => a.values,
        Dtype::U16 => a.values.iter().map(|v| v / scale).collect(),
        other => {
            return Err(bad(
                path,
                format!("a depth array must be f4, f8 or u2, not {other:?}"),
            ));
        }
    };
    Ok((w, h, depth))
}

/// PFM: `Pf` (grayscale), `width height`, a scale whose sign is the byte order (negative:
/// little-endian), then float32 rows from the bottom row up.
fn read_pfm(bytes: &[u8], path: &Path) -> Result<Raw> {
    let mut fields = Vec::new();
    let mut at = 0;
    // four whitespace-separated header tokens, the last followed by one whitespace byte
    while fields.len() < 4 {
        while at < bytes.len() && bytes[at].is_ascii_whitespace() {
            at += 1;
        }
        let start = at;
        while at < bytes.len() && !bytes[at].is_ascii_whitespace() {
            at += 1;
        }
        if start == at || at - start > 32 {
            return Err(bad(path, "truncated or malformed PFM header"));
        }
        fields.push(String::from_utf8_lossy(&bytes[start..at]).into_owned());
    }
    at += 1;
    match fields[0].as_str() {
        "Pf" => {}
        "PF" => return Err(bad(path, "a colour PFM (PF): depth must be grayscale (Pf)")),
        _ => return Err(bad(path, "not a PFM file (no Pf header)")),
    }
    let num = |s: &str, what: &str| -> Result<usize> {
        s.parse::<usize>()
            .map_err(|_| bad(path, format!("the PFM {what} {s:?} is not a count")))
    };
    let (w, h) = (num(&fields[1], "width")?, num(&fields[2], "height")?);
    let order: f64 = fields[3].parse().map_err(|_| {
        bad(
            path,
            format!("the PFM scale {:?} is not a number", fields[3]),
        )
    })?;
    if w == 0 || h == 0 || w.checked_mul(h).is_none_or(|n| n > MAX_PIXELS) {
        return Err(bad(path, format!("a PFM of {w} × {h} pixels")));
    }
    let data = bytes.get(at..).unwrap_or_default();
    if data.len() != 4 * w * h {
        return Err(bad(
            path,
            format!(
                "{w} × {h} floats need {} bytes of data, the file has {}",
                4 * w * h,
                data.len()
            ),
        ));
    }
    let value = |c: &[u8]| {
        let b = [c[0], c[1], c[2], c[3]];
        f64::from(if order < 0.0 {
            f32::from_le_bytes(b)
        } else {
            f32::from_be_bytes(b)
        })
    };
    let mut depth = Vec::with_capacity(w * h);
    for row in (0..h).rev() {
        depth.extend(
            data[4 * w * row..4 * w * (row + 1)]
                .chunks_exact(4)
                .map(value),
        );
    }
    Ok((w, h, depth))
}

/// Writes a depth map, the format by extension: `.png` (16-bit grayscale,
/// `round(z · scale)`, 0 where there is no depth) or `.npy` (float32 `(height, width)`,
/// `z` itself, NaN kept). Written under a temporary name and moved into place when
/// complete.
///
/// # Errors
/// [`Error::InvalidArgument`] for a bad `scale` or, in a PNG, a depth whose `z · scale`
/// rounds past 65 535 (naming the pixel and the largest depth the scale can store: use a
/// smaller scale or `.npy`); [`Error::DepthFile`] for another extension; [`Error::Io`].
pub fn write_depth(path: impl AsRef<Path>, map: &DepthMap, scale: f64) -> Result<()> {
    let path = path.as_ref();
    check_scale(scale)?;
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let bytes = match ext.as_deref() {
        Some("png") => png_bytes(map, scale)?,
        Some("npy") => {
            let mut b = Vec::new();
            write_npy(&mut b, &[map.height, map.width], Dtype::F32, &map.depth)
                .map_err(|e| bad(path, e.to_string()))?;
            b
        }
        _ => return Err(bad(path, "depth maps are written as .png or .npy")),
    };
    let io = |source| Error::Io {
        path: path.to_path_buf(),
        source,
    };
    egregium_io::atomic::write_atomically(path, io, |w| w.write_all(&bytes).map_err(io))
}

fn png_bytes(map: &DepthMap, scale: f64) -> Result<Vec<u8>> {
    let mut raw = Vec::with_capacity(2 * map.depth.len());
    for (i, &z) in map.depth.iter().enumerate() {
        let q = if z > 0.0 { (z * scale).round() } else { 0.0 };
        if q > f64::from(u16::MAX) {
            return Err(Error::InvalidArgument(format!(
                "pixel (u = {}, v = {}) has depth {z}, more than the {} a 16-bit PNG holds at \
                 scale {scale}: use a smaller scale or .npy",
                i % map.width,
                i / map.width,
                f64::from(u16::MAX) / scale
            )));
        }
        raw.extend_from_slice(&(q as u16).to_be_bytes());
    }
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, map.width as u32, map.height as u32);
        enc.set_color(png::ColorType::Grayscale);
        enc.set_depth(png::BitDepth::Sixteen);
        enc.set_compression(png::Compression::Fast);
        let mut writer = enc
            .write_header()
            .map_err(|e| Error::InvalidArgument(format!("PNG: {e}")))?;
        writer
            .write_image_data(&raw)
            .map_err(|e| Error::InvalidArgument(format!("PNG: {e}")))?;
    }
    Ok(out)
}
