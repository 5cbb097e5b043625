//! The evaluator's work accounting, operation by operation: every node charges the size of
//! its value, and a product of two non-scalars also charges rows × inner × columns. The
//! budget is process-wide (`--max-work`), so this binary holds one test.

use hauv_verify::eval::Env;
use hauv_verify::limits::{max_work, set_max_work};
use hauv_verify::load_text;
use hauv_verify::sample::{draw_sample, rng_for};
use hauv_verify::value::Value;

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
    let before = max_work();
    for (c, t, work) in cases {
        set_max_work(work);
        let env: Env<'_, Value> = Env::new(&s, &unit.lets);
        assert!(
            env.eval(term(c, t)).is_ok(),
            "term {}: {work} operations fit",
            t + 1
        );
        set_max_work(work - 1);
        let env: Env<'_, Value> = Env::new(&s, &unit.lets);
        let e = env.eval(term(c, t)).unwrap_err().to_string();
        assert!(
            e.contains(&format!("work limit of {} operations", work - 1)),
            "{e}"
        );
    }
    set_max_work(before);
}
