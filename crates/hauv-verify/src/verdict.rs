//! What a verdict is about and what it says: the [`Form`] of a claim that was checked, one
//! form's float and exact results together ([`FormResult`]), and the claim's [`Verdict`].
//!
//! A claim has one printed form, any number of alternative *readings* of the printed text
//! (a garbled symbol read another way), and at most one *corrected* form. The claim's
//! verdict is about the printed form: it `holds`, `fails`, or is `inconclusive` on the float
//! samples; a failure that some reading repairs is `holds-under-reading-…`; a pass whose
//! printed argument uses a failing step is not established; a certified witness refutes it
//! whatever the samples say ([`crate::witness`]).

use crate::check::FloatResult;
use crate::exact::ExactResult;
use std::fmt;

/// Which form of a claim: as printed, a reading of the printed text, or the corrected form.
///
/// # Example
/// ```
/// use hauv_verify::Form;
/// let r = Form::Reading("ε as the battery's offset".into());
/// assert_eq!(
///     (Form::Printed.to_string(), r.to_string(), Form::Corrected.to_string()),
///     ("printed".into(), "ε as the battery's offset".into(), "corrected".into())
/// );
/// ```
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub enum Form {
    /// The equation as the paper prints it (with the transcription's chosen reading).
    Printed,
    /// An alternative reading of the printed text, by its name.
    Reading(String),
    /// The corrected form, where the printed one fails.
    Corrected,
}

impl Form {
    /// The key that names this form in the sample generators' seeds: empty for the printed
    /// form, the reading's name, `corrected`. Fixed: a change moves every sample.
    ///
    /// # Example
    /// ```
    /// use hauv_verify::Form;
    /// assert_eq!(Form::Printed.seed_key(), "");
    /// assert_eq!(Form::Reading("r".into()).seed_key(), "r");
    /// ```
    pub fn seed_key(&self) -> &str {
        match self {
            Form::Printed => "",
            Form::Reading(name) => name,
            Form::Corrected => "corrected",
        }
    }
}

/// `printed`, the reading's name, or `corrected`.
impl fmt::Display for Form {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Form::Printed => "printed",
            Form::Reading(name) => name,
            Form::Corrected => "corrected",
        })
    }
}

/// One form of a claim checked both ways: on float samples with exact time derivatives
/// ([`crate::check`]) and in prime fields ([`crate::exact`]).
#[derive(Debug, Clone, PartialEq)]
pub struct FormResult {
    /// Which form.
    pub form: Form,
    /// The float check's verdict and its data.
    pub float: FloatResult,
    /// Exact mode's verdict and its bound.
    pub exact: ExactResult,
}

impl FormResult {
    /// Did it hold on the float samples?
    pub fn holds(&self) -> bool {
        self.float.holds()
    }
}

/// The verdict of a claim: what its printed form's checks establish.
///
/// # Example
/// ```
/// use hauv_verify::Verdict;
/// assert_eq!(Verdict::HoldsUnderReading("r".into()).to_string(), "holds-under-reading-r");
/// assert_eq!(
///     Verdict::RestsOnFailing(vec!["eq2".into(), "eq3".into()]).to_string(),
///     "holds-on-samples-but-rests-on-eq2,eq3"
/// );
/// assert!(Verdict::RefutedByCertificate.fails() && !Verdict::Inconclusive.fails());
/// ```
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Verdict {
    /// Every valid float sample passed, enough of them, no tie; no failing step used.
    Holds,
    /// A sample fails beyond [`crate::FAIL`] and no reading holds.
    Fails,
    /// No failure, but the samples cannot support a verdict (the form's reason says why).
    Inconclusive,
    /// The printed form fails, the named reading holds.
    HoldsUnderReading(String),
    /// No sample violates it, but its printed argument uses these claims, which fail as
    /// printed: it is not established.
    RestsOnFailing(Vec<String>),
    /// A certified witness refutes the printed form ([`crate::witness`]).
    RefutedByCertificate,
}

impl Verdict {
    /// Does the printed form fail (every reading too, or refuted by a certificate)?
    pub fn fails(&self) -> bool {
        matches!(self, Verdict::Fails | Verdict::RefutedByCertificate)
    }
}

/// The verdict as the table, JSON and HTML print it: `holds`, `fails`, `inconclusive`,
/// `holds-under-reading-<name>`, `holds-on-samples-but-rests-on-<ids>`, `fails (refuted by
/// certificate)`.
impl fmt::Display for Verdict {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Verdict::Holds => f.write_str("holds"),
            Verdict::Fails => f.write_str("fails"),
            Verdict::Inconclusive => f.write_str("inconclusive"),
            Verdict::HoldsUnderReading(r) => write!(f, "holds-under-reading-{r}"),
            Verdict::RestsOnFailing(ids) => {
                write!(f, "holds-on-samples-but-rests-on-{}", ids.join(","))
            }
            Verdict::RefutedByCertificate => f.write_str("fails (refuted by certificate)"),
        }
    }
}
