//! LZF (Marc Lehmann's liblzf format), the compression of PCD's `binary_compressed` data.
//!
//! A stream of chunks, each led by a control byte `c`: `c < 32` is a run of `c + 1` literal
//! bytes; otherwise a back reference of length `(c >> 5) + 2` (a length field of 7 takes
//! one more byte, added) at distance `((c & 31) << 8 | next byte) + 1` before the output's
//! end.

/// Decompresses `input` into exactly `expected` bytes.
///
/// # Errors
/// A message for a stream that is truncated, refers before the start of the output, or
/// makes more or fewer than `expected` bytes (more than 88 bytes per input byte is refused
/// before anything is allocated).
pub(crate) fn decompress(input: &[u8], expected: usize) -> Result<Vec<u8>, String> {
    // A 3-byte reference makes at most 264 bytes: a larger claim is refused before the
    // output is allocated.
    if expected > input.len().saturating_mul(88) {
        return Err(format!(
            "{} bytes of LZF data cannot make the {expected} bytes declared",
            input.len()
        ));
    }
    let mut out: Vec<u8> = Vec::with_capacity(expected);
    let mut i = 0;
    while i < input.len() {
        let c = input[i] as usize;
        i += 1;
        if c < 32 {
            let n = c + 1;
            let run = input
                .get(i..i + n)
                .ok_or("LZF data truncated inside a literal run")?;
            if out.len() + n > expected {
                return Err(format!(
                    "LZF data makes more than the {expected} bytes declared"
                ));
            }
            out.extend_from_slice(run);
            i += n;
        } else {
            let mut len = c >> 5;
            if len == 7 {
                len += *input.get(i).ok_or("LZF data truncated inside a length")? as usize;
                i += 1;
            }
            let low = *input
                .get(i)
                .ok_or("LZF data truncated inside a reference")? as usize;
            i += 1;
            let distance = ((c & 31) << 8 | low) + 1;
            let len = len + 2;
            if distance > out.len() {
                return Err("LZF data refers before the start of its output".into());
            }
            if out.len() + len > expected {
                return Err(format!(
                    "LZF data makes more than the {expected} bytes declared"
                ));
            }
            let start = out.len() - distance;
            // byte by byte: a reference may overlap what it writes
            for k in 0..len {
                let b = out[start + k];
                out.push(b);
            }
        }
    }
    if out.len() != expected {
        return Err(format!(
            "LZF data makes {} bytes, the header declares {expected}",
            out.len()
        ));
    }
    Ok(out)
}

const HASH_BITS: u32 = 14;
const MAX_DISTANCE: usize = 1 << 13;
const MAX_LEN: usize = 255 + 7 + 2;
const MAX_LITERALS: usize = 32;

/// Compresses `input` (greedy matching over a hash of 3-byte prefixes, as liblzf).
pub(crate) fn compress(input: &[u8]) -> Vec<u8> {
    let mut out = Vec::with_capacity(input.len() / 2 + 16);
    let mut table = vec![usize::MAX; 1 << HASH_BITS];
    let mut literals_at = 0; // start of the pending literal run
    let mut i = 0;
    let flush = |out: &mut Vec<u8>, from: usize, to: usize| {
        let mut s = from;
        while s < to {
            let n = (to - s).min(MAX_LITERALS);
            out.push((n - 1) as u8);
            out.extend_from_slice(&input[s..s + n]);
            s += n;
        }
    };
    while i + 2 < input.len() {
        let h = hash(&input[i..i + 3]);
        let candidate = table[h];
        table[h] = i;
        let ok = candidate != usize::MAX
            && i - candidate <= MAX_DISTANCE
            && input[candidate..candidate + 3] == input[i..i + 3];
        if !ok {
            i += 1;
            continue;
        }
        let mut len = 3;
        while len < MAX_LEN && i + len < input.len() && input[candidate + len] == input[i + len] {
            len += 1;
        }
        flush(&mut out, literals_at, i);
        let distance = i - candidate - 1;
        let l = len - 2;
        if l < 7 {
            out.push(((l << 5) | (distance >> 8)) as u8);
        } else {
            out.push(((7 << 5) | (distance >> 8)) as u8);
            out.push((l - 7) as u8);
        }
        out.push((distance & 0xff) as u8);
        i += len;
        literals_at = i;
    }
    flush(&mut out, literals_at, input.len());
    out
}

fn hash(b: &[u8]) -> usize {
    let v = u32::from(b[0]) << 16 | u32::from(b[1]) << 8 | u32::from(b[2]);
    (v.wrapping_mul(2_654_435_761) >> (32 - HASH_BITS)) as usize
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trips_and_compresses_repetition() {
        let mut rng = egregium_core::rng::SplitMix64::new(3);
        let random: Vec<u8> = (0..5000).map(|_| rng.next_u64() as u8).collect();
        let repeated: Vec<u8> = (0..20_000).map(|i| (i % 7) as u8).collect();
        let floats: Vec<u8> = (0..3000)
            .flat_map(|i| (1.0f32 + (i / 10) as f32 * 0.25).to_le_bytes())
            .collect();
        for data in [
            vec![],
            vec![9],
            vec![1, 2],
            random,
            repeated.clone(),
            floats,
        ] {
            let c = compress(&data);
            assert_eq!(decompress(&c, data.len()).unwrap(), data);
        }
        assert!(compress(&repeated).len() < repeated.len() / 50);
    }

    /// A hand-made stream: literals "abc", then a reference of length 5 at distance 3
    /// (overlapping: "abcab"), as liblzf writes it.
    #[test]
    fn decodes_overlapping_references() {
        let stream = [2, b'a', b'b', b'c', (3 << 5), 2];
        assert_eq!(decompress(&stream, 8).unwrap(), b"abcabcab");
        assert!(decompress(&stream, 9).unwrap_err().contains("declares 9"));
        assert!(decompress(&stream, 7).unwrap_err().contains("more than"));
        assert!(
            decompress(&[(3 << 5), 0], 5)
                .unwrap_err()
                .contains("before the start")
        );
        assert!(decompress(&[5, 1, 2], 6).unwrap_err().contains("truncated"));
    }
}
