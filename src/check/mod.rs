//! The check stage: AST → checked IR, collecting every semantic diagnostic of a file.

mod cond;
mod error;
mod lower;
mod network;
mod problem;
mod types;

pub use error::CheckError;
pub use lower::lower;
pub use problem::lower_problem;

use crate::ir::Domain;

/// The outcome of checking one domain: the IR when there is no error, and every diagnostic.
#[derive(Debug)]
pub struct Checked {
    /// The domain, if no diagnostic is an error.
    pub domain: Option<Domain>,
    /// Errors and warnings, in source order.
    pub diagnostics: Vec<CheckError>,
}
