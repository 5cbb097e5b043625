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
/// function calls, one stack frame of the evaluator each. The checker evaluates on threads
/// with [`EVAL_STACK_BYTES`] of stack, where a 960-level chain of `let`s evaluates in both
/// optimised and unoptimised builds (the test suite runs it in both).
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

/// Default budget of a whole run (every claim at every sample, float mode), in the same
/// operations: 2·10¹⁰, about 100 s of jet arithmetic here; the built-in transcription at the
/// report's 10⁴ samples uses under 10⁹. Past it the run stops and the command says so
/// (`hauv verify --max-total-work`).
pub const DEFAULT_MAX_RUN_WORK: u64 = 20_000_000_000;

static MAX_RUN_WORK: AtomicU64 = AtomicU64::new(DEFAULT_MAX_RUN_WORK);
static RUN_WORK: AtomicU64 = AtomicU64::new(0);
static STOP: std::sync::OnceLock<&'static std::sync::atomic::AtomicBool> =
    std::sync::OnceLock::new();

/// Sets the work budget of a whole run ([`DEFAULT_MAX_RUN_WORK`]) for the process.
///
/// # Example
/// ```
/// let before = hauv_verify::limits::max_run_work();
/// hauv_verify::limits::set_max_run_work(5);
/// assert_eq!(hauv_verify::limits::max_run_work(), 5);
/// hauv_verify::limits::set_max_run_work(before);
/// ```
pub fn set_max_run_work(n: u64) {
    MAX_RUN_WORK.store(n.max(1), Ordering::Relaxed);
}

/// The work budget of a whole run.
pub fn max_run_work() -> u64 {
    MAX_RUN_WORK.load(Ordering::Relaxed)
}

/// Work done by the current run so far (reset by [`crate::report::run`]).
pub fn run_work() -> u64 {
    RUN_WORK.load(Ordering::Relaxed)
}

/// Starts counting a new run's work.
pub fn reset_run_work() {
    RUN_WORK.store(0, Ordering::Relaxed);
}

/// Adds one evaluation's work to the run's.
pub fn charge_run(n: u64) {
    RUN_WORK.fetch_add(n, Ordering::Relaxed);
}

/// A flag that, once set (by a signal handler), makes the checker stop at the next sample.
/// Set once per process; later calls are ignored.
pub fn set_stop_flag(flag: &'static std::sync::atomic::AtomicBool) {
    let _ = STOP.set(flag);
}

/// Whether the checker should stop at the next sample: the stop flag is raised, or the run's
/// work exceeds [`max_run_work`].
///
/// # Example
/// ```
/// hauv_verify::limits::reset_run_work();
/// assert!(!hauv_verify::limits::should_stop());
/// ```
pub fn should_stop() -> bool {
    STOP.get().is_some_and(|f| f.load(Ordering::Relaxed)) || run_over_budget()
}

/// Whether the run's work exceeds its budget.
pub fn run_over_budget() -> bool {
    run_work() > max_run_work()
}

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

/// Stack of each thread the checker evaluates on: [`MAX_EVAL_DEPTH`] nested evaluator frames
/// need about 2 MiB in an optimised build and several times that unoptimised (a `cargo build`
/// without `--release`, or a dependent crate's debug build), where rayon's default 2 MiB
/// overflows — an abort, not an error. 64 MiB is reserved address space; only the pages a
/// deep evaluation touches are used.
pub const EVAL_STACK_BYTES: usize = 64 << 20;

thread_local! {
    static ON_EVAL_THREAD: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// Runs `f` on a rayon pool of as many threads as the current one (so `--threads` and
/// `RAYON_NUM_THREADS` still decide), each with an [`EVAL_STACK_BYTES`] stack; directly when
/// already on such a thread. [`crate::report::run`], [`crate::check::check_unit`] and
/// [`crate::exact::check_program`] / [`crate::exact::check_claim`] evaluate through it; call it around your own use of
/// [`crate::eval::Env::eval`] on programs that nest deeply.
///
/// # Example
/// ```
/// use hauv_verify::limits::on_eval_threads;
/// let threads = rayon::current_num_threads();
/// // the same number of threads, and nested calls do not build another pool
/// assert_eq!(on_eval_threads(|| (rayon::current_num_threads(), on_eval_threads(|| 7))), (threads, 7));
/// ```
pub fn on_eval_threads<R: Send>(f: impl FnOnce() -> R + Send) -> R {
    if ON_EVAL_THREAD.with(|c| c.get()) {
        return f();
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(rayon::current_num_threads())
        .stack_size(EVAL_STACK_BYTES)
        .start_handler(|_| ON_EVAL_THREAD.with(|c| c.set(true)))
        .build();
    match pool {
        Ok(pool) => pool.install(f),
        // no threads to be had: evaluate here (the limits' depth then needs this thread's stack)
        Err(_) => f(),
    }
}

/// Runs `f` on one thread with an [`EVAL_STACK_BYTES`] stack (directly when already on one):
/// what [`crate::load_text`] parses and probe-evaluates on, since [`MAX_DEPTH`] levels of the
/// recursive-descent parser overflow a 2 MiB stack in an unoptimised build.
///
/// # Example
/// ```
/// let depth = hauv_verify::limits::with_eval_stack(|| hauv_verify::limits::MAX_DEPTH);
/// assert_eq!(depth, 200);
/// ```
pub fn with_eval_stack<R: Send>(f: impl FnOnce() -> R + Send) -> R {
    if ON_EVAL_THREAD.with(|c| c.get()) {
        return f();
    }
    let mut slot = Some(f);
    let ran = std::thread::scope(|s| {
        let slot = &mut slot;
        std::thread::Builder::new()
            .stack_size(EVAL_STACK_BYTES)
            .spawn_scoped(s, move || {
                ON_EVAL_THREAD.with(|c| c.set(true));
                slot.take().map(|f| f())
            })
            .ok()
            .map(|worker| worker.join())
    });
    match (ran, slot.take()) {
        (Some(Ok(Some(r))), _) => r,
        (Some(Err(panic)), _) => std::panic::resume_unwind(panic),
        // no thread to be had: run here (the limits' depth then needs this thread's stack)
        (_, Some(f)) => f(),
        (_, None) => unreachable!("the worker took `f` and returned its value"),
    }
}
