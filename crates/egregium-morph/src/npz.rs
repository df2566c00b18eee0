//! NumPy's `.npz` (a zip archive of `.npy` arrays) and `.npy` (NEP 1: a magic string, a
//! Python-literal header dictionary, the raw array data), written and read without a zip
//! library.
//!
//! Writing: every entry stored (no compression, as `numpy.savez`), little-endian, C order,
//! `.npy` format version 1.0, zip entries dated 1980-01-01 so that the same arrays give the
//! same bytes. Archives and entries are limited to 4 GiB (no zip64 records are written).
//!
//! Reading: stored and deflated entries (`numpy.savez` and `numpy.savez_compressed`), zip64
//! sizes and offsets as Python's `zipfile` writes them, CRC-32 checked; `.npy` versions 1,
//! 2 and 3, C or Fortran order, little- or big-endian `f4`/`f8`, integer types of 1 to 8
//! bytes and unicode strings (`<U…`). Anything else — object arrays (pickles), encrypted
//! entries, a header that lies about the data's length — is an [`Error::ModelFile`]
//! naming the entry.

use crate::error::Error;

/// The elements of an array.
#[derive(Clone, Debug, PartialEq)]
pub enum NpyData {
    /// Floating-point values (`f4` are widened exactly to `f64`).
    F64(Vec<f64>),
    /// Signed or unsigned integers (unsigned 64-bit values past `i64::MAX` are an error).
    I64(Vec<i64>),
    /// 32-bit unsigned integers (written as `<u4`; read `<u4` arrays come back as
    /// [`NpyData::I64`]).
    U32(Vec<u32>),
    /// One unicode string (a 0-d `<U…` array).
    Str(String),
}

/// One array: its shape (empty for a scalar) and its elements in C order.
#[derive(Clone, Debug, PartialEq)]
pub struct NpyArray {
    /// The dimensions, outermost first.
    pub shape: Vec<usize>,
    /// The elements, row-major.
    pub data: NpyData,
}

impl NpyArray {
    /// A 0-d float array.
    pub fn scalar_f64(v: f64) -> Self {
        Self {
            shape: vec![],
            data: NpyData::F64(vec![v]),
        }
    }
    /// A 0-d integer array.
    pub fn scalar_i64(v: i64) -> Self {
        Self {
            shape: vec![],
            data: NpyData::I64(vec![v]),
        }
    }
    /// A 0-d string array.
    pub fn string(s: &str) -> Self {
        Self {
            shape: vec![],
            data: NpyData::Str(s.to_owned()),
        }
    }
}

/// The bytes of one `.npy` file holding `a`.
///
/// # Errors
/// [`Error::Invalid`] when the shape's product is not the element count.
pub fn npy_bytes(a: &NpyArray) -> Result<Vec<u8>, Error> {
    let count: usize = a.shape.iter().product();
    let (descr, len) = match &a.data {
        NpyData::F64(v) => ("<f8".to_string(), v.len()),
        NpyData::I64(v) => ("<i8".to_string(), v.len()),
        NpyData::U32(v) => ("<u4".to_string(), v.len()),
        NpyData::Str(s) => (format!("<U{}", s.chars().count().max(1)), 1),
    };
    if count != len {
        return Err(Error::Invalid(format!(
            "array of shape {:?} with {len} elements",
            a.shape
        )));
    }
    let shape = match a.shape.len() {
        0 => "()".to_string(),
        1 => format!("({},)", a.shape[0]),
        _ => format!(
            "({})",
            a.shape
                .iter()
                .map(usize::to_string)
                .collect::<Vec<_>>()
                .join(", ")
        ),
    };
    let mut header = format!("{{'descr': '{descr}', 'fortran_order': False, 'shape': {shape}, }}");
    // magic (6) + version (2) + length (2) + header + '\n', padded to a multiple of 64
    let total = 10 + header.len() + 1;
    header.extend(std::iter::repeat_n(' ', total.next_multiple_of(64) - total));
    header.push('\n');
    let mut out = Vec::with_capacity(10 + header.len() + len * 8);
    out.extend_from_slice(b"\x93NUMPY\x01\x00");
    let hl = u16::try_from(header.len())
        .map_err(|_| Error::Invalid("npy header longer than 65535 bytes".into()))?;
    out.extend_from_slice(&hl.to_le_bytes());
    out.extend_from_slice(header.as_bytes());
    match &a.data {
        NpyData::F64(v) => v
            .iter()
            .for_each(|x| out.extend_from_slice(&x.to_le_bytes())),
        NpyData::I64(v) => v
            .iter()
            .for_each(|x| out.extend_from_slice(&x.to_le_bytes())),
        NpyData::U32(v) => v
            .iter()
            .for_each(|x| out.extend_from_slice(&x.to_le_bytes())),
        NpyData::Str(s) => {
            let n = s.chars().count().max(1);
            for c in s.chars() {
                out.extend_from_slice(&(c as u32).to_le_bytes());
            }
            for _ in s.chars().count()..n {
                out.extend_from_slice(&0u32.to_le_bytes());
            }
        }
    }
    Ok(out)
}

/// The bytes of an `.npz` archive holding the named arrays (entry `NAME.npy` for each), in
/// the given order, all stored.
///
/// # Errors
/// [`Error::Invalid`] for an array whose shape does not match its data, or an archive past
/// 4 GiB.
pub fn npz_bytes(arrays: &[(&str, NpyArray)]) -> Result<Vec<u8>, Error> {
    let too_big = || Error::Invalid("an .npz past 4 GiB (zip64 is not written)".into());
    let mut out = Vec::new();
    let mut central = Vec::new();
    for (name, a) in arrays {
        let data = npy_bytes(a)?;
        let fname = format!("{name}.npy");
        let crc = crc32fast::hash(&data);
        let size = u32::try_from(data.len()).map_err(|_| too_big())?;
        let offset = u32::try_from(out.len()).map_err(|_| too_big())?;
        let name_len = u16::try_from(fname.len()).map_err(|_| too_big())?;
        // local file header
        out.extend_from_slice(&0x0403_4b50u32.to_le_bytes());
        out.extend_from_slice(&20u16.to_le_bytes()); // version needed
        out.extend_from_slice(&0u16.to_le_bytes()); // flags
        out.extend_from_slice(&0u16.to_le_bytes()); // method: stored
        out.extend_from_slice(&0u16.to_le_bytes()); // time 00:00
        out.extend_from_slice(&0x0021u16.to_le_bytes()); // date 1980-01-01
        out.extend_from_slice(&crc.to_le_bytes());
        out.extend_from_slice(&size.to_le_bytes());
        out.extend_from_slice(&size.to_le_bytes());
        out.extend_from_slice(&name_len.to_le_bytes());
        out.extend_from_slice(&0u16.to_le_bytes()); // extra length
        out.extend_from_slice(fname.as_bytes());
        out.extend_from_slice(&data);
        // central directory entry
        central.extend_from_slice(&0x0201_4b50u32.to_le_bytes());
        central.extend_from_slice(&20u16.to_le_bytes()); // version made by
        central.extend_from_slice(&20u16.to_le_bytes()); // version needed
        central.extend_from_slice(&0u16.to_le_bytes());
        central.extend_from_slice(&0u16.to_le_bytes());
        central.extend_from_slice(&0u16.to_le_bytes());
        central.extend_from_slice(&0x0021u16.to_le_bytes());
        central.extend_from_slice(&crc.to_le_bytes());
        central.extend_from_slice(&size.to_le_bytes());
        central.extend_from_slice(&size.to_le_bytes());
        central.extend_from_slice(&name_len.to_le_bytes());
        central.extend_from_slice(&[0u8; 12]); // extra, comment, disk, internal, external
        central.extend_from_slice(&offset.to_le_bytes());
        central.extend_from_slice(fname.as_bytes());
    }
    let cd_offset = u32::try_from(out.len()).map_err(|_| too_big())?;
    let cd_size = u32::try_from(central.len()).map_err(|_| too_big())?;
    let entries = u16::try_from(arrays.len()).map_err(|_| too_big())?;
    out.extend_from_slice(&central);
    out.extend_from_slice(&0x0605_4b50u32.to_le_bytes());
    out.extend_from_slice(&[0u8; 4]); // disk numbers
    out.extend_from_slice(&entries.to_le_bytes());
    out.extend_from_slice(&entries.to_le_bytes());
    out.extend_from_slice(&cd_size.to_le_bytes());
    out.extend_from_slice(&cd_offset.to_le_bytes());
    out.extend_from_slice(&0u16.to_le_bytes()); // comment length
    Ok(out)
}

// offsets come from the file: every range is checked, none can overflow
fn u16_at(b: &[u8], at: usize) -> Option<u16> {
    Some(u16::from_le_bytes(
        b.get(at..at.checked_add(2)?)?.try_into().ok()?,
    ))
}
fn u32_at(b: &[u8], at: usize) -> Option<u32> {
    Some(u32::from_le_bytes(
        b.get(at..at.checked_add(4)?)?.try_into().ok()?,
    ))
}
fn u64_at(b: &[u8], at: usize) -> Option<u64> {
    Some(u64::from_le_bytes(
        b.get(at..at.checked_add(8)?)?.try_into().ok()?,
    ))
}

/// The arrays of an `.npz` archive, in the order of its central directory, named without
/// the `.npy` suffix.
///
/// # Errors
/// [`Error::ModelFile`] naming the entry for anything that is not a well-formed archive of
/// `.npy` files of the supported types (see the module documentation), a CRC mismatch, or
/// sizes that disagree with the bytes.
pub fn read_npz(bytes: &[u8]) -> Result<Vec<(String, NpyArray)>, Error> {
    let bad = |r: &str| Error::model(format!("not a valid .npz (zip) file: {r}"));
    // end of central directory: the last signature within 64 KiB + 22 bytes of the end
    let lo = bytes.len().saturating_sub(22 + 65535);
    let eocd = (lo..=bytes.len().saturating_sub(22))
        .rev()
        .find(|&i| u32_at(bytes, i) == Some(0x0605_4b50))
        .ok_or_else(|| bad("no end-of-central-directory record"))?;
    let mut n_entries = u64::from(u16_at(bytes, eocd + 10).ok_or_else(|| bad("truncated"))?);
    let mut cd_offset = u64::from(u32_at(bytes, eocd + 16).ok_or_else(|| bad("truncated"))?);
    if (n_entries == 0xFFFF || cd_offset == 0xFFFF_FFFF) && eocd >= 20 {
        // zip64 end of central directory locator, then record
        if u32_at(bytes, eocd - 20) == Some(0x0706_4b50) {
            let rec = u64_at(bytes, eocd - 12).ok_or_else(|| bad("truncated zip64 locator"))?;
            let rec = usize::try_from(rec).map_err(|_| bad("zip64 record offset"))?;
            if u32_at(bytes, rec) != Some(0x0606_4b50) {
                return Err(bad("zip64 end-of-central-directory record missing"));
            }
            n_entries = u64_at(bytes, rec + 32).ok_or_else(|| bad("truncated"))?;
            cd_offset = u64_at(bytes, rec + 48).ok_or_else(|| bad("truncated"))?;
        }
    }
    let mut at = usize::try_from(cd_offset).map_err(|_| bad("central directory offset"))?;
    // every entry takes at least 46 bytes of directory: cap the count by the bytes
    if n_entries > (bytes.len() / 46) as u64 {
        return Err(bad("more entries declared than the file can hold"));
    }
    let mut out = Vec::with_capacity(n_entries as usize);
    for _ in 0..n_entries {
        if u32_at(bytes, at) != Some(0x0201_4b50) {
            return Err(bad("bad central directory entry"));
        }
        let field = |off| u16_at(bytes, at + off).ok_or_else(|| bad("truncated"));
        let flags = field(8)?;
        let method = field(10)?;
        let crc = u32_at(bytes, at + 16).ok_or_else(|| bad("truncated"))?;
        let mut csize = u64::from(u32_at(bytes, at + 20).ok_or_else(|| bad("truncated"))?);
        let mut usize_ = u64::from(u32_at(bytes, at + 24).ok_or_else(|| bad("truncated"))?);
        let (nl, el, cl) = (
            field(28)? as usize,
            field(30)? as usize,
            field(32)? as usize,
        );
        let mut local = u64::from(u32_at(bytes, at + 42).ok_or_else(|| bad("truncated"))?);
        // `at` is below the file's length (a signature was read there): no overflow
        let name_bytes = bytes
            .get(at + 46..at + 46 + nl)
            .ok_or_else(|| bad("truncated entry name"))?;
        let name = String::from_utf8_lossy(name_bytes).into_owned();
        let extra = bytes
            .get(at + 46 + nl..at + 46 + nl + el)
            .ok_or_else(|| bad("truncated extra field"))?;
        // zip64 extended information: the 0xFFFFFFFF fields, in order
        let mut e = 0;
        while e + 4 <= extra.len() {
            let id = u16_at(extra, e).unwrap_or(0);
            let len = u16_at(extra, e + 2).unwrap_or(0) as usize;
            if id == 1 {
                let mut p = e + 4;
                for v in [&mut usize_, &mut csize, &mut local] {
                    if *v == 0xFFFF_FFFF {
                        *v = u64_at(extra, p)
                            .ok_or_else(|| bad(&format!("{name}: truncated zip64 field")))?;
                        p += 8;
                    }
                }
            }
            e += 4 + len;
        }
        at += 46 + nl + el + cl;
        let ent = |r: &str| Error::model(format!("entry {name}: {r}"));
        if flags & 1 != 0 {
            return Err(ent("encrypted"));
        }
        let local = usize::try_from(local).map_err(|_| ent("offset past the file"))?;
        if u32_at(bytes, local) != Some(0x0403_4b50) {
            return Err(ent("no local header at the offset the directory gives"));
        }
        let lnl = u16_at(bytes, local + 26).ok_or_else(|| ent("truncated"))? as usize;
        let lel = u16_at(bytes, local + 28).ok_or_else(|| ent("truncated"))? as usize;
        // `local` is below the file's length (a signature was read there)
        let start = local + 30 + lnl + lel;
        let csize = usize::try_from(csize).map_err(|_| ent("size past the file"))?;
        let raw = start
            .checked_add(csize)
            .and_then(|end| bytes.get(start..end))
            .ok_or_else(|| ent("data runs past the end of the file"))?;
        let usize_ = usize::try_from(usize_).map_err(|_| ent("size past memory"))?;
        let data: std::borrow::Cow<'_, [u8]> = match method {
            0 => raw.into(),
            8 => {
                // the declared size caps the output: a deflate bomb cannot allocate more
                let v = miniz_oxide::inflate::decompress_to_vec_with_limit(raw, usize_)
                    .map_err(|e| ent(&format!("cannot inflate: {e:?}")))?;
                v.into()
            }
            m => {
                return Err(ent(&format!(
                    "compression method {m} (only stored and deflate are read)"
                )));
            }
        };
        if data.len() != usize_ {
            return Err(ent(&format!(
                "{} bytes, the directory says {usize_}",
                data.len()
            )));
        }
        if crc32fast::hash(&data) != crc {
            return Err(ent("CRC-32 mismatch (damaged file)"));
        }
        let key = name.strip_suffix(".npy").unwrap_or(&name).to_owned();
        let arr = read_npy(&data).map_err(|r| ent(&r))?;
        out.push((key, arr));
    }
    Ok(out)
}

/// Parses one `.npy` file.
///
/// # Errors
/// A message saying what is wrong (the caller names the entry).
pub fn read_npy(b: &[u8]) -> Result<NpyArray, String> {
    if b.len() < 10 || &b[..6] != b"\x93NUMPY" {
        return Err("not an .npy array (no \\x93NUMPY magic)".into());
    }
    let (hlen, hstart): (usize, usize) = match b[6] {
        1 => (u16_at(b, 8).unwrap_or(0) as usize, 10),
        2 | 3 => (u32_at(b, 8).ok_or("truncated header")? as usize, 12),
        v => return Err(format!("unsupported .npy version {v}")),
    };
    let header = b
        .get(hstart..hstart.saturating_add(hlen))
        .ok_or("header runs past the end")?;
    let header = std::str::from_utf8(header).map_err(|_| "header is not text")?;
    let descr = dict_value(header, "descr").ok_or("header has no 'descr'")?;
    let descr = descr
        .strip_prefix('\'')
        .and_then(|d| d.strip_suffix('\''))
        .ok_or_else(|| format!("unsupported descr {descr} (structured or object array)"))?;
    let fortran = match dict_value(header, "fortran_order") {
        Some("True") => true,
        Some("False") => false,
        _ => return Err("header has no fortran_order True/False".into()),
    };
    let shape_s = dict_value(header, "shape").ok_or("header has no 'shape'")?;
    let inner = shape_s
        .strip_prefix('(')
        .and_then(|s| s.strip_suffix(')'))
        .ok_or_else(|| format!("bad shape {shape_s}"))?;
    let mut shape = Vec::new();
    for p in inner.split(',').map(str::trim).filter(|p| !p.is_empty()) {
        shape.push(
            p.parse::<usize>()
                .map_err(|_| format!("bad shape {shape_s}"))?,
        );
    }
    let count = shape
        .iter()
        .try_fold(1usize, |a, &d| a.checked_mul(d))
        .ok_or("shape overflows")?;
    let body = &b[hstart + hlen..];
    let (order, kind, size) = {
        let mut c = descr.chars();
        let order = c.next().ok_or("empty descr")?;
        let kind = c.next().ok_or("bad descr")?;
        let size: usize = c.as_str().parse().map_err(|_| {
            format!("unsupported dtype {descr} (object arrays and pickles are not read)")
        })?;
        (order, kind, size)
    };
    let big = match order {
        '<' | '|' | '=' => false,
        '>' => true,
        _ => return Err(format!("bad descr {descr}")),
    };
    let item = if kind == 'U' { size * 4 } else { size };
    if item == 0 || count.checked_mul(item) != Some(body.len()) {
        return Err(format!(
            "shape {shape:?} of {descr} needs {} data bytes, the file has {}",
            count.saturating_mul(item),
            body.len()
        ));
    }
    let word = |chunk: &[u8]| -> u64 {
        let mut v = 0u64;
        if big {
            for &x in chunk {
                v = (v << 8) | u64::from(x);
            }
        } else {
            for &x in chunk.iter().rev() {
                v = (v << 8) | u64::from(x);
            }
        }
        v
    };
    let mut data = match (kind, size) {
        ('f', 8) => NpyData::F64(
            body.chunks_exact(8)
                .map(|c| f64::from_bits(word(c)))
                .collect(),
        ),
        ('f', 4) => NpyData::F64(
            body.chunks_exact(4)
                .map(|c| f64::from(f32::from_bits(word(c) as u32)))
                .collect(),
        ),
        ('i', 1 | 2 | 4 | 8) => {
            let shift = 64 - 8 * size as u32;
            NpyData::I64(
                body.chunks_exact(size)
                    .map(|c| ((word(c) << shift) as i64) >> shift)
                    .collect(),
            )
        }
        ('u' | 'b', 1 | 2 | 4 | 8) => NpyData::I64(
            body.chunks_exact(size)
                .map(|c| i64::try_from(word(c)).map_err(|_| "unsigned value past i64".to_string()))
                .collect::<Result<_, _>>()?,
        ),
        ('U', _) => {
            if count != 1 {
                return Err("only 0-d or single string arrays are read".into());
            }
            let s: String = body
                .chunks_exact(4)
                .map(|c| word(c) as u32)
                .take_while(|&u| u != 0)
                .map(|u| char::from_u32(u).ok_or("bad character in string"))
                .collect::<Result<_, _>>()?;
            NpyData::Str(s)
        }
        _ => return Err(format!("unsupported dtype {descr}")),
    };
    if fortran && shape.len() >= 2 {
        if shape.len() > 2 {
            return Err("Fortran-order arrays of more than 2 dimensions are not read".into());
        }
        let (r, c) = (shape[0], shape[1]);
        match &mut data {
            NpyData::F64(v) => transpose_fortran(v, r, c),
            NpyData::I64(v) => transpose_fortran(v, r, c),
            NpyData::U32(v) => transpose_fortran(v, r, c),
            NpyData::Str(_) => {}
        }
    }
    Ok(NpyArray { shape, data })
}

/// Reorders a column-major `r × c` array to row-major.
fn transpose_fortran<T: Copy>(v: &mut Vec<T>, r: usize, c: usize) {
    let src = std::mem::take(v);
    let mut dst = Vec::with_capacity(src.len());
    for i in 0..r {
        for j in 0..c {
            dst.push(src[j * r + i]);
        }
    }
    *v = dst;
}

/// The text of `'key': VALUE` in a Python dict literal, up to the next top-level comma.
fn dict_value<'a>(header: &'a str, key: &str) -> Option<&'a str> {
    let pat = format!("'{key}'");
    let at = header.find(&pat)? + pat.len();
    let rest = header[at..].trim_start().strip_prefix(':')?.trim_start();
    let mut depth = 0i32;
    let mut quote = false;
    for (i, ch) in rest.char_indices() {
        match ch {
            '\'' => quote = !quote,
            '(' | '[' if !quote => depth += 1,
            ')' | ']' if !quote => depth -= 1,
            ',' | '}' if !quote && depth == 0 => return Some(rest[..i].trim()),
            _ => {}
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn npz_round_trips_every_type() {
        let arrays = vec![
            (
                "a",
                NpyArray {
                    shape: vec![2, 3],
                    data: NpyData::F64(vec![1.0, -0.0, f64::MIN_POSITIVE, 1e300, 0.1, -7.5]),
                },
            ),
            (
                "b",
                NpyArray {
                    shape: vec![3],
                    data: NpyData::I64(vec![-1, 0, i64::MAX]),
                },
            ),
            ("s", NpyArray::string("similarity")),
            ("x", NpyArray::scalar_f64(2.5)),
        ];
        let bytes = npz_bytes(&arrays).unwrap();
        let back = read_npz(&bytes).unwrap();
        assert_eq!(back.len(), 4);
        for ((n, a), (m, b)) in arrays.iter().zip(&back) {
            assert_eq!(n, m);
            assert_eq!(a, b);
        }
        // the same arrays give the same bytes
        assert_eq!(bytes, npz_bytes(&arrays).unwrap());
    }

    #[test]
    fn u32_reads_back_as_integers() {
        let a = NpyArray {
            shape: vec![2, 2],
            data: NpyData::U32(vec![0, 1, 2, u32::MAX]),
        };
        let b = read_npy(&npy_bytes(&a).unwrap()).unwrap();
        assert_eq!(b.shape, vec![2, 2]);
        assert_eq!(b.data, NpyData::I64(vec![0, 1, 2, i64::from(u32::MAX)]));
    }

    #[test]
    fn header_is_64_byte_aligned() {
        let bytes = npy_bytes(&NpyArray::scalar_i64(3)).unwrap();
        let hl = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
        assert_eq!((10 + hl) % 64, 0);
        assert_eq!(bytes[10 + hl - 1], b'\n');
    }

    #[test]
    fn lies_and_damage_are_errors() {
        let arrays = vec![(
            "a",
            NpyArray {
                shape: vec![4],
                data: NpyData::F64(vec![1.0, 2.0, 3.0, 4.0]),
            },
        )];
        let good = npz_bytes(&arrays).unwrap();
        // a flipped data byte: CRC mismatch
        let mut b = good.clone();
        let at = good.len() - 22 - 50 - 3;
        b[at] ^= 1;
        let e = read_npz(&b).unwrap_err().to_string();
        assert!(e.contains("CRC"), "{e}");
        // truncation: no end record
        assert!(read_npz(&good[..good.len() - 30]).is_err());
        // a header claiming more elements than the data holds
        let mut npy = npy_bytes(&arrays[0].1).unwrap();
        let s = String::from_utf8_lossy(&npy[10..]).into_owned();
        let pos = s.find("(4,)").unwrap() + 10;
        npy[pos + 1] = b'5';
        let e = read_npy(&npy).unwrap_err();
        assert!(e.contains("needs 40 data bytes, the file has 32"), "{e}");
        // object arrays are refused
        let mut obj = b"\x93NUMPY\x01\x00".to_vec();
        let mut h = "{'descr': '|O', 'fortran_order': False, 'shape': (1,), }".to_string();
        while !(10 + h.len() + 1).is_multiple_of(64) {
            h.push(' ');
        }
        h.push('\n');
        obj.extend_from_slice(&(h.len() as u16).to_le_bytes());
        obj.extend_from_slice(h.as_bytes());
        obj.extend_from_slice(&[0; 8]);
        let e = read_npy(&obj).unwrap_err();
        assert!(e.contains("unsupported dtype |O"), "{e}");
        assert!(read_npz(b"PK").is_err());
        assert!(read_npz(b"").is_err());
    }

    #[test]
    fn fortran_order_and_big_endian() {
        // 2×2 Fortran-order big-endian f8: [[1, 2], [3, 4]] stored 1 3 2 4
        let mut b = b"\x93NUMPY\x01\x00".to_vec();
        let mut h = "{'descr': '>f8', 'fortran_order': True, 'shape': (2, 2), }".to_string();
        while !(10 + h.len() + 1).is_multiple_of(64) {
            h.push(' ');
        }
        h.push('\n');
        b.extend_from_slice(&(h.len() as u16).to_le_bytes());
        b.extend_from_slice(h.as_bytes());
        for v in [1.0f64, 3.0, 2.0, 4.0] {
            b.extend_from_slice(&v.to_be_bytes());
        }
        let a = read_npy(&b).unwrap();
        assert_eq!(a.data, NpyData::F64(vec![1.0, 2.0, 3.0, 4.0]));
    }
}
