//! # hauv-report — writers for runs
//!
//! `run.json` (settings, parameters, versions, seed, metrics), `timeseries.csv`, the paper's
//! Figs. 3–8 as SVG and one self-contained `report.html`. Every file is written atomically
//! (temporary file, then rename).
#![warn(missing_docs)]

pub mod figures;
mod writers;

pub use writers::{ReportError, timeseries_csv, write_atomic, write_run};
