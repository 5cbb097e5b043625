//! The campaign spec's validation at every bound: each edge accepted, just past it refused
//! with the field named.

use hauv_campaign::{CampaignSpec, Range};

fn point(v: f64) -> Range {
    Range {
        min: v,
        max: v,
        why: String::new(),
    }
}

/// Every bound of the spec's validation, at its edge (accepted) and just past it (refused,
/// naming the field).
#[test]
fn spec_bounds_are_inclusive_at_their_edges() {
    use hauv_campaign::spec::MAX_RUNS;
    let ok = |f: &dyn Fn(&mut CampaignSpec)| {
        let mut s = CampaignSpec::default();
        f(&mut s);
        s.validated("spec.json")
            .map(|_| ())
            .map_err(|e| e.field().map(String::from))
    };
    let refused = |field: &str| Err(Some(field.to_string()));
    assert_eq!(ok(&|s| s.runs = 1), Ok(()));
    assert_eq!(ok(&|s| s.runs = MAX_RUNS), Ok(()));
    assert_eq!(ok(&|s| s.runs = MAX_RUNS + 1), refused("runs"));
    assert_eq!(ok(&|s| s.allocation_fraction = 0.0), Ok(()));
    assert_eq!(ok(&|s| s.allocation_fraction = 1.0), Ok(()));
    assert_eq!(
        ok(&|s| s.allocation_fraction = -1e-9),
        refused("allocation_fraction")
    );
    assert_eq!(ok(&|s| s.drift_duration = 86_400.0), Ok(()));
    assert_eq!(
        ok(&|s| s.drift_duration = 86_400.5),
        refused("drift_duration")
    );
    assert_eq!(
        ok(&|s| s.drift_duration = f64::INFINITY),
        refused("drift_duration")
    );
    assert_eq!(ok(&|s| s.drift_duration = -1.0), refused("drift_duration"));
    // a drift of no duration is no drift: the lower bound is exclusive
    assert_eq!(ok(&|s| s.drift_duration = 0.0), refused("drift_duration"));
    assert_eq!(ok(&|s| s.drift_duration = 1e-3), Ok(()));
    // controller rates within [1, 1000] Hz, 1 included (the built-in missions take less than
    // 1000: they log every controller sample within --max-log-rows up to ≈ 57 Hz, and the
    // corner check refuses the others; the plant step is shortened to divide any sample time)
    assert_eq!(ok(&|s| s.controller_rates = vec![1.0, 50.0]), Ok(()));
    for bad in [0.999, 1000.5, f64::INFINITY, f64::NAN] {
        assert_eq!(
            ok(&|s| s.controller_rates = vec![50.0, bad]),
            refused("controller_rates"),
            "{bad}"
        );
    }
    // a range may be a point; a scale must stay above 0, an offset may not
    assert_eq!(ok(&|s| s.mass_scale = point(1.0)), Ok(()));
    assert_eq!(ok(&|s| s.mass_scale.min = 0.0), refused("mass_scale"));
    assert_eq!(
        ok(&|s| s.linear_damping_scale.min = 0.0),
        refused("linear_damping_scale")
    );
    assert_eq!(
        ok(&|s| s.quadratic_damping_scale.max = f64::INFINITY),
        refused("quadratic_damping_scale")
    );
    assert_eq!(
        ok(&|s| s.added_mass_scale.min = -0.1),
        refused("added_mass_scale")
    );
    assert_eq!(ok(&|s| s.cog_offset.min = -0.01), Ok(()));
    assert_eq!(ok(&|s| s.depth_offset = point(0.0)), Ok(()));
    assert_eq!(
        ok(&|s| s.station_offset.min = f64::NEG_INFINITY),
        refused("station_offset")
    );
    assert_eq!(ok(&|s| s.start_offset.max = -3.0), refused("start_offset"));
    assert_eq!(
        ok(&|s| s.current_direction.min = f64::NAN),
        refused("current_direction")
    );
    assert_eq!(ok(&|s| s.k2_scale = Some(point(0.5))), Ok(()));
    assert_eq!(ok(&|s| s.k2_scale = Some(point(0.0))), refused("k2_scale"));
    // the current force: [0, MAX_CURRENT_FORCE] N
    let fmax = hauv_sim::MAX_CURRENT_FORCE;
    assert_eq!(ok(&|s| s.current_force = point(0.0)), Ok(()));
    assert_eq!(ok(&|s| s.current_force.max = fmax), Ok(()));
    assert_eq!(
        ok(&|s| s.current_force.max = fmax * (1.0 + 1e-12)),
        refused("current_force")
    );
    assert_eq!(
        ok(&|s| s.current_force.min = -1e-9),
        refused("current_force")
    );
}

/// A spec file is read for what it says (not the defaults), and an invalid one is refused
/// naming the file and the field.
#[test]
fn a_spec_file_is_read_and_its_errors_name_it() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("spec.json");
    let mut s = CampaignSpec {
        runs: 7,
        allocation_fraction: 0.75,
        ..CampaignSpec::default()
    };
    std::fs::write(&path, serde_json::to_string(&s).unwrap()).unwrap();
    let read = CampaignSpec::from_file(&path).unwrap();
    assert_eq!((read.runs, read.allocation_fraction), (7, 0.75));
    s.allocation_fraction = 1.5;
    std::fs::write(&path, serde_json::to_string(&s).unwrap()).unwrap();
    let e = CampaignSpec::from_file(&path).unwrap_err();
    assert_eq!(e.field(), Some("allocation_fraction"));
    assert!(e.to_string().contains("spec.json"), "{e}");
}
