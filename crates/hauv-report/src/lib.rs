//! # hauv-report — writers for runs
//!
//! `run.json` (settings, parameters, versions, seed, metrics), `timeseries.csv`, the paper's
//! Figs. 3–8 as SVG and one self-contained `report.html`. Every run is written into a staging
//! directory and renamed into place ([`OutputDir`]); single files through a unique temporary
//! file and a rename ([`write_file_atomic`]). HTML is built with maud, which escapes, in one
//! layout for the three pages ([`page`]): a mission's, a campaign's and the checker's
//! ([`verify`], which also writes the checker's text and Markdown).
#![warn(missing_docs)]

mod atomic_file;
pub mod campaign;
pub mod figures;
mod output_dir;
pub mod page;
pub mod verify;
mod writers;

pub use atomic_file::{
    FileId, MAX_SYMLINK_HOPS, check_distinct, check_not_inside, write_file_atomic,
};
pub use output_dir::{OutputDir, StagedFiles, cleanup_on_exit};
pub use writers::{
    Envelope, ModeComparison, ReportError, envelope, first_null, fmt_f64, timeseries_csv, write_run,
};
