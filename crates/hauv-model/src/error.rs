//! Error types of the model crate.

use thiserror::Error;

/// A numerical failure while evaluating the model.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ModelError {
    /// $|\cos\theta|$ below [`crate::MIN_COS_PITCH`]: $J(\eta)$ is singular (Assumption 3).
    #[error(
        "pitch θ = {theta} rad ({deg:.3}°) is within the singularity margin of ±90°: J(η) is not invertible (Assumption 3)",
        deg = theta.to_degrees()
    )]
    PitchSingularity {
        /// The pitch angle that was rejected, in radians.
        theta: f64,
    },
    /// $M(\epsilon)$ lost positive definiteness, so $\dot\nu$ cannot be solved for.
    #[error("M(ε) is not positive definite at ε_p = {eps_p:?}, ε_b = {eps_b}")]
    MassMatrixNotPositiveDefinite {
        /// Battery position where the factorisation failed.
        eps_p: [f64; 3],
        /// Ballast water mass where the factorisation failed.
        eps_b: f64,
    },
    /// A state or input contains NaN or ±∞.
    #[error("non-finite value in {what}")]
    NonFinite {
        /// Which quantity was not finite.
        what: &'static str,
    },
}

/// An invalid parameter set or parameter file.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ParamError {
    /// A field violates a validation rule.
    #[error("{source_name}: field `{field}`: {reason}")]
    Invalid {
        /// Where the parameters came from (a file path, or `built-in`).
        source_name: String,
        /// The field's name as it is spelled in the JSON file (e.g. `Lambda[2]`).
        field: String,
        /// What is wrong and what was expected.
        reason: String,
    },
    /// The file could not be parsed.
    #[error("{source_name}:{line}:{column}: field `{field}`: {message}")]
    Parse {
        /// The file.
        source_name: String,
        /// Path of the field in the JSON document (`.` when the error is at the top level).
        field: String,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// serde's description of what was expected.
        message: String,
    },
    /// The file could not be read.
    #[error("{source_name}: cannot read: {message}")]
    Io {
        /// The file.
        source_name: String,
        /// The operating system's message.
        message: String,
    },
}

impl ParamError {
    /// The field the error is about, if any.
    pub fn field(&self) -> Option<&str> {
        match self {
            ParamError::Invalid { field, .. } | ParamError::Parse { field, .. } => Some(field),
            ParamError::Io { .. } => None,
        }
    }
}

/// Parses JSON into `D`, reporting the path of the offending field and its line:column.
///
/// Shared by every JSON input of the workspace (parameters, states, missions).
pub fn from_json_str<D: serde::de::DeserializeOwned>(
    text: &str,
    source_name: &str,
) -> Result<D, ParamError> {
    let mut de = serde_json::Deserializer::from_str(text);
    let value = serde_path_to_error::deserialize(&mut de).map_err(|e| {
        let path = e.path().to_string();
        let inner = e.into_inner();
        ParamError::Parse {
            source_name: source_name.to_string(),
            field: path,
            line: inner.line(),
            column: inner.column(),
            message: strip_position(&inner.to_string()),
        }
    })?;
    de.end().map_err(|e| ParamError::Parse {
        source_name: source_name.to_string(),
        field: ".".into(),
        line: e.line(),
        column: e.column(),
        message: strip_position(&e.to_string()),
    })?;
    Ok(value)
}

/// Reads and parses a JSON file (see [`from_json_str`]).
pub fn from_json_file<D: serde::de::DeserializeOwned>(
    path: &std::path::Path,
) -> Result<D, ParamError> {
    let name = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| ParamError::Io {
        source_name: name.clone(),
        message: e.to_string(),
    })?;
    from_json_str(&text, &name)
}

/// serde_json appends " at line L column C"; we print the position ourselves.
fn strip_position(msg: &str) -> String {
    match msg.rfind(" at line ") {
        Some(i) => msg[..i].to_string(),
        None => msg.to_string(),
    }
}
