//! The checker's text and Markdown, rendered from reports whose verdicts are known: each
//! errata branch (fails, inconclusive, a corrected form, none recorded), the residual column,
//! and the fence around the table, which must outgrow any run of backticks in a title.

use hauv_report::verify::{errata, markdown, summary, table};
use hauv_verify::{Program, Report, Settings, load_text, run};

fn report(src: &str) -> Report {
    let prog = Program {
        units: vec![load_text("t.hauv", src).unwrap()],
    };
    run(
        &prog,
        &Settings {
            samples: 100,
            ..Default::default()
        },
        &[],
    )
}

/// A claim that fails with a corrected form, one that fails with none, one inconclusive
/// (every sample overflows), one that holds.
const SRC: &str = "
symbol a : scalar in [1, 2]
claim fixed \"a doubled\": a + a = 3 * a
  corrected: a + a = 2 * a
  because \"two, not three\"
claim bare \"a squared\": a * a = a
claim over \"an overflow\": a * 1e300 * 1e300 = a
claim fine \"a sum\": a + a = 2 * a
";

#[test]
fn the_errata_word_each_kind_of_failure() {
    let r = report(SRC);
    let e = errata(&r);
    let section = |id: &str| {
        let start = e
            .find(&format!("### `{id}`"))
            .unwrap_or_else(|| panic!("{id} in {e}"));
        let rest = &e[start + 4..];
        &rest[..rest.find("### ").unwrap_or(rest.len())]
    };
    // a failure with its residual (1/3 of the terms' magnitude: |2a − 3a| / 3a) and its fix
    let fixed = section("fixed");
    assert!(
        fixed.contains("- As printed: **fails** (relative residual "),
        "{fixed}"
    );
    assert!(
        fixed.contains("- Corrected form: **holds**, certified exactly (error bound "),
        "{fixed}"
    );
    assert!(fixed.contains(" — two, not three.\n"), "{fixed}");
    // a failure with nothing recorded
    let bare = section("bare");
    assert!(bare.contains("- As printed: **fails**"), "{bare}");
    assert!(bare.contains("- No corrected form recorded.\n"), "{bare}");
    assert!(!bare.contains("Corrected form:"), "{bare}");
    // inconclusive: the reason, not a residual
    let over = section("over");
    assert!(over.contains("- As printed: **inconclusive** — "), "{over}");
    assert!(!over.contains("**fails**"), "{over}");
    // what holds is not an erratum
    assert!(!e.contains("### `fine`"), "{e}");
}

#[test]
fn the_table_writes_residuals_and_the_summary_counts() {
    let r = report(SRC);
    let t = table(&r);
    let line = |id: &str| t.lines().find(|l| l.starts_with(id)).unwrap().to_string();
    // 3a against 2a: residual 1/5 of |2a| + |3a| → "2.0e-1"; rounding only where it holds
    assert!(line("fixed").contains(" 2.0e-1 "), "{}", line("fixed"));
    // every sample rejected: no residual at all, "-" in the residual column (after the
    // claim, equation and verdict columns of 20, 16 and 34 characters)
    let residual_column = |id: &str| line(id).chars().skip(73).take(9).collect::<String>();
    assert_eq!(residual_column("over").trim(), "-", "{}", line("over"));
    assert_eq!(
        residual_column("fixed").trim(),
        "2.0e-1",
        "{}",
        line("fixed")
    );
    assert!(t.ends_with(&summary(&r)));
    assert!(
        summary(&r).starts_with("4 claims: 1 hold as printed, 0 hold under another reading, 0 hold on the samples but rest on a failing step, 2 fail as printed (1 of those have a corrected form that holds), 1 inconclusive; 100 samples each, seed 1\n"),
        "{}",
        summary(&r)
    );
}

#[test]
fn the_table_is_fenced_beyond_any_backticks_in_a_title() {
    // no backticks: a fence of three, opened once and closed once around the table
    let md = markdown(&report(SRC));
    let t = table(&report(SRC));
    assert!(
        md.contains(&format!("\n\n```\n{t}```\n\n## Errata")),
        "{md}"
    );
    assert!(!md.contains("```\n```"));
    // a title holding a run of three backticks: the fence grows to four
    let md = markdown(&report(
        "symbol a : scalar in [1, 2]\nclaim c \"a ```b``` c\": a = a\n",
    ));
    assert!(md.contains("\n\n````\nclaim"), "{md}");
    assert!(md.contains("````\n\n## Errata"), "{md}");
}

#[test]
fn the_table_cuts_long_titles_and_keeps_short_ones() {
    let r = report(
        "symbol a : scalar in [1, 2]\nclaim short \"a sum\": a + a = 2 * a\nclaim long \"the sum of a with itself\": a + a = 2 * a\n",
    );
    let t = table(&r);
    let line = |id: &str| t.lines().find(|l| l.starts_with(id)).unwrap().to_string();
    // 16 characters at most: 15 and an ellipsis
    assert!(
        line("long").contains(" the sum of a wi… "),
        "{}",
        line("long")
    );
    assert!(line("short").contains(" a sum "), "{}", line("short"));
    assert!(line("short").contains(" holds "), "{}", line("short"));
}

#[test]
fn a_failure_saved_by_a_reading_names_it_and_asks_for_no_correction() {
    let r = report(
        "symbol a : scalar in [1, 2]\nclaim read \"a doubled\": a + a = 3 * a\n  reading \"two a\": a + a = 2 * a\n",
    );
    let e = errata(&r);
    assert!(e.contains("### `read`"), "{e}");
    assert!(e.contains("- Holds under the reading *two a*.\n"), "{e}");
    // a reading that holds is the fix: no "no corrected form" complaint
    assert!(!e.contains("No corrected form recorded"), "{e}");
}
