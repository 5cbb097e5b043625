//! Errors of the derivation checker: always with file and line:column.

use thiserror::Error;

/// A position in a derivation file (1-based).
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Pos {
    /// File name (shared by every position of one file).
    pub file: std::sync::Arc<str>,
    /// Line.
    pub line: usize,
    /// Column.
    pub col: usize,
}

impl std::fmt::Display for Pos {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}:{}:{}", self.file, self.line, self.col)
    }
}

/// A broken derivation file or an evaluation that cannot proceed.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum VerifyError {
    /// Syntax error.
    #[error("{pos}: syntax error: {msg}")]
    Syntax {
        /// Where.
        pos: Pos,
        /// What was expected.
        msg: String,
    },
    /// Unknown symbol, function or claim.
    #[error("{pos}: unknown {what} `{name}`")]
    Unknown {
        /// Where.
        pos: Pos,
        /// symbol, function, …
        what: &'static str,
        /// The name.
        name: String,
    },
    /// Shapes do not fit.
    #[error("{pos}: shape mismatch in {op}: {left} vs {right}")]
    Shape {
        /// Where.
        pos: Pos,
        /// The operation.
        op: String,
        /// Left operand's shape.
        left: String,
        /// Right operand's shape.
        right: String,
    },
    /// Any other problem with a definition (duplicate names, bad domain, …).
    #[error("{pos}: {msg}")]
    Invalid {
        /// Where.
        pos: Pos,
        /// What is wrong.
        msg: String,
    },
    /// Exact mode reached an operation that is not rational (the claim does not qualify).
    #[error("{pos}: not rational: {op}")]
    NotRational {
        /// Where.
        pos: Pos,
        /// The operation.
        op: String,
    },
    /// Exact mode divided by zero at this field point (the point is redrawn).
    #[error("{pos}: division by zero in GF(p) at this point")]
    FieldZero {
        /// Where.
        pos: Pos,
    },
    /// A directory holds no `*.hauv` file.
    #[error("{path}: no `*.hauv` file: nothing to check")]
    NothingToCheck {
        /// The directories.
        path: String,
    },
    /// A file or directory could not be read.
    #[error("{path}: cannot read: {msg}")]
    Io {
        /// The path.
        path: String,
        /// The OS message.
        msg: String,
    },
}

impl VerifyError {
    pub(crate) fn syntax(pos: Pos, msg: impl Into<String>) -> Self {
        VerifyError::Syntax {
            pos,
            msg: msg.into(),
        }
    }
    pub(crate) fn invalid(pos: &Pos, msg: impl Into<String>) -> Self {
        VerifyError::Invalid {
            pos: pos.clone(),
            msg: msg.into(),
        }
    }
    pub(crate) fn shape(pos: &Pos, op: &str, l: impl ToString, r: impl ToString) -> Self {
        VerifyError::Shape {
            pos: pos.clone(),
            op: op.into(),
            left: l.to_string(),
            right: r.to_string(),
        }
    }
}
