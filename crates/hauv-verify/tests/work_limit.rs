//! The evaluator's work accounting, operation by operation: every node charges the size of
//! its value, and a product of two non-scalars also charges rows × inner × columns; and the
//! budgets belong to a run, not to the process: two runs side by side keep their own.

use hauv_verify::eval::Env;
use hauv_verify::limits::{DEFAULT_MAX_WORK, RunContext, max_work, within};
use hauv_verify::load_text;
use hauv_verify::sample::{draw_sample, rng_for};
use hauv_verify::value::Value;
use std::sync::Arc;

#[test]
fn work_is_charged_per_entry_and_per_product_and_the_budget_is_inclusive() {
    const SRC: &str = "symbol x : vec3 in [-2, 2]
symbol A : mat3 in [-1, 1]
symbol B : mat3 in [-1, 1]
claim s \"a scalar\": x' * x = x' * x
claim m \"matrices\": A * B = A + B = 2 * A = A * 2
";
    let unit = load_text("w.hauv", SRC).unwrap();
    let s = draw_sample(&mut rng_for(1, "w"), &unit.symbols);
    let term = |c: usize, t: usize| &unit.claims[c].printed.relation.terms[t];
    // (claim, term, work by hand)
    let cases = [
        // x: 3, x': 3, x: 3, the product 1·3·1 = 3, its value 1
        (0, 0, 13),
        // A: 9, B: 9, the product 3·3·3 = 27, its value 9
        (1, 0, 54),
        // A: 9, B: 9, the sum 9 (no product charge)
        (1, 1, 27),
        // 2: 1, A: 9, scalar × matrix charges only its value, 9
        (1, 2, 19),
        (1, 3, 19),
    ];
    for (c, t, work) in cases {
        // the run's budget, as `--max-work` sets it
        let ctx = Arc::new(RunContext::new(work, u64::MAX, None));
        assert_eq!((ctx.max_work(), ctx.max_run_work()), (work, u64::MAX));
        let env_ok = within(&ctx, || {
            let env: Env<'_, Value> = Env::new(&s, &unit.lets);
            env.eval(term(c, t)).is_ok()
        });
        assert!(
            env_ok,
            "term {}: {work} operations fit (the run's budget)",
            t + 1
        );
        let env: Env<'_, Value> = Env::new(&s, &unit.lets).with_max_work(work);
        assert!(
            env.eval(term(c, t)).is_ok(),
            "term {}: {work} operations fit",
            t + 1
        );
        let env: Env<'_, Value> = Env::new(&s, &unit.lets).with_max_work(work - 1);
        let e = env.eval(term(c, t)).unwrap_err().to_string();
        assert!(
            e.contains(&format!("work limit of {} operations", work - 1)),
            "{e}"
        );
    }
    // outside a run, the default
    assert_eq!(max_work(), DEFAULT_MAX_WORK);
}

/// One claim of 3-vector sums: a few operations a sample.
fn twice() -> hauv_verify::Program {
    const SRC: &str = "symbol x : vec3 in [-2, 2]
claim c \"twice\": x + x = 2 * x
";
    hauv_verify::load_texts(&[("t.hauv", SRC)]).unwrap()
}

/// Two runs at once, one with a total budget too small for it: it is cut short, the other
/// is not (with one process-wide count, the first run's work would stop the second).
#[test]
fn two_runs_side_by_side_keep_their_own_budgets() {
    let prog = twice();
    let small = hauv_verify::Settings {
        samples: 400,
        max_run_work: 1000,
        ..Default::default()
    };
    let full = hauv_verify::Settings {
        samples: 400,
        ..Default::default()
    };
    let (a, b) = std::thread::scope(|sc| {
        let a = sc.spawn(|| hauv_verify::run(&prog, &small, &[]));
        let b = sc.spawn(|| hauv_verify::run(&prog, &full, &[]));
        (a.join().unwrap(), b.join().unwrap())
    });
    assert!(a.cut_short, "400 samples of ≈ 20 operations exceed 1000");
    assert!(!b.cut_short);
    assert_eq!(b.claims[0].printed.float.evaluated, 400);
    // the same settings again: a fresh count (the first run's work is not carried over)
    assert!(!hauv_verify::run(&prog, &full, &[]).cut_short);
    // a stop flag raised before the run stops it at its first sample
    static STOP: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(true);
    let ctx = Arc::new(RunContext::new(
        full.max_work,
        full.max_run_work,
        Some(&STOP),
    ));
    assert_eq!(
        ctx.max_run_work(),
        hauv_verify::limits::DEFAULT_MAX_RUN_WORK
    );
    // budgets of 0 are raised to 1 (nothing can be done in no operations)
    let zero = RunContext::new(0, 0, None);
    assert_eq!((zero.max_work(), zero.max_run_work()), (1, 1));
    let r = within(&ctx, || hauv_verify::run(&prog, &full, &[]));
    assert!(r.cut_short && r.claims[0].printed.float.evaluated == 0);
    assert_eq!(ctx.used(), 0);
}

/// The run's budget is inclusive: a run that uses exactly its budget is complete, one
/// operation less cuts it short. The work is measured by a first run (the same seed draws
/// the same samples, so the same work).
#[test]
fn the_run_budget_is_inclusive() {
    const SRC: &str = "symbol x : vec3 in [-2, 2]
symbol A : mat3 in [-1, 1]
claim c \"a product\": A * x = A * x
";
    let prog = hauv_verify::load_texts(&[("t.hauv", SRC)]).unwrap();
    let settings = hauv_verify::Settings {
        samples: 60,
        ..Default::default()
    };
    let ctx = Arc::new(RunContext::for_settings(&settings));
    let r = within(&ctx, || hauv_verify::run(&prog, &settings, &[]));
    assert!(!r.cut_short);
    let used = ctx.used();
    assert!(used > 0);
    for (budget, cut) in [(used, false), (used - 1, true)] {
        let s = hauv_verify::Settings {
            max_run_work: budget,
            ..settings
        };
        assert_eq!(
            hauv_verify::run(&prog, &s, &[]).cut_short,
            cut,
            "{budget} of {used}"
        );
    }
}

/// A check whose settings have other budgets than the run it is called in starts a run of
/// its own (a tiny outer budget does not stop it); with the same budgets it joins (its work
/// is charged to the outer run).
#[test]
fn a_nested_run_joins_only_a_run_of_its_own_budgets() {
    let prog = twice();
    let settings = hauv_verify::Settings {
        samples: 100,
        ..Default::default()
    };
    let tiny = Arc::new(RunContext::new(settings.max_work, 10, None));
    let r = within(&tiny, || hauv_verify::run(&prog, &settings, &[]));
    assert!(!r.cut_short, "its own run, with its own budget");
    assert_eq!(tiny.used(), 0, "nothing charged to the outer run");
    let same = Arc::new(RunContext::for_settings(&settings));
    let r = within(&same, || hauv_verify::run(&prog, &settings, &[]));
    assert!(
        !r.cut_short && same.used() > 0,
        "joined: its work is the outer run's"
    );
}
