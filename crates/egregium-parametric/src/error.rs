//! The error type of egregium-parametric.

/// What can go wrong when building or evaluating parametric curves, surfaces and patches.
/// Every variant names what was wrong: the object and parameter, the control net, or the
/// line of a `.bpt` file.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum Error {
    /// A built-in curve or surface was asked for by a name that does not exist.
    #[error("unknown {kind} `{name}`; valid names: {valid}")]
    UnknownName {
        /// `"curve"` or `"surface"`.
        kind: &'static str,
        /// The name asked for.
        name: String,
        /// The valid names, comma separated.
        valid: String,
    },
    /// A built-in was given a parameter it does not have.
    #[error("{object} has no parameter `{name}`; valid parameters: {valid}")]
    UnknownParameter {
        /// The built-in's name.
        object: String,
        /// The parameter asked for.
        name: String,
        /// Its valid parameters, comma separated (or `none`).
        valid: String,
    },
    /// A parameter value is outside what the object accepts (a radius ≤ 0, a NaN, …).
    #[error("{object}: parameter `{name}` = {value} is invalid: {reason}")]
    InvalidParameter {
        /// The object (built-in name or type).
        object: String,
        /// The parameter.
        name: String,
        /// The value given.
        value: f64,
        /// What it must satisfy.
        reason: String,
    },
    /// Control points, knots, weights or degrees do not make a valid curve or patch.
    #[error("invalid {object}: {reason}")]
    InvalidControl {
        /// The kind of object (`"B-spline surface"`, `"Bézier patch"`, `"polyline"` …).
        object: &'static str,
        /// What is wrong, naming the offending index.
        reason: String,
    },
    /// An arc length outside `[0, length]` was asked for.
    #[error("arc length {s} is outside [0, {length}]")]
    ArcLengthOutOfRange {
        /// The arc length asked for.
        s: f64,
        /// The curve's total length.
        length: f64,
    },
    /// A sample or grid count is 0, too small for the request, or beyond the documented cap.
    #[error("{what} = {value} is invalid: {reason}")]
    InvalidCount {
        /// Which count (`"samples"`, `"grid steps in u"`, …).
        what: &'static str,
        /// The count given.
        value: usize,
        /// The accepted range.
        reason: String,
    },
    /// A `.bpt` patch file is malformed; `line` is 1-based (the line after the last one
    /// when the file ended early: then `reason` says what was missing).
    #[error("bpt line {line}: {reason}")]
    Bpt {
        /// The 1-based line number.
        line: usize,
        /// What is wrong there.
        reason: String,
    },
    /// A parameter outside the object's domain.
    #[error("{what} = {value} is outside the domain [{lo}, {hi}] of {object}")]
    OutOfDomain {
        /// Which parameter (`"t"`, `"u"`, `"v"`).
        what: &'static str,
        /// The value given.
        value: f64,
        /// The domain's start.
        lo: f64,
        /// The domain's end.
        hi: f64,
        /// The object, with its parameters (`torus (R = 1, r = 0.4)`).
        object: String,
    },
    /// Reading or writing a file failed.
    #[error("{path}: {message}")]
    Io {
        /// The file.
        path: String,
        /// The operating system's message.
        message: String,
    },
}
