//! Every claim of the paper, checked under `cargo test`: the verdicts the checker computed when
//! they were reviewed by hand (see the closing notes and VERIFICATION.md). A change in the
//! model, the transcriptions or the checker that flips one is caught here.

use hauv_verify::{Settings, builtin, run};

/// (claim, verdict as printed, verdict of the corrected form)
const EXPECTED: &[(&str, &str, Option<&str>, &str)] = &[
    ("S.cross", "fails", Some("holds"), "independent"),
    ("S.anti", "fails", Some("holds"), "independent"),
    ("S.skew", "holds", None, "generic"),
    (
        "eq1",
        "holds-under-reading-quasi-static (Assumption 2: r_g constant)",
        None,
        "independent",
    ),
    ("eq1.dot.body", "holds", None, "consistency"),
    ("eq1.dot", "holds", None, "consistency"),
    ("eq2.momentum", "holds", None, "consistency"),
    ("eq2.vector", "holds", None, "independent"),
    ("eq2.matrix", "holds", None, "independent"),
    ("eq2.exact", "fails", Some("holds"), "independent"),
    ("moment.external", "holds", None, "generic"),
    ("hg.def", "holds", None, "by-construction"),
    ("hg.dot", "holds", None, "consistency"),
    ("hg.inertial", "holds", None, "consistency"),
    ("moment.expanded", "holds", None, "independent"),
    ("moment.rF", "holds", None, "independent"),
    ("and.1", "holds", None, "generic"),
    ("and.2", "holds", None, "generic"),
    ("and.3", "holds", None, "generic"),
    ("and.4", "holds", None, "generic"),
    ("and.5", "holds", None, "generic"),
    ("moment.conclude", "holds", None, "independent"),
    ("Io.def", "fails", Some("holds"), "independent"),
    ("Io.dot", "holds", None, "consistency"),
    ("Io.identity", "holds", None, "generic"),
    (
        "Io.dot.omega",
        "holds-under-reading-r_a = r_g (garbled subscript)",
        None,
        "consistency",
    ),
    ("eq3.matrix", "holds", None, "consistency"),
    ("eq3.exact", "fails", Some("holds"), "independent"),
    ("rg.dot", "holds", None, "consistency"),
    ("mass.def", "holds", None, "consistency"),
    ("eq4.vector", "holds", None, "independent"),
    ("eq4", "holds", None, "independent"),
    ("eq5.merge", "holds", None, "consistency"),
    ("eq5", "fails", Some("holds"), "independent"),
    ("eq5.quasistatic", "fails", Some("holds"), "independent"),
    ("eq5.fossen", "holds", None, "independent"),
    ("eq5.fossen.matrix", "fails", Some("holds"), "independent"),
    ("mass.sym", "holds", None, "consistency"),
    (
        "mass.rank",
        "fails (refuted by certificate)",
        Some("holds"),
        "independent",
    ),
    ("mass.rank.null", "holds", None, "independent"),
    ("mass.total", "holds", None, "independent"),
    (
        "skew.Mdot2C",
        "holds-under-reading-only for x = ν",
        Some("holds"),
        "independent",
    ),
    ("skew.Mdot2C.varying", "fails", Some("holds"), "independent"),
    ("eq8.z1dot", "holds", None, "consistency"),
    ("eq8", "holds", None, "consistency"),
    (
        "alpha.dot",
        "holds-under-reading-(J⁻¹)˙, the dot lost in print",
        None,
        "consistency",
    ),
    ("eq9", "holds", None, "consistency"),
    ("eq10", "holds", None, "generic"),
    ("eq11", "fails", Some("holds"), "by-construction"),
    (
        "fuzzy.def",
        "holds-under-reading-x_i = z_2i in the denominator",
        None,
        "consistency",
    ),
    ("eq12", "fails", Some("holds"), "by-construction"),
    ("eq13", "holds", None, "consistency"),
    (
        "eq14",
        "holds-under-reading-β̃̇_i = −Q(z_2i)z_2i (the dot lost in print)",
        None,
        "consistency",
    ),
    ("eq15", "fails", Some("holds"), "by-construction"),
    (
        "eq16.combine",
        "holds-on-samples-but-rests-on-eq11,eq15",
        Some("holds"),
        "by-construction",
    ),
    ("eq16.a", "holds", None, "generic"),
    ("eq16.a.tight", "holds", None, "generic"),
    ("eq16.b", "holds", None, "generic"),
    (
        "eq16",
        "holds-on-samples-but-rests-on-eq11,eq15",
        Some("holds"),
        "by-construction",
    ),
    ("eq17", "holds", None, "generic"),
    ("cl.fuzzy", "holds", None, "independent"),
    ("cl.eq9", "holds", None, "independent"),
    ("cl.eq11", "fails", Some("holds"), "independent"),
    ("cl.eq12", "fails", Some("holds"), "independent"),
    (
        "cl.eq12.nocomp",
        "holds-under-reading-ε constant",
        Some("holds"),
        "independent",
    ),
    ("cl.eq12.fast", "fails", Some("holds"), "independent"),
    ("cl.eq15", "fails", Some("holds"), "independent"),
    (
        "cl.eq16",
        "holds-on-samples-but-rests-on-cl.eq12,cl.eq15",
        Some("holds"),
        "independent",
    ),
    ("cl.eq16.fast", "holds", Some("holds"), "independent"),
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
    for (c, (id, verdict, corrected, evidence)) in r.claims.iter().zip(EXPECTED) {
        assert_eq!(c.id, *id);
        assert_eq!(c.verdict().to_string(), *verdict, "{id}: {}", c.full_note());
        assert_eq!(c.corrected_verdict(), *corrected, "{id}");
        assert_eq!(c.evidence_name(), *evidence, "{id}");
        // an inconclusive verdict always says why
        if c.printed.float.outcome == hauv_verify::Outcome::Inconclusive {
            assert!(c.printed.float.reason.is_some(), "{id}");
        }
        // every failing claim has a counterexample, and a fix: a corrected form or a reading
        if c.printed.float.outcome == hauv_verify::Outcome::Fails {
            assert!(c.printed.float.counterexample.is_some(), "{id}");
            assert!(
                c.corrected.as_ref().is_some_and(|v| v.holds()) || c.holding_reading().is_some(),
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
    assert_eq!(
        hauv_report::verify::table(&one),
        hauv_report::verify::table(&many)
    );
    // and another seed really samples other points
    let other = report(150, 8);
    assert_ne!(one.json(), other.json());
}

#[test]
fn section_iv_needs_the_compensation_exactly_when_eps_moves() {
    // the real closed loop (hauv-control's law, hauv-model's plant): with the skew C but no
    // −½Ṁz₂ Eq. 12 fails while ε moves (at real and at 25× rates) and holds when ε is still;
    // the corrected law holds in both
    let prog = builtin().unwrap();
    let r = run(
        &prog,
        &Settings {
            samples: 400,
            seed: 5,
            ..Default::default()
        },
        &["cl".to_string()],
    );
    let get = |id: &str| r.claims.iter().find(|c| c.id == id).unwrap();
    let nocomp = get("cl.eq12.nocomp");
    assert_eq!(nocomp.printed.float.outcome, hauv_verify::Outcome::Fails);
    assert!(
        nocomp.readings[0].holds(),
        "ε constant: {:?}",
        nocomp.readings[0]
    );
    assert!(nocomp.corrected.as_ref().unwrap().holds());
    let fast = get("cl.eq12.fast");
    assert_eq!(fast.printed.float.outcome, hauv_verify::Outcome::Fails);
    assert!(
        fast.printed.float.residual > nocomp.printed.float.residual,
        "the gap grows with ε̇"
    );
    assert!(fast.corrected.as_ref().unwrap().holds());
    // the paper's law on the printed model fails even with ε still (its C is not skew)
    let paper = get("cl.eq12");
    assert_eq!(paper.printed.float.outcome, hauv_verify::Outcome::Fails);
    assert!(!paper.readings[0].holds());
    for c in &r.claims {
        assert_eq!(c.evidence_name(), "independent", "{}", c.id);
        assert_eq!(c.printed.float.rejected, 0, "{}", c.id);
    }
}

#[test]
fn float_and_exact_verdicts_agree_over_the_whole_transcription() {
    // every `certified` form holds on the float samples, and every form the float samples
    // refute is `refuted-exactly` wherever it qualifies for exact mode
    let r = report(1000, 1);
    for c in &r.claims {
        assert!(
            c.disagreements().is_empty(),
            "{}: {:?}",
            c.id,
            c.disagreements()
        );
        for hauv_verify::FormResult {
            form,
            float: f,
            exact: x,
        } in c.forms()
        {
            if x.verdict == hauv_verify::exact::ExactVerdict::Certified {
                assert_eq!(f.outcome, hauv_verify::Outcome::Holds, "{} {}", c.id, form);
                // the bound the summary promises: at most 2^-100 per form
                assert!(x.log2_error.is_none_or(|l| l <= -100.0), "{}", c.id);
            }
        }
    }
    // every equality of Sections II–III (derivations/) has an exact verdict: rational identities
    // are certified or refuted, none is left not-rational, not-applicable or undecided
    for c in r
        .claims
        .iter()
        .filter(|c| c.location.starts_with("derivations/"))
    {
        for hauv_verify::FormResult { form, exact: x, .. } in c.forms() {
            if x.verdict == hauv_verify::exact::ExactVerdict::NotApplicable {
                assert!(
                    x.reason
                        .as_deref()
                        .is_some_and(|s| s.contains("inequality")),
                    "{} {}: {:?}",
                    c.id,
                    form,
                    x.reason
                );
            } else {
                assert!(
                    matches!(
                        x.verdict,
                        hauv_verify::exact::ExactVerdict::Certified
                            | hauv_verify::exact::ExactVerdict::RefutedExactly
                    ),
                    "{} {}: {} ({:?})",
                    c.id,
                    form,
                    x.verdict.name(),
                    x.reason
                );
            }
        }
    }
    let certified = r
        .claims
        .iter()
        .filter(|c| c.printed.exact.verdict == hauv_verify::exact::ExactVerdict::Certified)
        .count();
    // the reviewed count (VERIFICATION.md): a change that loses certificates is noticed
    assert_eq!(certified, 29, "{}", hauv_report::verify::summary(&r));
}

#[test]
fn every_witness_the_transcription_names_refutes_its_claim() {
    // a `refuted_by` that the logic does not accept would leave a claim's verdict to the
    // float samples while the file says it is refuted: every one must be accepted
    let prog = builtin().unwrap();
    let r = run(
        &prog,
        &Settings {
            samples: 200,
            ..Default::default()
        },
        &["mass".to_string()],
    );
    let named: Vec<_> = r
        .claims
        .iter()
        .filter(|c| c.certificate.is_some())
        .collect();
    assert!(!named.is_empty());
    for c in named {
        let (w, res) = c.certificate.as_ref().unwrap();
        assert!(res.is_ok(), "{} refuted_by {w}: {res:?}", c.id);
        assert!(
            c.fails() && c.verdict() == hauv_verify::Verdict::RefutedByCertificate,
            "{}",
            c.id
        );
    }
    // mass.rank ties on every float sample (λ_min = 0 within rounding): the certificate, not
    // a sample, decides it
    let m = r.claims.iter().find(|c| c.id == "mass.rank").unwrap();
    assert_eq!(m.printed.float.outcome, hauv_verify::Outcome::Inconclusive);
    assert!(m.refuted_by_certificate());
}
