//! Numbers as the commands print them.

/// A float as CSV text: shortest round-trip form, `nan` for NaN.
pub(crate) fn num(x: f64) -> String {
    if x.is_nan() {
        "nan".to_owned()
    } else {
        format!("{x:?}")
    }
}
