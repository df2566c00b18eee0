//! The policy for NaN and infinite positions ([`NonFinite`]), applied the same way by the
//! readers that check one position at a time (OFF, STL).

use crate::NonFinite;
use crate::error::{KEEP_HINT, Location, ParseError, Warning, WarningKind};

/// Applies [`NonFinite`] to positions as a reader meets them: under `Reject` the first
/// non-finite one is an error naming where it is, under `Keep` they are counted for one
/// warning at the first of them.
pub(crate) struct FiniteCheck {
    reject: bool,
    count: usize,
    first: Location,
}

impl FiniteCheck {
    pub(crate) fn new(policy: NonFinite) -> Self {
        Self {
            reject: policy == NonFinite::Reject,
            count: 0,
            first: Location::File,
        }
    }

    /// Checks the position `p` found at `at`; `context` (e.g. ` in corner 2 of facet 7`) is
    /// appended to the coordinates in the error.
    #[inline]
    pub(crate) fn check(
        &mut self,
        p: [f64; 3],
        at: Location,
        context: impl FnOnce() -> String,
    ) -> Result<(), ParseError> {
        if p[0].is_finite() && p[1].is_finite() && p[2].is_finite() {
            return Ok(());
        }
        if self.reject {
            return Err(ParseError {
                location: at,
                reason: format!(
                    "non-finite coordinate ({} {} {}){}{KEEP_HINT}",
                    p[0],
                    p[1],
                    p[2],
                    context()
                ),
            });
        }
        if self.count == 0 {
            self.first = at;
        }
        self.count += 1;
        Ok(())
    }

    /// The warning about the kept positions, if there were any: `N {elements} with NaN or
    /// infinite coordinates kept{note}`.
    pub(crate) fn warning(&self, elements: &str, note: &str) -> Option<Warning> {
        (self.count > 0).then(|| Warning {
            location: self.first,
            kind: WarningKind::NonFinite,
            message: format!(
                "{} {elements} with NaN or infinite coordinates kept{note}",
                self.count
            ),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rejects_at_the_first_or_counts_from_the_first() {
        let mut c = FiniteCheck::new(NonFinite::Reject);
        assert!(c.check([0.0; 3], Location::Line(1), String::new).is_ok());
        let e = c
            .check([0.0, f64::NAN, 1.0], Location::Byte(9), || {
                " in corner 1".into()
            })
            .unwrap_err();
        assert_eq!(e.location, Location::Byte(9));
        assert_eq!(
            e.reason,
            format!("non-finite coordinate (0 NaN 1) in corner 1{KEEP_HINT}")
        );
        let mut c = FiniteCheck::new(NonFinite::Keep);
        assert!(c.warning("vertices", "").is_none());
        for (line, x) in [(2, 0.0), (3, f64::INFINITY), (4, 1.0), (5, f64::NAN)] {
            assert!(c.check([x; 3], Location::Line(line), String::new).is_ok());
        }
        let w = c.warning("corners", " (not welded)").unwrap();
        assert_eq!(w.location, Location::Line(3));
        assert_eq!(w.kind, WarningKind::NonFinite);
        assert_eq!(
            w.message,
            "2 corners with NaN or infinite coordinates kept (not welded)"
        );
    }
}
