//! What more than one of hauv-report's test files needs.

use hauv_model::ValidParams;
use hauv_sim::{Mission, Run, simulate};

/// `mission` flown with the Fòlaga's parameters, and the report.html `write_run` writes for it.
pub fn run_page(mission: &Mission) -> (Run, ValidParams, String) {
    let p = ValidParams::folaga();
    let run = simulate(mission, &p, &mut |_| {});
    let dir = tempfile::tempdir().unwrap();
    let mut out = hauv_report::OutputDir::claim(&dir.path().join("run"), false).unwrap();
    hauv_report::write_run(&mut out, &run, mission, &p, 1, &[]).unwrap();
    out.commit().unwrap();
    let page = std::fs::read_to_string(dir.path().join("run/report.html")).unwrap();
    (run, p, page)
}
