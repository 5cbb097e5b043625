//! Resource limits of the checker: every size a derivation file controls is bounded, with an
//! error at the bound that names the place (file:line:column).
//!
//! The transcriptions of the paper load and check well inside these bounds (the suite runs them
//! all; their costliest evaluation takes fewer than 10⁴ operations); the bounds exist so that a
//! hostile or mistaken file gets a clear error instead of a stack overflow, an allocation
//! failure or a computation that does not end.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};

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

/// Default budget of a whole run (every claim at every sample, float mode), in the same
/// operations: 2·10¹⁰, about 100 s of jet arithmetic here; the built-in transcription at the
/// report's 10⁴ samples uses under 10⁹. Past it the run stops and the command says so
/// (`hauv verify --max-total-work`).
pub const DEFAULT_MAX_RUN_WORK: u64 = 20_000_000_000;

/// The budgets of one run and what stops it: the evaluation budget each [`crate::eval::Env`]
/// gets, the run's budget with the work charged to it so far, and a stop flag (raised by a
/// signal handler). [`crate::Settings`] carries the two budgets; [`within`] makes a context
/// the one its evaluation threads use, so that two runs in one process (two tests, two Python
/// threads) never share a budget or a count.
///
/// # Example
/// ```
/// use hauv_verify::limits::RunContext;
/// use std::sync::atomic::AtomicBool;
/// static STOP: AtomicBool = AtomicBool::new(false);
/// let ctx = RunContext::new(1_000, 5, Some(&STOP));
/// assert!(!ctx.should_stop());
/// STOP.store(true, std::sync::atomic::Ordering::Relaxed);
/// assert!(ctx.should_stop());
/// ```
#[derive(Debug)]
pub struct RunContext {
    max_work: u64,
    max_run_work: u64,
    stop: Option<&'static AtomicBool>,
    used: AtomicU64,
}

impl RunContext {
    /// A context with these budgets (each at least 1) and stop flag, nothing charged yet.
    pub fn new(max_work: u64, max_run_work: u64, stop: Option<&'static AtomicBool>) -> Self {
        RunContext {
            max_work: max_work.max(1),
            max_run_work: max_run_work.max(1),
            stop,
            used: AtomicU64::new(0),
        }
    }

    /// The context of a run with `settings`' budgets and no stop flag.
    pub fn for_settings(settings: &crate::Settings) -> Self {
        RunContext::new(settings.max_work, settings.max_run_work, None)
    }

    /// The budget of one evaluation.
    pub fn max_work(&self) -> u64 {
        self.max_work
    }

    /// The budget of the whole run.
    pub fn max_run_work(&self) -> u64 {
        self.max_run_work
    }

    /// Work charged to the run so far.
    pub fn used(&self) -> u64 {
        self.used.load(Ordering::Relaxed)
    }

    /// Whether the run's work exceeds its budget.
    pub fn over_budget(&self) -> bool {
        self.used() > self.max_run_work
    }

    /// Whether the checker should stop at the next sample: the stop flag is raised, or the
    /// run is over its budget.
    pub fn should_stop(&self) -> bool {
        self.stop.is_some_and(|f| f.load(Ordering::Relaxed)) || self.over_budget()
    }

    fn charge(&self, n: u64) {
        self.used.fetch_add(n, Ordering::Relaxed);
    }

    /// Whether a run with `settings` can go on in this context (the same budgets): then a
    /// nested check joins the run instead of starting another.
    fn serves(&self, settings: &crate::Settings) -> bool {
        self.max_work == settings.max_work && self.max_run_work == settings.max_run_work
    }
}

thread_local! {
    static CONTEXT: std::cell::RefCell<Option<Arc<RunContext>>> =
        const { std::cell::RefCell::new(None) };
}

fn current() -> Option<Arc<RunContext>> {
    CONTEXT.with(|c| c.borrow().clone())
}

/// `f` of the current thread's run, without taking a reference to it (what each sample asks).
fn with_current<R>(f: impl FnOnce(Option<&RunContext>) -> R) -> R {
    CONTEXT.with(|c| f(c.borrow().as_deref()))
}

/// The evaluation budget of the current thread's run ([`DEFAULT_MAX_WORK`] outside any).
///
/// # Example
/// ```
/// use hauv_verify::limits::{DEFAULT_MAX_WORK, RunContext, max_work, within};
/// assert_eq!(max_work(), DEFAULT_MAX_WORK);
/// let ctx = std::sync::Arc::new(RunContext::new(1_000, 10, None));
/// assert_eq!(within(&ctx, max_work), 1_000);
/// ```
pub fn max_work() -> u64 {
    with_current(|c| c.map_or(DEFAULT_MAX_WORK, |c| c.max_work))
}

/// Adds one evaluation's work to the current run's (nothing outside a run).
pub(crate) fn charge_run(n: u64) {
    with_current(|c| {
        if let Some(c) = c {
            c.charge(n);
        }
    })
}

/// Whether the current run should stop at the next sample ([`RunContext::should_stop`];
/// never outside a run).
pub(crate) fn should_stop() -> bool {
    with_current(|c| c.is_some_and(|c| c.should_stop()))
}

/// Runs `f` with `ctx` as the run of every thread it evaluates on: on a pool of
/// [`EVAL_STACK_BYTES`] threads as [`on_eval_threads`] builds, or directly when the current
/// thread already runs `ctx`. Wrap loading and checking in it to give them a stop flag or
/// budgets other than the [`crate::Settings`] ones; a check inside whose settings have the
/// same budgets joins `ctx` (its work is charged there, its flag stops it).
///
/// # Example
/// ```
/// use hauv_verify::limits::{RunContext, within};
/// use std::sync::Arc;
/// const SRC: &str = "symbol x : vec3 in [-2, 2]\nclaim c \"twice\": x + x = 2 * x\n";
/// let prog = hauv_verify::load_texts(&[("t.hauv", SRC)]).unwrap();
/// let settings = hauv_verify::Settings { samples: 50, max_run_work: 100, ..Default::default() };
/// let ctx = Arc::new(RunContext::for_settings(&settings));
/// let report = within(&ctx, || hauv_verify::run(&prog, &settings, &[]));
/// // 50 samples of 3-vector sums cost more than 100 operations: the run stops early
/// assert!(report.cut_short && ctx.over_budget());
/// ```
pub fn within<R: Send>(ctx: &Arc<RunContext>, f: impl FnOnce() -> R + Send) -> R {
    if current().is_some_and(|c| Arc::ptr_eq(&c, ctx)) {
        return f();
    }
    let for_threads = ctx.clone();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(rayon::current_num_threads())
        .stack_size(EVAL_STACK_BYTES)
        .start_handler(move |_| {
            ON_EVAL_THREAD.with(|c| c.set(true));
            CONTEXT.with(|c| *c.borrow_mut() = Some(for_threads.clone()));
        })
        .build();
    match pool {
        Ok(pool) => pool.install(f),
        // no threads to be had: evaluate here (the limits' depth then needs this thread's
        // stack), in `ctx` until `f` returns
        Err(_) => {
            let before = CONTEXT.with(|c| c.replace(Some(ctx.clone())));
            let r = f();
            CONTEXT.with(|c| *c.borrow_mut() = before);
            r
        }
    }
}

/// Runs `f` in the current run when it has `settings`' budgets, else in a new run of them
/// ([`within`]): how [`crate::report::run`] and [`crate::check::check_unit`] start.
pub(crate) fn within_settings<R: Send>(
    settings: &crate::Settings,
    f: impl FnOnce() -> R + Send,
) -> R {
    match current() {
        Some(c) if c.serves(settings) => f(),
        _ => within(&Arc::new(RunContext::for_settings(settings)), f),
    }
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
/// already on such a thread (in that thread's run). Started here, the evaluations are a run of
/// their own with the default budgets ([`RunContext`]; [`within`] gives others).
/// [`crate::exact::check_program`] and [`crate::exact::check_claim`] evaluate through it
/// ([`crate::report::run`] and [`crate::check::check_unit`] through [`within`], in a run of
/// their settings' budgets); call it around your own use of [`crate::eval::Env::eval`] on
/// programs that nest deeply.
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
    // a run of its own, with the default budgets
    let ctx = RunContext::new(DEFAULT_MAX_WORK, DEFAULT_MAX_RUN_WORK, None);
    within(&Arc::new(ctx), f)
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
    let ctx = current();
    let ran = std::thread::scope(|s| {
        let slot = &mut slot;
        std::thread::Builder::new()
            .stack_size(EVAL_STACK_BYTES)
            .spawn_scoped(s, move || {
                ON_EVAL_THREAD.with(|c| c.set(true));
                CONTEXT.with(|c| *c.borrow_mut() = ctx);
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
