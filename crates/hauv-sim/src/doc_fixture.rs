//! The short flight the doctests of the log, the metrics and hauv-report's writers read, in
//! one place (issue 28: each of them flew the whole 10-minute mission, and repeated its
//! setup). Not part of the crate's API.

use crate::{Mission, Run, simulate};
use hauv_model::ValidParams;

/// The paper's water-sampling mission scaled down to 76 s: a 9.6 m transit along the same
/// heading to 3 m depth, 5 s of sampling, back up to 0.5 m — the same controller,
/// current and model error, so every phase and column of the full mission is there.
pub fn short_mission() -> Mission {
    let mut m = Mission::sampling();
    let heading = m.start[5];
    // 8 m north and 16/3 m east: 9.6 m along the full mission's heading, atan2(200, 300)
    let station = [8.0, 5.333333333333333, 3.0, heading];
    m.name = "water sampling, short (doctests)".into();
    m.phases[0].to = station;
    m.phases[1].to = station;
    m.phases[1].hold = 5.0;
    m.phases[2].to = [station[0], station[1], 0.5, heading];
    m.phases[2].hold = 2.0;
    m.sim.tail = 2.0;
    m
}

/// [`short_mission`] flown with the Fòlaga's parameters: the mission, the parameters and the
/// run.
pub fn short_run() -> (Mission, ValidParams, Run) {
    let (m, p) = (short_mission(), ValidParams::folaga());
    let run = simulate(&m, &p, &mut |_| {});
    (m, p, run)
}
