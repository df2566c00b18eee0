//! NumPy's `.npy` format (version 1.0 and 2.0): one n-dimensional array of a fixed-size
//! numeric type, its header a Python dict literal `{'descr': '<f8', 'fortran_order':
//! False, 'shape': (h, w), }`, padded so that the data starts at a multiple of 64 bytes.
//! `numpy.load` and `numpy.save` read and write it; egregium writes little-endian C-order
//! arrays and reads both byte orders and both memory orders (Fortran order is transposed
//! back to C order, so `values` is always row-major, the last axis fastest).

use std::io::Write;

/// The element types read and written.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Dtype {
    /// `u1`
    U8,
    /// `u2` (16-bit depth images)
    U16,
    /// `u4`
    U32,
    /// `i4`
    I32,
    /// `i8`
    I64,
    /// `f4`
    F32,
    /// `f8`
    F64,
}

impl Dtype {
    /// Every type read and written.
    pub const ALL: [Dtype; 7] = [
        Dtype::U8,
        Dtype::U16,
        Dtype::U32,
        Dtype::I32,
        Dtype::I64,
        Dtype::F32,
        Dtype::F64,
    ];

    fn code(self) -> &'static str {
        match self {
            Dtype::U8 => "u1",
            Dtype::U16 => "u2",
            Dtype::U32 => "u4",
            Dtype::I32 => "i4",
            Dtype::I64 => "i8",
            Dtype::F32 => "f4",
            Dtype::F64 => "f8",
        }
    }

    fn size(self) -> usize {
        match self {
            Dtype::U8 => 1,
            Dtype::U16 => 2,
            Dtype::U32 | Dtype::I32 | Dtype::F32 => 4,
            Dtype::I64 | Dtype::F64 => 8,
        }
    }

    fn from_code(code: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|d| d.code() == code)
    }
}

/// An array read from a `.npy`: its shape (C order), its element type as stored, and its
/// values converted to `f64` (exactly, but for `i8` values beyond ±2⁵³, which round),
/// row-major.
#[derive(Clone, Debug, PartialEq)]
pub struct NpyArray {
    /// The shape, outermost axis first.
    pub shape: Vec<usize>,
    /// The element type of the file.
    pub dtype: Dtype,
    /// The values in C order.
    pub values: Vec<f64>,
}

/// Writes `values` (C order, `shape.iter().product()` of them) as a little-endian `.npy`
/// of `dtype`, converting each `f64` with `as` (so `F32` rounds to nearest, integer types
/// truncate toward zero and saturate; NaN becomes 0 for integers).
///
/// # Errors
/// The writer's, or `InvalidInput` when `values` does not have the shape's length.
pub fn write_npy(
    w: &mut dyn Write,
    shape: &[usize],
    dtype: Dtype,
    values: &[f64],
) -> std::io::Result<()> {
    write_npy_ordered(w, shape, dtype, values, false)
}

/// [`write_npy`] with the values in Fortran order (the first axis fastest) when `fortran`,
/// as the header then says (`numpy.load` gives the same array either way).
///
/// # Errors
/// As [`write_npy`].
pub fn write_npy_ordered(
    w: &mut dyn Write,
    shape: &[usize],
    dtype: Dtype,
    values: &[f64],
    fortran: bool,
) -> std::io::Result<()> {
    let n: usize = shape.iter().product();
    if n != values.len() {
        return Err(std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            format!("{} values for shape {shape:?} ({n})", values.len()),
        ));
    }
    let dims: Vec<String> = shape.iter().map(usize::to_string).collect();
    let tuple = match dims.len() {
        1 => format!("({},)", dims[0]),
        _ => format!("({})", dims.join(", ")),
    };
    let mut header = format!(
        "{{'descr': '<{}', 'fortran_order': {}, 'shape': {tuple}, }}",
        dtype.code(),
        if fortran { "True" } else { "False" }
    );
    // magic (6) + version (2) + length (2) + header + '\n' to a multiple of 64
    let used = 10 + header.len() + 1;
    header.push_str(&" ".repeat((64 - used % 64) % 64));
    header.push('\n');
    w.write_all(b"\x93NUMPY\x01\x00")?;
    let len = u16::try_from(header.len())
        .map_err(|_| std::io::Error::new(std::io::ErrorKind::InvalidInput, "shape too long"))?;
    w.write_all(&len.to_le_bytes())?;
    w.write_all(header.as_bytes())?;
    let mut buf = Vec::with_capacity(values.len().min(1 << 16) * dtype.size());
    for chunk in values.chunks(1 << 16) {
        buf.clear();
        for &x in chunk {
            match dtype {
                Dtype::U8 => buf.push(x as u8),
                Dtype::U16 => buf.extend_from_slice(&(x as u16).to_le_bytes()),
                Dtype::U32 => buf.extend_from_slice(&(x as u32).to_le_bytes()),
                Dtype::I32 => buf.extend_from_slice(&(x as i32).to_le_bytes()),
                Dtype::I64 => buf.extend_from_slice(&(x as i64).to_le_bytes()),
                Dtype::F32 => buf.extend_from_slice(&(x as f32).to_le_bytes()),
                Dtype::F64 => buf.extend_from_slice(&x.to_le_bytes()),
            }
        }
        w.write_all(&buf)?;
    }
    Ok(())
}

/// Reads a `.npy` held in `bytes`.
///
/// # Errors
/// A message saying what is wrong: not a `.npy` (magic), an unknown version, a header that
/// is not the dict NumPy writes, an element type other than those of [`Dtype`] (structured,
/// object, complex, bool, strings), or data shorter or longer than the shape says (checked
/// before anything is allocated for the values).
pub fn read_npy(bytes: &[u8]) -> Result<NpyArray, String> {
    let rest = bytes
        .strip_prefix(b"\x93NUMPY")
        .ok_or("not a .npy file (no \\x93NUMPY magic)")?;
    let (major, rest) = rest.split_first().ok_or("truncated header")?;
    let (_minor, rest) = rest.split_first().ok_or("truncated header")?;
    let (len, rest) = match major {
        1 if rest.len() >= 2 => (u16::from_le_bytes([rest[0], rest[1]]) as usize, &rest[2..]),
        2 | 3 if rest.len() >= 4 => (
            u32::from_le_bytes([rest[0], rest[1], rest[2], rest[3]]) as usize,
            &rest[4..],
        ),
        1..=3 => return Err("truncated header".into()),
        v => return Err(format!("unknown .npy version {v}")),
    };
    if rest.len() < len {
        return Err("truncated header".into());
    }
    let header = std::str::from_utf8(&rest[..len]).map_err(|_| "header is not text")?;
    let data = &rest[len..];
    let descr = dict_value(header, "descr").ok_or("header has no 'descr'")?;
    let descr = descr.trim_matches(|c| c == '\'' || c == '"');
    let (order, code) = match descr.as_bytes().first() {
        Some(b'<' | b'|') => (Endian::Little, &descr[1..]),
        Some(b'>') => (Endian::Big, &descr[1..]),
        Some(b'=') => (Endian::Little, &descr[1..]),
        _ => (Endian::Little, descr),
    };
    let dtype = Dtype::from_code(code).ok_or_else(|| {
        format!("element type {descr:?} is not one of u1, u2, u4, i4, i8, f4, f8")
    })?;
    let fortran = match dict_value(header, "fortran_order").map(str::trim) {
        Some("False") => false,
        Some("True") => true,
        _ => return Err("header has no 'fortran_order' True or False".into()),
    };
    let shape = parse_shape(dict_value(header, "shape").ok_or("header has no 'shape'")?)?;
    let n = shape
        .iter()
        .try_fold(1usize, |a, &d| a.checked_mul(d))
        .ok_or("the shape's size overflows")?;
    let want = n
        .checked_mul(dtype.size())
        .ok_or("the shape's size overflows")?;
    if data.len() != want {
        return Err(format!(
            "the shape {shape:?} of {} needs {want} bytes of data, the file has {}",
            code,
            data.len()
        ));
    }
    let mut values: Vec<f64> = data
        .chunks_exact(dtype.size())
        .map(|c| decode(c, dtype, order))
        .collect();
    if fortran && shape.len() > 1 {
        values = fortran_to_c(&values, &shape);
    }
    Ok(NpyArray {
        shape,
        dtype,
        values,
    })
}

#[derive(Clone, Copy)]
enum Endian {
    Little,
    Big,
}

fn decode(c: &[u8], dtype: Dtype, order: Endian) -> f64 {
    let mut b = [0u8; 8];
    b[..c.len()].copy_from_slice(c);
    if let Endian::Big = order {
        b[..c.len()].reverse();
    }
    match dtype {
        Dtype::U8 => f64::from(b[0]),
        Dtype::U16 => f64::from(u16::from_le_bytes([b[0], b[1]])),
        Dtype::U32 => f64::from(u32::from_le_bytes([b[0], b[1], b[2], b[3]])),
        Dtype::I32 => f64::from(i32::from_le_bytes([b[0], b[1], b[2], b[3]])),
        Dtype::I64 => i64::from_le_bytes(b) as f64,
        Dtype::F32 => f64::from(f32::from_le_bytes([b[0], b[1], b[2], b[3]])),
        Dtype::F64 => f64::from_le_bytes(b),
    }
}

/// The text after `'key':` up to the next top-level comma or the closing brace.
fn dict_value<'a>(header: &'a str, key: &str) -> Option<&'a str> {
    let at = header
        .find(&format!("'{key}'"))
        .or_else(|| header.find(&format!("\"{key}\"")))?;
    let rest = &header[at + key.len() + 2..];
    let rest = rest.trim_start().strip_prefix(':')?.trim_start();
    let mut depth = 0i32;
    for (i, ch) in rest.char_indices() {
        match ch {
            '(' | '[' => depth += 1,
            ')' | ']' => depth -= 1,
            ',' | '}' if depth == 0 => return Some(rest[..i].trim()),
            _ => {}
        }
    }
    None
}

fn parse_shape(s: &str) -> Result<Vec<usize>, String> {
    let inner = s
        .trim()
        .strip_prefix('(')
        .and_then(|t| t.strip_suffix(')'))
        .ok_or_else(|| format!("shape {s:?} is not a tuple"))?;
    inner
        .split(',')
        .map(str::trim)
        .filter(|t| !t.is_empty())
        .map(|t| {
            t.trim_end_matches('L')
                .parse::<usize>()
                .map_err(|_| format!("shape {s:?} has a dimension that is not a count"))
        })
        .collect()
}

/// Column-major values of `shape` in row-major order.
fn fortran_to_c(values: &[f64], shape: &[usize]) -> Vec<f64> {
    let n = values.len();
    let mut out = vec![0.0; n];
    let mut idx = vec![0usize; shape.len()];
    for (c, slot) in out.iter_mut().enumerate() {
        // the multi-index of C-order position c
        let mut r = c;
        for (k, &d) in shape.iter().enumerate().rev() {
            idx[k] = r % d;
            r /= d;
        }
        // its Fortran-order position
        let mut f = 0;
        for (k, &d) in shape.iter().enumerate().rev() {
            f = f * d + idx[k];
        }
        *slot = values[f];
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trips_every_dtype_and_pads_to_64() {
        let vals = [0.0, 1.0, 2.5, 65535.0, -3.0, 7.0];
        for dtype in Dtype::ALL {
            let mut bytes = Vec::new();
            write_npy(&mut bytes, &[2, 3], dtype, &vals).unwrap();
            let len = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
            assert_eq!((10 + len) % 64, 0);
            let a = read_npy(&bytes).unwrap();
            assert_eq!((a.shape.as_slice(), a.dtype), (&[2, 3][..], dtype));
            let want: Vec<f64> = vals
                .iter()
                .map(|&x| decode(&encode(x, dtype), dtype, Endian::Little))
                .collect();
            assert_eq!(a.values, want, "{dtype:?}");
        }
    }

    fn encode(x: f64, dtype: Dtype) -> Vec<u8> {
        let mut b = Vec::new();
        write_npy(&mut b, &[1], dtype, &[x]).unwrap();
        b[b.len() - dtype.size()..].to_vec()
    }

    /// A version 1.0 file with `header` and `data`, as NumPy lays it out.
    fn npy(header: &str, data: &[u8]) -> Vec<u8> {
        let mut bytes = b"\x93NUMPY\x01\x00".to_vec();
        let pad = (64 - (10 + header.len() + 1) % 64) % 64;
        let h = format!("{header}{}\n", " ".repeat(pad));
        bytes.extend_from_slice(&(h.len() as u16).to_le_bytes());
        bytes.extend_from_slice(h.as_bytes());
        bytes.extend_from_slice(data);
        bytes
    }

    /// `[[0, 1, 2], [3, 4, 5]]` as big-endian `i4` in Fortran order (what `np.save` writes
    /// for `np.asfortranarray(np.arange(6, dtype='>i4').reshape(2, 3))`).
    #[test]
    fn reads_big_endian_fortran_order() {
        let header = "{'descr': '>i4', 'fortran_order': True, 'shape': (2, 3), }";
        let data: Vec<u8> = [0i32, 3, 1, 4, 2, 5]
            .iter()
            .flat_map(|v| v.to_be_bytes())
            .collect();
        let bytes = npy(header, &data);
        let a = read_npy(&bytes).unwrap();
        assert_eq!(a.shape, [2, 3]);
        assert_eq!(a.values, [0.0, 1.0, 2.0, 3.0, 4.0, 5.0]);
    }

    #[test]
    fn fortran_order_round_trips_to_c_order() {
        // [[0, 1, 2], [3, 4, 5]] stored column by column
        let mut b = Vec::new();
        write_npy_ordered(
            &mut b,
            &[2, 3],
            Dtype::F64,
            &[0.0, 3.0, 1.0, 4.0, 2.0, 5.0],
            true,
        )
        .unwrap();
        assert_eq!(read_npy(&b).unwrap().values, [0.0, 1.0, 2.0, 3.0, 4.0, 5.0]);
    }

    #[test]
    fn bad_files_are_errors_not_panics() {
        let mut good = Vec::new();
        write_npy(&mut good, &[4], Dtype::F64, &[1.0; 4]).unwrap();
        assert!(read_npy(b"PK\x03\x04").unwrap_err().contains("magic"));
        assert!(
            read_npy(&good[..good.len() - 1])
                .unwrap_err()
                .contains("needs 32 bytes")
        );
        assert!(read_npy(&good[..20]).unwrap_err().contains("truncated"));
        let complex = npy(
            "{'descr': '<c8', 'fortran_order': False, 'shape': (1,), }",
            &[0; 8],
        );
        assert!(read_npy(&complex).unwrap_err().contains("element type"));
        let huge = npy(
            "{'descr': '<f8', 'fortran_order': False, 'shape': (99999999999, 99999999999), }",
            &[0; 8],
        );
        assert!(read_npy(&huge).unwrap_err().contains("overflows"));
        let lying = npy(
            "{'descr': '<f8', 'fortran_order': False, 'shape': (99999999,), }",
            &[0; 8],
        );
        assert!(
            read_npy(&lying)
                .unwrap_err()
                .contains("needs 799999992 bytes")
        );
        for cut in 0..good.len() {
            let _ = read_npy(&good[..cut]);
        }
    }
}
