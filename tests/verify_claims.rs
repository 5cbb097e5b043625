//! Every claim of the paper, checked under `cargo test`: the verdicts the checker computed when
//! they were reviewed by hand (see the closing notes and VERIFICATION.md). A change in the
//! model, the transcriptions or the checker that flips one is caught here.

use hauv_verify::{Settings, builtin, run};

/// (claim, verdict as printed, verdict of the corrected form)
const EXPECTED: &[(&str, &str, Option<&str>)] = &[
    ("S.cross", "fails", Some("holds")),
    ("S.anti", "fails", Some("holds")),
    ("S.skew", "holds", None),
    (
        "eq1",
        "holds-under-reading-quasi-static (Assumption 2: r_g constant)",
        None,
    ),
    ("eq1.dot.body", "holds", None),
    ("eq1.dot", "holds", None),
    ("eq2.momentum", "holds", None),
    ("eq2.vector", "holds", None),
    ("eq2.matrix", "holds", None),
    ("eq2.exact", "fails", Some("holds")),
    ("moment.external", "holds", None),
    ("hg.def", "holds", None),
    ("hg.dot", "holds", None),
    ("hg.inertial", "holds", None),
    ("moment.expanded", "holds", None),
    ("moment.rF", "holds", None),
    ("and.1", "holds", None),
    ("and.2", "holds", None),
    ("and.3", "holds", None),
    ("and.4", "holds", None),
    ("and.5", "holds", None),
    ("moment.conclude", "holds", None),
    ("Io.def", "fails", Some("holds")),
    ("Io.dot", "holds", None),
    ("Io.identity", "holds", None),
    (
        "Io.dot.omega",
        "holds-under-reading-r_a = r_g (garbled subscript)",
        None,
    ),
    ("eq3.matrix", "holds", None),
    ("eq3.exact", "fails", Some("holds")),
    ("rg.dot", "holds", None),
    ("mass.def", "holds", None),
    ("eq4.vector", "holds", None),
    ("eq4", "holds", None),
    ("eq5.merge", "holds", None),
    ("eq5", "fails", Some("holds")),
    ("eq5.quasistatic", "fails", Some("holds")),
    ("eq5.fossen", "holds", None),
    ("eq5.fossen.matrix", "fails", Some("holds")),
    ("mass.sym", "holds", None),
    ("mass.rank", "fails", Some("holds")),
    ("mass.total", "holds", None),
    (
        "skew.Mdot2C",
        "holds-under-reading-only for x = ν",
        Some("holds"),
    ),
    ("skew.Mdot2C.varying", "fails", Some("holds")),
    ("eq8.z1dot", "holds", None),
    ("eq8", "holds", None),
    (
        "alpha.dot",
        "holds-under-reading-(J⁻¹)˙, the dot lost in print",
        None,
    ),
    ("eq9", "holds", None),
    ("eq10", "holds", None),
    ("eq11", "fails", Some("holds")),
    (
        "fuzzy.def",
        "holds-under-reading-x_i = z_2i in the denominator",
        None,
    ),
    ("eq12", "fails", Some("holds")),
    ("eq13", "holds", None),
    (
        "eq14",
        "holds-under-reading-β̃̇_i = −Q(z_2i)z_2i (the dot lost in print)",
        None,
    ),
    ("eq15", "fails", Some("holds")),
    (
        "eq16.combine",
        "holds-on-samples-but-rests-on-eq11,eq15",
        Some("holds"),
    ),
    ("eq16.a", "holds", None),
    ("eq16.a.tight", "holds", None),
    ("eq16.b", "holds", None),
    (
        "eq16",
        "holds-on-samples-but-rests-on-eq11,eq15",
        Some("holds"),
    ),
    ("eq17", "holds", None),
];

/// The claim IDs the verification issue asks for, at least.
const REQUIRED: &[&str] = &[
    "S.cross",
    "eq1",
    "eq1.dot",
    "eq2.vector",
    "eq2.matrix",
    "hg.def",
    "hg.dot",
    "hg.inertial",
    "moment.external",
    "moment.expanded",
    "moment.rF",
    "and.1",
    "and.2",
    "and.3",
    "and.4",
    "and.5",
    "moment.conclude",
    "Io.def",
    "Io.dot",
    "Io.dot.omega",
    "Io.identity",
    "eq3.matrix",
    "eq4",
    "eq5",
    "eq5.fossen",
    "mass.rank",
    "skew.Mdot2C",
    "skew.Mdot2C.varying",
    "eq8",
    "eq9",
    "alpha.dot",
    "eq10",
    "eq11",
    "eq12",
    "eq13",
    "eq14",
    "eq15",
    "eq16",
    "eq17",
    "fuzzy.def",
];

fn report(samples: usize, seed: u64) -> hauv_verify::Report {
    let prog = builtin().expect("the shipped transcriptions parse");
    run(
        &prog,
        &Settings {
            samples,
            seed,
            ..Default::default()
        },
        &[],
    )
}

#[test]
fn every_claim_has_its_reviewed_verdict() {
    let r = report(1000, 1);
    assert_eq!(
        r.claims.len(),
        EXPECTED.len(),
        "claims were added or removed: review and update EXPECTED"
    );
    for (c, (id, verdict, corrected)) in r.claims.iter().zip(EXPECTED) {
        assert_eq!(c.id, *id);
        assert_eq!(c.verdict(), *verdict, "{id}: {}", c.full_note());
        assert_eq!(c.corrected_verdict(), *corrected, "{id}");
        // every failing claim has a counterexample, and a fix: a corrected form or a reading
        if !c.printed.holds {
            assert!(c.printed.counterexample.is_some(), "{id}");
            assert!(
                c.corrected.as_ref().is_some_and(|v| v.holds) || c.holding_reading().is_some(),
                "{id} fails as printed with neither a corrected form nor a reading that holds"
            );
        }
    }
}

#[test]
fn required_claims_exist() {
    let prog = builtin().unwrap();
    for id in REQUIRED {
        assert!(
            prog.claims().any(|(_, c)| c.id == *id),
            "missing claim {id}"
        );
    }
}

#[test]
fn same_seed_same_report_for_any_thread_count() {
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap()
        .install(|| report(150, 7));
    let many = rayon::ThreadPoolBuilder::new()
        .num_threads(3)
        .build()
        .unwrap()
        .install(|| report(150, 7));
    assert_eq!(one.json(), many.json());
    assert_eq!(one.table(), many.table());
    // and another seed really samples other points
    let other = report(150, 8);
    assert_ne!(one.json(), other.json());
}
