//! The checker's reports, rendered: [`hauv_verify::Report`] is the data (verdicts, counts,
//! JSON); this module writes it for people.
//!
//! - [`table`] and [`summary`]: the text `hauv verify` prints (and the Python package's
//!   `verify()["table"]`);
//! - [`markdown`] and [`errata`]: `--report`, with the rule the verdicts follow, generated
//!   from the constants it states ([`hauv_verify::verdict::RuleText`]);
//! - [`html`]: `--html`, one self-contained page in the layout of the project's other pages
//!   ([`crate::page`]), each claim's forms set in the paper's symbols as MathML ([`mathml`]).
//!
//! # Example
//! ```
//! # let (prog, report) = hauv_verify::doc_fixture::cross_and_jacobi();
//! use hauv_report::verify;
//! assert!(verify::table(&report).contains("S.cross"));
//! assert!(verify::markdown(&report).contains("## Errata"));
//! assert!(verify::html(&report, &prog).contains("<math"));
//! ```

mod html;
mod markdown;
pub mod mathml;
mod text;

pub use html::html;
pub use markdown::{errata, markdown};
pub use text::{summary, table};
