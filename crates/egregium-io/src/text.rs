//! Shared helpers of the text readers and writers (OBJ, OFF, ASCII PLY, ASCII STL):
//! correctly rounded number parsing on byte slices, a line cursor that never allocates, and
//! shortest round-trip number formatting.

use crate::Location;
use crate::error::{ParseError, Warning, WarningKind};

/// Strips a UTF-8 byte-order mark (reporting it) and rejects UTF-16/32 text.
pub(crate) fn strip_bom<'a>(
    bytes: &'a [u8],
    warnings: &mut Vec<Warning>,
) -> Result<&'a [u8], ParseError> {
    if let Some(rest) = bytes.strip_prefix(b"\xEF\xBB\xBF") {
        warnings.push(Warning {
            location: Location::Byte(0),
            kind: WarningKind::ByteOrderMark,
            message: "UTF-8 byte-order mark skipped".into(),
        });
        return Ok(rest);
    }
    if bytes.starts_with(b"\xFF\xFE") || bytes.starts_with(b"\xFE\xFF") {
        return Err(ParseError::byte(
            0,
            "UTF-16 or UTF-32 text is not supported; convert the file to UTF-8 or ASCII",
        ));
    }
    Ok(bytes)
}

#[inline]
pub(crate) fn is_space(b: u8) -> bool {
    b == b' ' || b == b'\t' || b == b'\r' || b == 0x0C || b == 0x0B
}

/// A position in a text buffer with its 1-based line number. Lines end at `\n`; `\r` is
/// treated as white space, so CRLF files read like LF files.
pub(crate) struct Cursor<'a> {
    pub bytes: &'a [u8],
    pub pos: usize,
    pub line: u64,
}

impl<'a> Cursor<'a> {
    pub fn new(bytes: &'a [u8]) -> Self {
        Self {
            bytes,
            pos: 0,
            line: 1,
        }
    }

    #[inline]
    pub fn at_end(&self) -> bool {
        self.pos >= self.bytes.len()
    }

    /// Skips spaces and tabs (not newlines).
    #[inline]
    pub fn skip_spaces(&mut self) {
        while self.pos < self.bytes.len() && is_space(self.bytes[self.pos]) {
            self.pos += 1;
        }
    }

    /// Whether only spaces remain before the end of the line (or file).
    #[inline]
    pub fn at_line_end(&mut self) -> bool {
        self.skip_spaces();
        self.pos >= self.bytes.len() || self.bytes[self.pos] == b'\n'
    }

    /// The rest of the current line (without the newline), advancing to the next line.
    pub fn rest_of_line(&mut self) -> &'a [u8] {
        let start = self.pos;
        let end =
            memchr::memchr(b'\n', &self.bytes[start..]).map_or(self.bytes.len(), |i| start + i);
        self.pos = end;
        self.next_line();
        &self.bytes[start..end]
    }

    /// Moves past the next newline (or to the end).
    #[inline]
    pub fn next_line(&mut self) {
        match memchr::memchr(b'\n', &self.bytes[self.pos.min(self.bytes.len())..]) {
            Some(i) => {
                self.pos += i + 1;
                self.line += 1;
            }
            None => self.pos = self.bytes.len(),
        }
    }

    /// The next white-space separated token on this line, if any.
    #[inline]
    pub fn token(&mut self) -> Option<&'a [u8]> {
        self.skip_spaces();
        let start = self.pos;
        while self.pos < self.bytes.len()
            && !is_space(self.bytes[self.pos])
            && self.bytes[self.pos] != b'\n'
        {
            self.pos += 1;
        }
        (self.pos > start).then(|| &self.bytes[start..self.pos])
    }

    pub fn error(&self, reason: impl Into<String>) -> ParseError {
        ParseError::line(self.line, reason)
    }

    /// Parses the next token as a non-negative integer.
    #[inline]
    pub fn u64(&mut self, what: &str) -> Result<u64, ParseError> {
        let line = self.line;
        let t = self
            .token()
            .ok_or_else(|| ParseError::line(line, format!("missing {what}")))?;
        parse_u64(t).ok_or_else(|| ParseError::line(line, format!("bad {what} `{}`", show(t))))
    }
}

/// Parses a whole token as a float. Accepts what C's `strtod` accepts for decimal input,
/// including `nan` and `inf` (rejected or kept later by the non-finite policy).
#[inline]
pub(crate) fn parse_f64(t: &[u8]) -> Option<f64> {
    match fast_float2::parse_partial::<f64, _>(t) {
        Ok((x, n)) if n == t.len() => Some(x),
        _ => None,
    }
}

/// Parses a whole token as an unsigned integer (an optional leading `+`), failing on
/// overflow.
#[inline]
pub(crate) fn parse_u64(t: &[u8]) -> Option<u64> {
    let t = t.strip_prefix(b"+").unwrap_or(t);
    if t.is_empty() || t.len() > 20 {
        return None;
    }
    let mut v: u64 = 0;
    for &b in t {
        let d = b.wrapping_sub(b'0');
        if d > 9 {
            return None;
        }
        v = v.checked_mul(10)?.checked_add(d as u64)?;
    }
    Some(v)
}

/// Parses a whole token as a signed integer, failing on overflow.
#[inline]
pub(crate) fn parse_i64(t: &[u8]) -> Option<i64> {
    match t.split_first() {
        Some((b'-', rest)) => {
            let v = parse_u64(rest)?;
            if v <= i64::MAX as u64 + 1 {
                Some((v as i64).wrapping_neg())
            } else {
                None
            }
        }
        _ => i64::try_from(parse_u64(t)?).ok(),
    }
}

/// A token shown in an error message: lossy UTF-8, cut to 40 bytes.
pub(crate) fn show(t: &[u8]) -> String {
    let cut = &t[..t.len().min(40)];
    let mut s = String::from_utf8_lossy(cut).into_owned();
    if t.len() > 40 {
        s.push('…');
    }
    s
}

/// Appends the shortest decimal text that reads back as exactly `x`.
#[inline]
pub(crate) fn push_f64(out: &mut Vec<u8>, x: f64) {
    if x.is_finite() {
        // Żmij: the same shortest round-trip digits and layout as ryu (tested below on two
        // million values) but `1e+16` for ryu's `1e16`, in about a third of the time.
        let mut b = zmij::Buffer::new();
        let s = b.format_finite(x);
        // "1.0" → "1": shorter and still exact.
        let s = s.strip_suffix(".0").unwrap_or(s);
        // Positive exponents only from 1e16 on: ryu's form, without the `+`.
        match (x.abs() >= 1e16).then(|| s.split_once("e+")).flatten() {
            Some((m, e)) => {
                out.extend_from_slice(m.as_bytes());
                out.push(b'e');
                out.extend_from_slice(e.as_bytes());
            }
            None => out.extend_from_slice(s.as_bytes()),
        }
    } else if x.is_nan() {
        out.extend_from_slice(b"nan");
    } else if x > 0.0 {
        out.extend_from_slice(b"inf");
    } else {
        out.extend_from_slice(b"-inf");
    }
}

/// Parses a whole token as a 32-bit float, correctly rounded from the decimal text (not via
/// `f64`, which could round twice). Accepts what [`parse_f64`] accepts.
#[inline]
pub(crate) fn parse_f32(t: &[u8]) -> Option<f32> {
    match fast_float2::parse_partial::<f32, _>(t) {
        Ok((x, n)) if n == t.len() => Some(x),
        _ => None,
    }
}

/// Appends the shortest decimal text that reads back (as a 32-bit float) as exactly `x`.
#[inline]
pub(crate) fn push_f32(out: &mut Vec<u8>, x: f32) {
    if x.is_finite() {
        let mut b = ryu::Buffer::new();
        let s = b.format_finite(x);
        let s = s.strip_suffix(".0").unwrap_or(s);
        out.extend_from_slice(s.as_bytes());
    } else {
        push_f64(out, f64::from(x));
    }
}

/// Appends a signed integer in decimal.
#[inline]
pub(crate) fn push_i64(out: &mut Vec<u8>, v: i64) {
    if v < 0 {
        out.push(b'-');
    }
    push_u64(out, v.unsigned_abs());
}

/// Appends an unsigned integer in decimal.
#[inline]
pub(crate) fn push_u64(out: &mut Vec<u8>, v: u64) {
    // Two digits at a time from a table, appended as a fixed-length chunk and cut back: a
    // copy of constant length compiles to a few moves, where a copy of the number's own
    // length is a `memcpy` call (together the calls and the digit-by-digit division were a
    // third of the OBJ writer's instructions on large meshes).
    static PAIRS: [u8; 200] = {
        let mut t = [0u8; 200];
        let mut k = 0;
        while k < 100 {
            t[2 * k] = b'0' + (k / 10) as u8;
            t[2 * k + 1] = b'0' + (k % 10) as u8;
            k += 1;
        }
        t
    };
    let pair = |k: u32| {
        let k = k as usize * 2;
        [PAIRS[k], PAIRS[k + 1]]
    };
    let len = out.len();
    if v < 100_000_000 {
        // Up to 8 digits (every index a mesh file holds): two independent halves of four,
        // each two pairs, so the divisions do not wait on one another (the digit chain of
        // one division after another made this call latency-bound).
        let v = v as u32;
        let (hi, lo) = (v / 10_000, v % 10_000);
        let [a, b, c, d] = [hi / 100, hi % 100, lo / 100, lo % 100].map(pair);
        // The eight digits as one little-endian word, most significant first; its last n
        // bytes are the number: shifted down to the start, appended whole, cut back.
        let word = u64::from_le_bytes([a[0], a[1], b[0], b[1], c[0], c[1], d[0], d[1]]);
        let n = 1 + [10, 100, 1_000, 10_000, 100_000, 1_000_000, 10_000_000]
            .iter()
            .map(|&p| usize::from(v >= p))
            .sum::<usize>();
        out.extend_from_slice(&(word >> ((8 - n) * 8)).to_le_bytes());
        out.truncate(len + n);
        return;
    }
    // Right-aligned at 20 in a 40-byte buffer, so that the digits and whatever follows
    // them make one fixed 20-byte copy from a variable start.
    let mut tmp = [0u8; 40];
    let (mut i, mut x) = (20, v);
    while x >= 100 {
        i -= 2;
        [tmp[i], tmp[i + 1]] = pair((x % 100) as u32);
        x /= 100;
    }
    if x >= 10 {
        i -= 2;
        [tmp[i], tmp[i + 1]] = pair(x as u32);
    } else {
        i -= 1;
        tmp[i] = b'0' + x as u8;
    }
    let chunk: &[u8; 20] = tmp[i..i + 20].try_into().unwrap_or(&[0; 20]);
    out.extend_from_slice(chunk);
    out.truncate(len + 20 - i);
}

/// The decimal text of the integers `first, first + 1, …, first + n − 1`, each after a
/// space, tabulated once: a mesh writer appends a face corner as one copy of 8 bytes
/// instead of converting its index again at every corner (each vertex of a triangle mesh is
/// a corner of about six faces; the conversions were a third of the OBJ writer's
/// instructions on the 64-step teapot). A space and at most seven digits fill the 8 bytes,
/// so only numbers below 10⁷ are tabulated. The table holds 8 bytes per number, a third of
/// the positions' 24.
pub(crate) struct SpacedInts(Vec<u64>);

impl SpacedInts {
    /// The table of `first..first + n`, or `None` when the last of them has more than seven
    /// digits.
    pub(crate) fn new(first: u64, n: usize) -> Option<Self> {
        let end = first.checked_add(n as u64)?;
        if first >= 10_000_000 || end > 10_000_000 {
            return None;
        }
        let mut words = Vec::with_capacity(n);
        // The word of `first`, then each next one by a decimal increment of the last (most
        // carries stop at the last digit).
        let mut text = vec![b' '];
        push_u64(&mut text, first);
        let mut word = [0u8; 8];
        word[..text.len()].copy_from_slice(&text);
        let mut last = text.len() - 1;
        for k in 0..n {
            if k > 0 {
                let mut i = last;
                while word[i] == b'9' {
                    word[i] = b'0';
                    i -= 1;
                }
                if i == 0 {
                    // All nines: one digit more (below 10⁷, so it stays within the word).
                    word[1] = b'1';
                    last += 1;
                    word[last] = b'0';
                } else {
                    word[i] += 1;
                }
            }
            words.push(u64::from_le_bytes(word));
        }
        Some(Self(words))
    }

    /// Appends a space and the text of `first + i`.
    ///
    /// # Panics
    /// If `i` is not below the table's `n`.
    #[inline(always)]
    pub(crate) fn push(&self, out: &mut Vec<u8>, i: usize) {
        let word = self.0[i];
        // The text's bytes are all non-zero, the rest of the word zero.
        let n = 8 - (word.leading_zeros() / 8) as usize;
        let len = out.len();
        out.extend_from_slice(&word.to_le_bytes());
        out.truncate(len + n);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Żmij writes what ryu writes, digit for digit and in the same layout but for the `+`
    /// of positive exponents (which `push_f64` drops, so files stay byte-identical across
    /// the switch), on random bit patterns of every exponent and on the edge values.
    #[test]
    fn zmij_writes_what_ryu_writes() {
        let mut state = 0x2545_f491_4f6c_dd1d_u64;
        let mut values = vec![
            0.0,
            -0.0,
            1.0,
            0.1,
            1e-7,
            1e16,
            1e15,
            123456789012345680.0,
            f64::MIN_POSITIVE,
            f64::MAX,
            f64::MIN,
            5e-324,
        ];
        for _ in 0..1_000_000 {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            values.push(f64::from_bits(state));
            // Short decimals too, as files hold them.
            values.push((state % 2_000_001) as f64 / 1000.0 - 1000.0);
        }
        for x in values.into_iter().filter(|x| x.is_finite()) {
            let (mut a, mut b) = (ryu::Buffer::new(), zmij::Buffer::new());
            let r = a.format_finite(x);
            assert_eq!(r, b.format_finite(x).replacen("e+", "e", 1), "{x:e}");
            let mut out = Vec::new();
            push_f64(&mut out, x);
            assert_eq!(out, r.strip_suffix(".0").unwrap_or(r).as_bytes(), "{x:e}");
        }
    }

    /// The edge values of the layout, one by one against ryu (what the writer wrote before
    /// Żmij): every power of ten and its neighbours one and two ulps away (the switches
    /// between fixed and exponent notation sit at 1e-5 and 1e16), every integer of 1 to 17
    /// digits with its neighbours, the subnormals and the extremes, both signs.
    #[test]
    fn zmij_matches_ryu_at_the_layout_edges() {
        let mut values = vec![
            0.0,
            f64::MIN_POSITIVE,
            f64::MAX,
            f64::EPSILON,
            5e-324,
            1e-323,
            2.225073858507201e-308, // largest subnormal
            9007199254740992.0,     // 2^53
            9007199254740993.0,
            9999999999999998.0,
            99999999999999990.0,
            123456789012345680.0,
            1.7976931348623155e308,
        ];
        let step = |x: f64, k: i64| f64::from_bits((x.to_bits() as i64 + k) as u64);
        for e in -325..=308 {
            let p: f64 = format!("1e{e}").parse().unwrap();
            for k in -2..=2 {
                values.push(step(p, k));
            }
            for m in [2.0, 5.0, 9.0, 9.5, 9.99, 1.5] {
                values.push(m * p);
            }
        }
        let mut n = 1.0f64;
        for _ in 0..17 {
            n *= 10.0;
            for x in [n - 1.0, n, n + 1.0, n / 3.0, (n / 7.0).round()] {
                values.push(x);
            }
        }
        for bits in 1..2000u64 {
            values.push(f64::from_bits(bits)); // subnormals
            values.push(f64::from_bits(0x7fef_ffff_ffff_ffff - bits)); // near MAX
        }
        for x in values.clone() {
            values.push(-x);
        }
        for x in values.into_iter().filter(|x| x.is_finite()) {
            let mut a = ryu::Buffer::new();
            let r = a.format_finite(x);
            let mut out = Vec::new();
            push_f64(&mut out, x);
            let want = r.strip_suffix(".0").unwrap_or(r);
            assert_eq!(String::from_utf8(out).unwrap(), want, "{x:e}");
        }
    }

    /// The table writes what `push_u64` writes, after a space, at both ends of every
    /// length of seven digits and less; past seven digits there is no table.
    #[test]
    fn tabulated_integers_print_as_decimal() {
        for (first, n) in [(0, 1200), (1, 1000), (9_999_000, 1000), (99_990, 20)] {
            let t = SpacedInts::new(first, n).unwrap();
            for i in 0..n {
                let mut out = b"x".to_vec();
                t.push(&mut out, i);
                assert_eq!(out, format!("x {}", first + i as u64).into_bytes());
            }
        }
        assert!(SpacedInts::new(9_999_000, 1001).is_none());
        assert!(SpacedInts::new(u64::MAX, 2).is_none());
        assert!(SpacedInts::new(0, 0).is_some());
        assert!(SpacedInts::new(10_000_000, 0).is_none());
    }

    #[test]
    fn integers_print_as_decimal() {
        let mut cases = vec![
            0u64,
            7,
            9,
            10,
            42,
            99,
            100,
            101,
            12_345,
            u64::MAX,
            u64::MAX - 1,
        ];
        let mut p = 1u64;
        for _ in 0..19 {
            p *= 10;
            cases.extend([p - 1, p, p + 1]);
        }
        for v in cases {
            let mut out = b"x".to_vec();
            push_u64(&mut out, v);
            assert_eq!(out, format!("x{v}").into_bytes(), "{v}");
        }
    }

    #[test]
    fn numbers_parse_and_print_exactly() {
        for x in [
            0.1,
            -2.5e-33,
            3.274081e-33,
            1.0,
            123456.789,
            f64::MIN_POSITIVE,
        ] {
            let mut out = Vec::new();
            push_f64(&mut out, x);
            assert_eq!(
                parse_f64(&out),
                Some(x),
                "{}",
                String::from_utf8_lossy(&out)
            );
        }
        assert_eq!(parse_u64(b"18446744073709551615"), Some(u64::MAX));
        assert_eq!(parse_u64(b"18446744073709551616"), None);
        assert_eq!(parse_i64(b"-9223372036854775808"), Some(i64::MIN));
        assert_eq!(parse_i64(b"-3"), Some(-3));
        assert_eq!(parse_f64(b"1.5x"), None);
        assert_eq!(parse_u64(b""), None);
    }
}
