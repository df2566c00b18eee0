//! The `.bpt` patch format (Newell's teapot and its kin), read and written.
//!
//! ```text
//! 32                 number of patches
//! 3 3                degrees in u and v of the first patch
//! x y z              (m+1)(n+1) control points, one per line, row-major:
//! ...                P[0][0] P[0][1] … P[0][n] P[1][0] …  (the first index goes with u)
//! 3 3                the next patch …
//! ```
//!
//! Lines are whitespace-separated tokens; blank lines are skipped. The count line has one
//! non-negative integer, a degree line two integers in `1..=`[`MAX_BEZIER_DEGREE`], a point
//! line three finite numbers; anything after the last patch but whitespace is an error.
//! Every error names its 1-based line ([`Error::Bpt`]; the line after the last one when the
//! file ends early). Memory grows only with the data read: a declared count reserves
//! nothing, and a degree line can ask for at most `33² = 1089` points before they are seen.

use std::fmt::Write as _;

use crate::bezier::{BezierPatch, MAX_BEZIER_DEGREE};
use crate::error::Error;

/// The non-blank lines of a text with their 1-based numbers, and the number of the line
/// after the last one.
struct Lines<'a> {
    inner: std::iter::Enumerate<std::str::Lines<'a>>,
    end: usize,
}

impl<'a> Lines<'a> {
    fn next_tokens(&mut self) -> Option<(usize, Vec<&'a str>)> {
        for (i, line) in self.inner.by_ref() {
            let tokens: Vec<&str> = line.split_whitespace().collect();
            if !tokens.is_empty() {
                return Some((i + 1, tokens));
            }
        }
        None
    }
}

fn bpt(line: usize, reason: impl Into<String>) -> Error {
    Error::Bpt {
        line,
        reason: reason.into(),
    }
}

/// The next non-blank line, which must have `n` tokens; `what` names it in the errors.
fn expect<'a>(lines: &mut Lines<'a>, n: usize, what: &str) -> Result<(usize, Vec<&'a str>), Error> {
    let (line, tokens) = lines.next_tokens().ok_or_else(|| {
        bpt(
            lines.end,
            format!("unexpected end of file: expected {what}"),
        )
    })?;
    if tokens.len() != n {
        return Err(bpt(
            line,
            format!(
                "expected {what} ({n} values), found {} values",
                tokens.len()
            ),
        ));
    }
    Ok((line, tokens))
}

/// Reads the patches of a `.bpt` text (see the module documentation).
///
/// # Errors
/// [`Error::Bpt`] naming the line: a malformed or negative count, a count that does not
/// match the patches present (too few: the file ends early; too many: trailing data), a
/// degree of 0 or above [`MAX_BEZIER_DEGREE`], a line with the wrong number of values, a
/// number that does not parse or is not finite, trailing data.
pub fn read_bpt(text: &str) -> Result<Vec<BezierPatch>, Error> {
    let mut lines = Lines {
        inner: text.lines().enumerate(),
        end: text.lines().count() + 1,
    };
    let (line, t) = expect(&mut lines, 1, "the number of patches")?;
    let count: usize = t[0].parse().map_err(|_| {
        bpt(
            line,
            format!("`{}` is not a patch count (a non-negative integer)", t[0]),
        )
    })?;
    let mut patches = Vec::new();
    for k in 0..count {
        let what = format!("the degrees of patch {} of {count}", k + 1);
        let (line, t) = expect(&mut lines, 2, &what)?;
        let mut degree = [0usize; 2];
        for (d, tok) in degree.iter_mut().zip(&t) {
            *d = tok
                .parse()
                .ok()
                .filter(|d| (1..=MAX_BEZIER_DEGREE).contains(d))
                .ok_or_else(|| {
                    bpt(
                        line,
                        format!("degree `{tok}` is not an integer in 1..={MAX_BEZIER_DEGREE}"),
                    )
                })?;
        }
        let n = (degree[0] + 1) * (degree[1] + 1);
        let mut control = Vec::with_capacity(n);
        for c in 0..n {
            let what = format!("control point {} of {n} of patch {}", c + 1, k + 1);
            let (line, t) = expect(&mut lines, 3, &what)?;
            let mut p = [0.0; 3];
            for (x, tok) in p.iter_mut().zip(&t) {
                *x = tok
                    .parse::<f64>()
                    .map_err(|_| bpt(line, format!("`{tok}` is not a number")))?;
                if !x.is_finite() {
                    return Err(bpt(line, format!("coordinate `{tok}` is not finite")));
                }
            }
            control.push(p);
        }
        patches.push(BezierPatch::new(degree, control).map_err(|e| bpt(line, e.to_string()))?);
    }
    if let Some((line, _)) = lines.next_tokens() {
        return Err(bpt(
            line,
            format!("trailing data after the last of the {count} patches"),
        ));
    }
    Ok(patches)
}

/// Reads a `.bpt` file.
///
/// # Errors
/// [`Error::Io`] when the file cannot be read or is not UTF-8, else as [`read_bpt`].
pub fn read_bpt_file(path: &std::path::Path) -> Result<Vec<BezierPatch>, Error> {
    let io = |e: std::io::Error| Error::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    };
    let bytes = std::fs::read(path).map_err(io)?;
    let text = String::from_utf8(bytes).map_err(|e| Error::Io {
        path: path.display().to_string(),
        message: format!("not UTF-8 text: {e}"),
    })?;
    read_bpt(&text)
}

/// The `.bpt` text of the patches: every coordinate in the shortest form that reads back
/// to the same f64, so that `read_bpt(&write_bpt(p)) == p`.
pub fn write_bpt(patches: &[BezierPatch]) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "{}", patches.len());
    for p in patches {
        let [m, n] = p.degree();
        let _ = writeln!(s, "{m} {n}");
        for c in p.control() {
            let _ = writeln!(s, "{} {} {}", c[0], c[1], c[2]);
        }
    }
    s
}
