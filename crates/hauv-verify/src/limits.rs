//! Resource limits of the checker: every size a derivation file controls is bounded, with an
//! error at the bound that names the place (file:line:column).
//!
//! The transcriptions of the paper load and check well inside these bounds (the suite runs them
//! all; their costliest evaluation takes fewer than 10⁴ operations); the bounds exist so that a
//! hostile or mistaken file gets a clear error instead of a stack overflow, an allocation
//! failure or a computation that does not end.

use std::sync::atomic::{AtomicU64, Ordering};

/// Deepest expression accepted: nested parentheses, unary signs and operator chains (`a + b +
/// c` is two levels) each count. Parsing and evaluation recurse once per level.
pub const MAX_DEPTH: usize = 200;
/// Deepest evaluation: expression levels summed through nested `let` definitions and
/// function calls, one stack frame of the evaluator each. A 960-level chain of `let`s
/// evaluates on rayon's worker threads (2 MiB stacks) in the test suite.
pub const MAX_EVAL_DEPTH: usize = 1000;
/// Largest matrix dimension (rows or columns): `I(n)`, `zeros(r, c)`, blocks, shapes.
pub const MAX_DIM: usize = 64;
/// Most terms of one `sum(i = a..b, …)`.
pub const MAX_SUM_TERMS: usize = 10_000;
/// Largest file read (16 MiB).
pub const MAX_FILE_BYTES: u64 = hauv_model::MAX_INPUT_BYTES;
/// Default budget of one evaluation (the claims of one group at one sample), in elementary
/// operations (a scalar jet operation each): 10⁷, about 0.05 s of jet arithmetic here, a
/// thousand times the costliest evaluation of the transcription (fewer than 10⁴).
pub const DEFAULT_MAX_WORK: u64 = 10_000_000;

static MAX_WORK: AtomicU64 = AtomicU64::new(DEFAULT_MAX_WORK);

/// The current work budget per evaluation (see [`set_max_work`]).
///
/// # Example
/// ```
/// assert!(hauv_verify::limits::max_work() > 0);
/// ```
pub fn max_work() -> u64 {
    MAX_WORK.load(Ordering::Relaxed)
}

/// Sets the work budget per evaluation for the whole process (`hauv verify --max-work`).
///
/// # Example
/// ```
/// let before = hauv_verify::limits::max_work();
/// hauv_verify::limits::set_max_work(1_000);
/// assert_eq!(hauv_verify::limits::max_work(), 1_000);
/// hauv_verify::limits::set_max_work(before);
/// ```
pub fn set_max_work(n: u64) {
    MAX_WORK.store(n.max(1), Ordering::Relaxed);
}
