//! Parameter files: the built-in set, JSON round trip, and one test per validation rule that
//! its error names the field.

use hauv_model::{FIELD_NAMES, InputError, ParamError, Provenance, VehicleParams};

fn invalid_field(p: VehicleParams) -> String {
    match p.validated("test.json") {
        Err(ParamError::Invalid {
            field, source_name, ..
        }) => {
            assert_eq!(source_name, "test.json");
            field
        }
        other => panic!("expected a validation error, got {other:?}"),
    }
}

fn with(f: impl FnOnce(&mut VehicleParams)) -> VehicleParams {
    let mut p = VehicleParams::folaga();
    f(&mut p);
    p
}

#[test]
fn builtin_set_validates_and_every_field_has_provenance() {
    let p = VehicleParams::folaga();
    assert!(p.clone().validated("built-in").is_ok());
    for name in FIELD_NAMES {
        assert!(
            p.provenance.contains_key(name),
            "no provenance for `{name}`"
        );
    }
    // the published values are marked published
    for name in ["eps_b_rate_max", "eps_p_rate_max", "diameter"] {
        assert!(
            matches!(p.provenance[name], Provenance::Published { .. }),
            "{name}"
        );
    }
}

#[test]
fn json_round_trip_is_exact() {
    let p = VehicleParams::folaga();
    let text = serde_json::to_string_pretty(&p).unwrap();
    assert!(text.contains("\"Lambda\"") && text.contains("\"M_A\"") && text.contains("\"m_s\""));
    let q = VehicleParams::from_json_str(&text, "rt.json").unwrap();
    assert_eq!(p, q.into_inner());
}

#[test]
fn non_finite_numbers_are_rejected_with_the_field() {
    assert_eq!(invalid_field(with(|p| p.rho = f64::NAN)), "rho");
    assert_eq!(
        invalid_field(with(|p| p.lambda[2] = f64::INFINITY)),
        "Lambda[2]"
    );
    assert_eq!(invalid_field(with(|p| p.m_a[4][4] = f64::NAN)), "M_A[28]");
    assert_eq!(
        invalid_field(with(|p| p.r_b[0] = f64::NEG_INFINITY)),
        "r_b[0]"
    );
}

#[test]
fn non_positive_masses_lengths_capacities_are_rejected() {
    assert_eq!(invalid_field(with(|p| p.m_s = 0.0)), "m_s");
    assert_eq!(invalid_field(with(|p| p.m_p = -1.0)), "m_p");
    assert_eq!(invalid_field(with(|p| p.length = 0.0)), "length");
    assert_eq!(invalid_field(with(|p| p.diameter = -0.1)), "diameter");
    assert_eq!(invalid_field(with(|p| p.volume = 0.0)), "volume");
    assert_eq!(invalid_field(with(|p| p.eps_b_max = 0.0)), "eps_b_max");
    assert_eq!(
        invalid_field(with(|p| p.eps_p_travel = 0.0)),
        "eps_p_travel"
    );
    assert_eq!(
        invalid_field(with(|p| p.eps_b_rate_max = 0.0)),
        "eps_b_rate_max"
    );
    assert_eq!(invalid_field(with(|p| p.tau_servo_p = 0.0)), "tau_servo_p");
    assert_eq!(invalid_field(with(|p| p.d_l[3] = 0.0)), "D_l[3]");
    assert_eq!(invalid_field(with(|p| p.d_q[1] = -1.0)), "D_q[1]");
    assert_eq!(invalid_field(with(|p| p.tau_max[0] = -1.0)), "tau_max[0]");
}

#[test]
fn impossible_tank_or_battery_travel_is_rejected() {
    assert_eq!(invalid_field(with(|p| p.m_p = p.m_s)), "m_p");
    assert_eq!(
        invalid_field(with(|p| p.eps_p_travel = 2.0)),
        "eps_p_travel"
    );
    assert_eq!(invalid_field(with(|p| p.eps_p_mid[2] = 0.5)), "eps_p_mid");
    assert_eq!(invalid_field(with(|p| p.r_b[0] = 1.5)), "r_b");
    assert_eq!(invalid_field(with(|p| p.r_b[1] = 0.1)), "r_b");
    assert_eq!(invalid_field(with(|p| p.eps_b_max = 40.0)), "eps_b_max");
}

#[test]
fn parameters_without_a_positive_definite_mass_matrix_are_rejected() {
    // hull inertia too small for its own first moment: I_s + S(Λ)²/m_h has a negative eigenvalue
    assert_eq!(invalid_field(with(|p| p.i_s[0][0] = 1e-4)), "I_s");
    assert_eq!(invalid_field(with(|p| p.i_s[1][1] = -1.0)), "I_s");
    assert_eq!(invalid_field(with(|p| p.i_s[0][1] = 0.5)), "I_s"); // not symmetric
    assert_eq!(invalid_field(with(|p| p.m_a[1][1] = -5.0)), "M_A");
    assert_eq!(invalid_field(with(|p| p.m_a[0][1] = 1.0)), "M_A"); // not symmetric
    let msg = with(|p| p.i_s[0][0] = 1e-4)
        .validated("x.json")
        .unwrap_err()
        .to_string();
    assert!(
        msg.contains("x.json") && msg.contains("I_s") && msg.contains("positive definite"),
        "{msg}"
    );
}

#[test]
fn unknown_provenance_key_is_rejected() {
    let p = with(|p| {
        p.provenance.insert(
            "m_hull".into(),
            Provenance::Estimated {
                formula: "?".into(),
            },
        );
    });
    assert_eq!(invalid_field(p), "provenance.m_hull");
}

fn parse_err(text: &str) -> (String, usize, usize, String) {
    match VehicleParams::from_json_str(text, "bad.json") {
        Err(ParamError::Input(InputError::Parse {
            field,
            line,
            column,
            message,
            source_name,
        })) => {
            assert_eq!(source_name, "bad.json");
            (field, line, column, message)
        }
        other => panic!("expected a parse error, got {other:?}"),
    }
}

#[test]
fn malformed_files_name_the_field_and_position() {
    let good = serde_json::to_string_pretty(&VehicleParams::folaga()).unwrap();
    // unknown field
    let t = good.replacen("\"rho\"", "\"rhoo\"", 1);
    let (field, line, _, msg) = parse_err(&t);
    assert!(msg.contains("unknown field `rhoo`"), "{msg}");
    assert_eq!(line, 2, "{field}");
    // wrong length
    let t = good.replacen("\"r_b\": [\n    0.6,", "\"r_b\": [", 1);
    let (field, _, _, msg) = parse_err(&t);
    assert_eq!(field, "r_b", "{msg}");
    assert!(msg.contains("expected an array of length 3"), "{msg}");
    // wrong type
    let t = good.replacen("\"m_s\": 30.5", "\"m_s\": \"heavy\"", 1);
    let (field, line, column, msg) = parse_err(&t);
    assert_eq!(field, "m_s");
    assert!(
        line > 1 && column > 1 && msg.contains("expected f64"),
        "{line}:{column} {msg}"
    );
    // missing field
    let (field, _, _, msg) = parse_err("{\"rho\": 1025.0}");
    assert!(msg.contains("missing field"), "{field}: {msg}");
    // trailing garbage and syntax errors still give a position
    let (_, line, column, _) = parse_err("{\"rho\": 1025.0,,}");
    assert_eq!((line, column), (1, 16));
}

#[test]
fn missing_file_is_an_io_error_with_the_path() {
    let err = VehicleParams::from_file(std::path::Path::new("/nonexistent/p.json")).unwrap_err();
    assert!(matches!(err, ParamError::Input(InputError::Io { .. })));
    assert!(err.to_string().contains("/nonexistent/p.json"));
}

#[test]
fn every_geometric_bound_sits_where_the_hull_ends() {
    // boundaries exactly: |x| ≤ L/2 is inside, the bounding cylinder's volume is allowed, and
    // one end leaving the hull is enough to reject (each found by cargo-mutants)
    let p0 = VehicleParams::folaga();
    let half = p0.length / 2.0;
    let t = 0.25; // a travel exact in binary, so mid ± travel lands exactly on ±L/2
    assert_eq!(
        invalid_field(with(|p| {
            p.eps_p_travel = t;
            p.eps_p_mid[0] = half - t / 2.0;
        })),
        "eps_p_travel"
    );
    assert_eq!(
        invalid_field(with(|p| {
            p.eps_p_travel = t;
            p.eps_p_mid[0] = -half + t / 2.0;
        })),
        "eps_p_travel"
    );
    for mid in [half - t, -half + t] {
        let p = with(|p| {
            p.eps_p_travel = t;
            p.eps_p_mid[0] = mid;
        });
        let (lo, hi) = p.eps_p_x_range();
        assert!(
            lo == -half || hi == half,
            "the test must hit the bound exactly"
        );
        p.validated("t")
            .expect("a battery reaching exactly L/2 is inside");
    }
    with(|p| p.r_b[0] = half)
        .validated("t")
        .expect("a tank exactly at L/2 is inside");
    with(|p| p.r_b[0] = -half)
        .validated("t")
        .expect("a tank exactly at −L/2 is inside");
    // the displacement may reach, not exceed, the bounding cylinder π(D/2)²L
    let cyl = |p: &VehicleParams| {
        std::f64::consts::PI * (p.diameter / 2.0) * (p.diameter / 2.0) * p.length
    };
    let tight = with(|p| p.diameter = 2.0 * (p.volume / (std::f64::consts::PI * p.length)).sqrt());
    let at = with(|p| {
        p.diameter = tight.diameter;
        p.volume = cyl(&tight);
    });
    at.validated("t")
        .expect("a displacement equal to the cylinder's is allowed");
    let over = with(|p| p.diameter = tight.diameter * 0.999);
    assert!(over.volume > cyl(&over));
    assert_eq!(invalid_field(over), "volume");
}

#[test]
fn inertia_entries_are_checked_and_symmetry_allows_rounding_only() {
    assert_eq!(invalid_field(with(|p| p.i_s[1][2] = f64::NAN)), "I_s[5]");
    assert_eq!(
        invalid_field(with(|p| p.i_s[0][0] = f64::INFINITY)),
        "I_s[0]"
    );
    // a hand-typed symmetric matrix may differ by rounding: 1e-12 of its largest entry
    let scale = VehicleParams::folaga()
        .i_s
        .iter()
        .flatten()
        .fold(0.0f64, |m, x| m.max(x.abs()));
    assert!(scale > 1.0, "the test needs a scale that differs from 1");
    with(|p| p.i_s[0][2] += 0.5e-12 * scale)
        .validated("t")
        .expect("asymmetry within rounding of the largest entry is accepted");
    assert_eq!(invalid_field(with(|p| p.i_s[0][2] += 2e-12 * scale)), "I_s");
    // exactly at the tolerance is still accepted (the entry is 0, so the asymmetry is exact)
    assert_eq!(VehicleParams::folaga().i_s[0][2], 0.0);
    with(|p| p.i_s[0][2] = 1e-12 * scale)
        .validated("t")
        .expect("asymmetry equal to the tolerance is accepted");
}

#[test]
fn the_centroidal_inertia_uses_the_hull_mass_without_the_battery() {
    // I_s + S(Λ)²/(m_s − m_p) must be positive definite. Choose I_xx between the thresholds
    // that m_s − m_p and m_s + m_p (or m_s alone) would give: only the hull's own mass rejects it
    let p0 = VehicleParams::folaga();
    let l = p0.lambda[1].powi(2) + p0.lambda[2].powi(2); // −S(Λ)²[0][0]
    assert!(l > 0.0, "the test needs a first moment off the x axis");
    let (lo, hi) = (l / (p0.m_s + p0.m_p), l / (p0.m_s - p0.m_p));
    let between = 0.5 * (l / p0.m_s + hi);
    assert!(lo < between && between < hi);
    assert_eq!(invalid_field(with(|p| p.i_s[0][0] = between)), "I_s");
    with(|p| p.i_s[0][0] = 1.01 * hi)
        .validated("t")
        .expect("just above the hull's own threshold is accepted");
}

#[test]
fn added_mass_symmetry_allows_rounding_up_to_the_tolerance() {
    let p0 = VehicleParams::folaga();
    let scale = p0.m_a.iter().flatten().fold(0.0f64, |m, x| m.max(x.abs()));
    assert!(scale > 1.0 && p0.m_a[0][1] == 0.0 && p0.m_a[1][0] == 0.0);
    with(|p| p.m_a[0][1] = 1e-12 * scale)
        .validated("t")
        .expect("asymmetry equal to the tolerance is accepted");
    assert_eq!(invalid_field(with(|p| p.m_a[0][1] = 3e-12 * scale)), "M_A");
}

#[test]
fn added_mass_may_be_semidefinite_within_rounding_only() {
    // a zero entry (the spheroid's roll added mass) computed as a tiny negative number is
    // accepted up to 1e-12 of the largest entry, and rejected beyond
    let p0 = VehicleParams::folaga();
    let scale = p0.m_a.iter().flatten().fold(0.0f64, |m, x| m.max(x.abs()));
    assert!(
        scale > 1.0 && p0.m_a[3][3] == 0.0,
        "roll added mass is zero in the built-in set"
    );
    with(|p| p.m_a[3][3] = -0.5e-12 * scale)
        .validated("t")
        .expect("a rounding-sized negative eigenvalue is accepted");
    assert_eq!(invalid_field(with(|p| p.m_a[3][3] = -3e-12 * scale)), "M_A");
    // at exactly the bound (roll is decoupled in M_A, so that entry is an eigenvalue, found
    // exactly): accepted, the bound being inclusive
    assert!((0..6).all(|k| k == 3 || (p0.m_a[3][k] == 0.0 && p0.m_a[k][3] == 0.0)));
    with(|p| p.m_a[3][3] = -1e-12 * scale)
        .validated("t")
        .expect("an eigenvalue of exactly -1e-12 of the scale is accepted");
}

/// The built-in jets are where their documentation (and the provenance) puts them, for any
/// hull length: the stern jet on the axis at x = −L/2, the tunnel jets at x = ±0.7 m. The
/// stern jet's x produces no moment (it thrusts along its own axis), so neither the dynamics
/// nor the allocation tests could see it misplaced; the reports' jet geometry can.
#[test]
fn the_folaga_jets_sit_where_documented_for_any_hull_length() {
    for length in [2.0, 2.4, 3.0] {
        let [stern, fore, aft] = hauv_model::folaga_jets(length);
        assert_eq!(stern.position, [-length / 2.0, 0.0, 0.0], "L = {length}");
        assert_eq!(stern.direction, [1.0, 0.0, 0.0]);
        assert_eq!(
            (fore.position, aft.position),
            ([0.7, 0.0, 0.0], [-0.7, 0.0, 0.0])
        );
        assert_eq!(
            (fore.direction, aft.direction),
            ([0.0, 1.0, 0.0], [0.0, 1.0, 0.0])
        );
    }
    let p = VehicleParams::folaga();
    assert_eq!(p.jets, hauv_model::folaga_jets(p.length));
}

#[test]
fn each_jet_is_checked_at_its_boundaries() {
    let p0 = VehicleParams::folaga();
    let (half, radius) = (p0.length / 2.0, p0.diameter / 2.0);
    // non-finite fields and a slew rate that is not positive name the jet and the field
    assert_eq!(
        invalid_field(with(|p| p.jets[1].position[2] = f64::NAN)),
        "jets[1].position[2]"
    );
    assert_eq!(
        invalid_field(with(|p| p.jets[0].direction[0] = f64::INFINITY)),
        "jets[0].direction[0]"
    );
    assert_eq!(
        invalid_field(with(|p| p.jets[2].thrust_min = f64::NAN)),
        "jets[2].thrust_min"
    );
    assert_eq!(
        invalid_field(with(|p| p.jets[2].thrust_max = f64::NAN)),
        "jets[2].thrust_max"
    );
    assert_eq!(
        invalid_field(with(|p| p.jets[0].slew_rate = 0.0)),
        "jets[0].slew_rate"
    );
    // the direction is a unit vector to 1e-9
    let d = p0.jets[0].direction;
    let stretch = |k: f64| with(move |p| p.jets[0].direction = d.map(|x| x * k));
    stretch(1.0 + 0.5e-9)
        .validated("t")
        .expect("unit to rounding");
    assert_eq!(invalid_field(stretch(1.0 + 2e-9)), "jets[0].direction");
    assert_eq!(invalid_field(stretch(1.0 - 2e-9)), "jets[0].direction");
    // thrust range: min ≤ 0 ≤ max, min < max; one-way pumps (min = 0 or max = 0) are allowed
    let range = |lo: f64, hi: f64| {
        with(move |p| {
            p.jets[1].thrust_min = lo;
            p.jets[1].thrust_max = hi;
        })
    };
    range(0.0, 4.0)
        .validated("t")
        .expect("a pump that pushes one way");
    range(-4.0, 0.0)
        .validated("t")
        .expect("a pump that pulls one way");
    for (lo, hi) in [(0.0, 0.0), (0.5, 4.0), (-4.0, -0.5), (3.0, -3.0)] {
        assert_eq!(
            invalid_field(range(lo, hi)),
            "jets[1].thrust_min",
            "[{lo}, {hi}]"
        );
    }
    // position: |x| ≤ L/2 and radius ≤ D/2, both inclusive; either alone is enough to reject
    let at = |r: [f64; 3]| with(move |p| p.jets[2].position = r);
    at([half, 0.0, 0.0])
        .validated("t")
        .expect("a nozzle exactly at the stern");
    at([-half, 0.0, 0.0])
        .validated("t")
        .expect("a nozzle exactly at the bow");
    at([0.0, radius, 0.0])
        .validated("t")
        .expect("a nozzle exactly on the hull radius");
    assert_eq!(
        invalid_field(at([half * 1.001, 0.0, 0.0])),
        "jets[2].position"
    );
    assert_eq!(
        invalid_field(at([0.0, 0.0, radius * 1.001])),
        "jets[2].position"
    );
}

/// The built-in inertia is documented as that of a solid prolate spheroid of the neutral
/// mass about the COB, with the moving masses at neutral (I_s is what remains when their
/// parallel-axis terms are taken out): the model's own I_o(ε) at neutral must give back
/// 2/5 m b² in roll and 1/5 m (a² + b²) in pitch and yaw, a = L/2, b = D/2. The mass is the
/// neutral one too, and its COG 0.02 m straight below the COB.
#[test]
fn the_built_in_inertia_at_neutral_is_the_solid_spheroids() {
    use hauv_model::{Epsilon, mass_distribution};
    let p = VehicleParams::folaga();
    let eps = Epsilon::new(nalgebra::Vector3::from(p.eps_p_mid), p.eps_b_neutral());
    let md = mass_distribution(&p, &eps);
    let (a, b) = (p.length / 2.0, p.diameter / 2.0);
    let m = p.m_s + p.eps_b_neutral();
    assert!((md.m - m).abs() < 1e-13 && (md.m - p.rho * p.volume).abs() < 1e-13);
    let (ix, iy) = (0.4 * m * b * b, 0.2 * m * (a * a + b * b));
    let expected = nalgebra::Matrix3::from_diagonal(&nalgebra::Vector3::new(ix, iy, iy));
    // sums of a few terms ≲ 6 kg m² (the parallel-axis terms taken out and put back)
    assert!(
        (md.i_o - expected).amax() < 1e-14 * 8.0,
        "I_o at neutral {}, spheroid {}",
        md.i_o,
        expected
    );
    assert!((md.r_g - nalgebra::Vector3::new(0.0, 0.0, 0.02)).amax() < 1e-15);
}

/// The built-in added mass and damping are the formulas their provenance states, written out
/// here from that text (a second transcription): Lamb's k-factors on the displaced mass ρ∇,
/// the linear damping's time constants and damping ratios, the quadratic drag coefficients
/// (cross-flow 1.2, axial 0.4, strip theory ∫|x|³dx = a⁴/2 over the hull).
#[test]
fn the_built_in_hydrodynamics_are_their_documented_formulas() {
    let p = VehicleParams::folaga();
    let (l, d) = (p.length, p.diameter);
    let (a, b) = (l / 2.0, d / 2.0);
    let m = p.rho * p.volume;
    let (ix, iy) = (0.4 * m * b * b, 0.2 * m * (a * a + b * b));
    let (k1, k2, kp) = hauv_model::lamb_k_factors(a, b);
    let ma = [m * k1, m * k2, m * k2, 0.0, kp * iy, kp * iy];
    for (i, &ma_i) in ma.iter().enumerate() {
        for j in 0..6 {
            let expected = if i == j { ma_i } else { 0.0 };
            // products of a few factors: rounding of each
            assert!(
                (p.m_a[i][j] - expected).abs() <= 1e-14 * expected.abs().max(1.0),
                "M_A[{i}][{j}] = {}, documented {expected}",
                p.m_a[i][j]
            );
        }
    }
    let w_bg = m * p.g * 0.02;
    let d_l = [
        (m + ma[0]) / 20.0,
        (m + ma[1]) / 5.0,
        (m + ma[2]) / 5.0,
        2.0 * 0.3 * (w_bg * ix).sqrt(),
        2.0 * 0.5 * (w_bg * (iy + ma[4])).sqrt(),
        (iy + ma[5]) / 5.0,
    ];
    let half_rho = 0.5 * p.rho;
    let d_q = [
        half_rho * 0.4 * std::f64::consts::PI * b * b,
        half_rho * 1.2 * d * l,
        half_rho * 1.2 * d * l,
        0.05,
        half_rho * 1.2 * d * a.powi(4) / 2.0,
        half_rho * 1.2 * d * a.powi(4) / 2.0,
    ];
    for i in 0..6 {
        assert!(
            (p.d_l[i] - d_l[i]).abs() <= 1e-14 * d_l[i],
            "D_l[{i}] = {}, documented {}",
            p.d_l[i],
            d_l[i]
        );
        assert!(
            (p.d_q[i] - d_q[i]).abs() <= 1e-14 * d_q[i],
            "D_q[{i}] = {}, documented {}",
            p.d_q[i],
            d_q[i]
        );
    }
}

/// The physical bounds on the hull and the jets: accepted at the bound, refused just beyond
/// it (1e-12 relative), naming the field. The hull is scaled whole (volume with it) so that
/// only the bound under test can fail.
#[test]
fn hull_size_and_jet_thrust_are_bounded() {
    use hauv_model::{MAX_HULL_LENGTH, MAX_JET_THRUST};
    let ok = |p: VehicleParams| assert!(p.validated("test.json").is_ok());
    let (up, down) = (1.0 + 1e-12, 1.0 - 1e-12);
    // a diameter equal to the length is accepted, a wider hull is not
    let p0 = VehicleParams::folaga();
    assert_eq!(
        invalid_field(with(|p| p.diameter = p0.length * up)),
        "diameter"
    );
    assert_eq!(
        invalid_field(with(|p| p.length = MAX_HULL_LENGTH * up)),
        "length"
    );
    assert_eq!(
        invalid_field(with(|p| p.diameter = 1e300)),
        "diameter",
        "the hostile case"
    );
    // at the bounds: a 200 m hull (the same diameter) and a diameter equal to the length
    ok(with(|p| p.length = MAX_HULL_LENGTH));
    ok(with(|p| p.diameter = p.length));
    ok(with(|p| p.diameter = p.length * down));
    for (j, which) in [(0usize, "thrust_max"), (1, "thrust_min")] {
        let at = with(|p| {
            if which == "thrust_max" {
                p.jets[j].thrust_max = MAX_JET_THRUST
            } else {
                p.jets[j].thrust_min = -MAX_JET_THRUST
            }
        });
        ok(at);
        let beyond = with(|p| {
            if which == "thrust_max" {
                p.jets[j].thrust_max = MAX_JET_THRUST * up
            } else {
                p.jets[j].thrust_min = -MAX_JET_THRUST * up
            }
        });
        assert_eq!(invalid_field(beyond), format!("jets[{j}].{which}"));
    }
}

/// Every parameter (all indices, valid or not) reads back from its printed name exactly when
/// it is valid; a few malformed names are refused.
#[test]
fn parameter_names_read_back() {
    use hauv_model::Parameter;
    let mut all = vec![Parameter::MS, Parameter::MP, Parameter::Volume];
    for i in 0..7 {
        all.extend([
            Parameter::Lambda(i),
            Parameter::RB(i),
            Parameter::DL(i),
            Parameter::DQ(i),
        ]);
        for j in 0..7 {
            all.extend([Parameter::IS(i, j), Parameter::MA(i, j)]);
        }
    }
    let mut valid = 0;
    for p in all {
        let back = p.to_string().parse::<Parameter>();
        if p.is_valid() {
            valid += 1;
            assert_eq!(back, Ok(p), "{p}");
        } else {
            assert!(back.is_err(), "{p} is out of range: {back:?}");
        }
    }
    // 3 scalars, Λ and r_b 3 each, D_l and D_q 6 each, I_s 9, M_A 36
    assert_eq!(valid, 3 + 3 + 3 + 6 + 6 + 9 + 36);
    for bad in [
        "",
        "m_s[0]",
        "Lambda",
        "Lambda[]",
        "Lambda[x]",
        "M_A[1]",
        "M_A[1][2][3]",
        "D_l[0",
        "d_l[0]",
        "I_s[0]2]",
    ] {
        assert!(bad.parse::<Parameter>().is_err(), "`{bad}` was accepted");
    }
}
