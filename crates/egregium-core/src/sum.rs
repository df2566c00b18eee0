//! Compensated summation, shared by the diagnosis here and the shape measures of
//! egregium-shape (its blocked sums feed this one).

/// Neumaier's compensated sum (Neumaier 1974; Kahan–Babuška): a running sum and the
/// rounding error of every addition, kept apart and added at the end, so that the result
/// is as if summed in twice the precision, whatever the order and the signs of the terms
/// (Kahan's original loses this when a term is larger than the running sum).
///
/// ```
/// use egregium_core::sum::Sum;
///
/// let mut s = Sum::default();
/// for x in [1.0, 1e100, 1.0, -1e100] {
///     s.add(x);
/// }
/// assert_eq!(s.value(), 2.0); // a plain sum gives 0
/// ```
#[derive(Clone, Copy, Debug, Default)]
pub struct Sum {
    s: f64,
    c: f64,
}

impl Sum {
    /// Adds `x`.
    #[inline]
    pub fn add(&mut self, x: f64) {
        let t = self.s + x;
        if self.s.abs() >= x.abs() {
            self.c += (self.s - t) + x;
        } else {
            self.c += (x - t) + self.s;
        }
        self.s = t;
    }

    /// The sum of the terms added so far (`0.0` for none).
    #[inline]
    pub fn value(self) -> f64 {
        self.s + self.c
    }
}
