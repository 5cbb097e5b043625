//! report.html of a run: the page `write_run` writes names the mission and its status, and
//! its summary table holds each phase's metrics to the decimals its header promises (the
//! metrics computed here from the run, independently of the page).

mod common;

use hauv_sim::{Mission, metrics};

#[test]
fn the_run_page_holds_the_missions_metrics() {
    let m = Mission::sampling();
    let (run, p, page) = common::run_page(&m);
    assert!(
        page.starts_with("<!DOCTYPE html>"),
        "{}",
        &page[..40.min(page.len())]
    );
    assert!(page.contains(&format!("<h1>{}</h1>", m.name)));
    let mt = metrics(&run, &p);
    assert!(page.contains(&format!("; {:.0} s simulated.", mt.simulated)));
    assert!(page.contains("Status: completed"));
    assert!(!mt.phases.is_empty());
    for ph in &mt.phases {
        let row = format!(
            "<td>{}</td><td>{:.0}–{:.0}</td><td>{:.3}</td><td>{:.3}</td><td>{:.3}</td><td>{:.3}</td><td>{:.4}</td>",
            ph.name,
            ph.start,
            ph.end,
            ph.rms_position_error,
            ph.max_position_error,
            ph.final_position_error,
            ph.max_z1,
            ph.max_z2
        );
        assert!(page.contains(&row), "phase {}: no row {row}", ph.name);
    }
}
