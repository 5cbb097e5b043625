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

/// The verdict rule's numbers as the reports state them, generated from the constants that
/// apply the rule, so that the text cannot drift from it: [`crate::FAIL`] (`1e-8`),
/// [`crate::TOL`] in machine epsilons (`1024 ε`), [`crate::MAX_REJECTED`] as a percentage
/// (`10 %`), [`crate::MIN_VALID`] (`50`) and the range of exact mode's primes,
/// [`crate::exact::field::PRIME_RANGE`] (`[2⁶⁰, 2⁶¹)`).
///
/// # Example
/// ```
/// let r = hauv_verify::verdict::RuleText::new();
/// assert_eq!((r.fail.as_str(), r.tol.as_str(), r.max_rejected.as_str()), ("1e-8", "1024 ε", "10 %"));
/// assert_eq!((r.min_valid.as_str(), r.primes.as_str()), ("50", "[2⁶⁰, 2⁶¹)"));
/// ```
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RuleText {
    /// The failure threshold of a sample's residual.
    pub fail: String,
    /// The pass threshold, in machine epsilons.
    pub tol: String,
    /// The largest rejected fraction a verdict other than `fails` tolerates.
    pub max_rejected: String,
    /// The fewest valid samples for `holds`.
    pub min_valid: String,
    /// The half-open range exact mode draws its primes from, as powers of two.
    pub primes: String,
}

impl RuleText {
    /// The texts of the current constants.
    pub fn new() -> Self {
        use crate::check::{FAIL, MAX_REJECTED, MIN_VALID, TOL};
        let (lo, hi) = crate::exact::field::PRIME_RANGE;
        RuleText {
            fail: format!("{FAIL:e}"),
            tol: format!("{} ε", TOL / f64::EPSILON),
            max_rejected: format!("{} %", MAX_REJECTED * 100.0),
            min_valid: MIN_VALID.to_string(),
            primes: format!("[{}, {})", power_of_two(lo), power_of_two(hi)),
        }
    }
}

impl Default for RuleText {
    fn default() -> Self {
        RuleText::new()
    }
}

/// `n` as `2ᵏ` when it is a power of two, else its digits.
fn power_of_two(n: u64) -> String {
    if !n.is_power_of_two() {
        return n.to_string();
    }
    const SUP: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    let k: String = n
        .trailing_zeros()
        .to_string()
        .chars()
        .map(|d| SUP[d.to_digit(10).expect("a decimal digit") as usize])
        .collect();
    format!("2{k}")
}

#[cfg(test)]
mod rule_tests {
    use super::power_of_two;

    #[test]
    fn powers_of_two_are_written_with_superscripts_and_others_in_digits() {
        assert_eq!(power_of_two(1), "2⁰");
        assert_eq!(power_of_two(1 << 10), "2¹⁰");
        assert_eq!(power_of_two(1 << 63), "2⁶³");
        assert_eq!(power_of_two(12), "12");
        assert_eq!(power_of_two(0), "0");
    }
}
