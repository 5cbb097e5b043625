//! Error types of the model crate.

use thiserror::Error;

/// A numerical failure while evaluating the model, or an argument of the wrong size.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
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
    /// A slice argument has the wrong number of entries.
    #[error("{what}: expected {expected} entries, found {found}")]
    Shape {
        /// Which argument.
        what: &'static str,
        /// The length it must have.
        expected: usize,
        /// The length it has.
        found: usize,
    },
}

/// An input file that could not be read or parsed — any JSON input of the workspace
/// (parameters, states, missions, campaign specs). Each kind of input wraps it in its own
/// error type ([`ParamError`], [`StateError`], and `MissionError`, `SpecError` downstream).
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum InputError {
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
    /// The file is larger than [`crate::MAX_INPUT_BYTES`] (or never ends, like `/dev/zero`).
    #[error(
        "{source_name}: larger than the input limit of {limit} bytes; not a parameter, state or mission file"
    )]
    TooLarge {
        /// The file.
        source_name: String,
        /// The limit in bytes.
        limit: u64,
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

impl InputError {
    /// The field the error is about, if any (a parse error's path).
    ///
    /// # Example
    /// ```
    /// let e = hauv_model::from_json_str::<[f64; 1]>(r#"["x"]"#, "inline").unwrap_err();
    /// assert_eq!(e.field(), Some("[0]"));
    /// ```
    pub fn field(&self) -> Option<&str> {
        match self {
            InputError::Parse { field, .. } => Some(field),
            InputError::Io { .. } | InputError::TooLarge { .. } => None,
        }
    }
}

/// A value that breaks a rule, named by the field that holds it: what the settings'
/// `validate` methods return (`ControllerSettings`, `AllocSettings`), so that a caller that
/// nests them — a mission's `controller` and `allocation` — names the field by its whole path
/// ([`FieldError::within`]) without reading it back out of a message.
///
/// # Example
/// ```
/// use hauv_model::FieldError;
/// let e = FieldError::new("k2[4]", "expected a positive gain, found 0");
/// assert_eq!(e.to_string(), "k2[4]: expected a positive gain, found 0");
/// assert_eq!(e.within("controller").field, "controller.k2[4]");
/// ```
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error("{field}: {reason}")]
pub struct FieldError {
    /// The field's name as it is spelled in the JSON file (e.g. `fuzzy.sigma`, `weights[2]`).
    pub field: String,
    /// What is wrong and what was expected.
    pub reason: String,
}

impl FieldError {
    /// The error of `field`.
    pub fn new(field: impl Into<String>, reason: impl Into<String>) -> Self {
        FieldError {
            field: field.into(),
            reason: reason.into(),
        }
    }

    /// The one check of a number every validator makes — the parameters', a mission's, the
    /// controller's and the allocation's settings, a campaign spec's: `Ok` when `ok` (the
    /// field's rule holds), else the error of `field` saying "expected {expected}, found
    /// {found}", the number written by [`crate::fmt_num`].
    ///
    /// # Example
    /// ```
    /// use hauv_model::FieldError;
    /// let hold: f64 = -1.0;
    /// let e = FieldError::check(hold.is_finite() && hold >= 0.0, "hold", "≥ 0", hold).unwrap_err();
    /// assert_eq!(e.to_string(), "hold: expected ≥ 0, found -1");
    /// assert!(FieldError::check(true, "hold", "≥ 0", 2.0).is_ok());
    /// assert_eq!(FieldError::check(false, "x", "> 0", 1e-300).unwrap_err().reason, "expected > 0, found 1e-300");
    /// ```
    pub fn check(
        ok: bool,
        field: impl Into<String>,
        expected: impl std::fmt::Display,
        found: f64,
    ) -> Result<(), FieldError> {
        if ok {
            Ok(())
        } else {
            Err(FieldError::new(
                field,
                format!("expected {expected}, found {}", crate::fmt_num(found)),
            ))
        }
    }

    /// The same error seen from the settings that hold these: `field` becomes
    /// `outer.field`.
    pub fn within(self, outer: &str) -> Self {
        FieldError {
            field: format!("{outer}.{}", self.field),
            reason: self.reason,
        }
    }
}

/// Defines the error type of one kind of input: a rule violated by a field (`Invalid`), or
/// the file itself unreadable (`Input`). Used for [`ParamError`] and [`StateError`] here and
/// for the mission and campaign-spec errors of `hauv-sim` and `hauv-campaign`.
#[macro_export]
macro_rules! input_error {
    ($(#[$doc:meta])* $name:ident, $what:literal) => {
        $(#[$doc])*
        #[derive(Debug, Clone, PartialEq, thiserror::Error)]
        #[non_exhaustive]
        pub enum $name {
            #[doc = concat!("A field of the ", $what, " violates a rule.")]
            #[error("{source_name}: field `{field}`: {reason}")]
            Invalid {
                #[doc = concat!("Where the ", $what, " came from (a file path, or `built-in`).")]
                source_name: String,
                /// The field's name as it is spelled in the JSON file (e.g. `Lambda[2]`).
                field: String,
                /// What is wrong and what was expected.
                reason: String,
            },
            /// The file could not be read or parsed.
            #[error(transparent)]
            Input(#[from] $crate::InputError),
        }

        impl $name {
            #[doc = concat!("The error of a field of the ", $what, " read from `source_name`.")]
            pub fn invalid(source_name: &str, e: $crate::FieldError) -> Self {
                $name::Invalid {
                    source_name: source_name.into(),
                    field: e.field,
                    reason: e.reason,
                }
            }

            /// The field the error is about, if any.
            pub fn field(&self) -> Option<&str> {
                match self {
                    $name::Invalid { field, .. } => Some(field),
                    $name::Input(e) => e.field(),
                }
            }
        }
    };
}

input_error!(
    /// An invalid parameter set or parameter file.
    ///
    /// # Example
    /// ```
    /// let mut p = hauv_model::VehicleParams::folaga();
    /// p.m_p = -1.0;
    /// assert_eq!(p.validated("mine").unwrap_err().field(), Some("m_p"));
    /// ```
    ParamError,
    "parameters"
);

input_error!(
    /// A plant state that is not admissible for the vehicle, or an unreadable state file.
    ///
    /// # Example
    /// ```
    /// use hauv_model::{PlantState, StateError, ValidParams, check_state};
    /// let p = ValidParams::folaga();
    /// let mut x = PlantState::at_rest(&p);
    /// x.eps.b = 5.0; // more water than the tank holds
    /// let e = check_state(&p, &x, "state.json").unwrap_err();
    /// assert!(matches!(e, StateError::Invalid { .. }) && e.field() == Some("eps_b"), "{e}");
    /// ```
    StateError,
    "state"
);
