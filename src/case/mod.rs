//! The case file: a declarative description of one scene (TOML). Parsing refuses unknown keys;
//! [`validate`] then checks every value against its allowed range before any work is done.

mod error;
mod schema;
mod validate;

pub use error::{CaseError, Invalid};
pub use schema::*;

use std::path::Path;

/// The case `saltus run` uses when given none: the same file as `cases/settling_grain.toml`.
pub const DEFAULT_CASE: &str = include_str!("../../cases/settling_grain.toml");
/// Name under which [`DEFAULT_CASE`] is reported.
pub const DEFAULT_CASE_ORIGIN: &str = "cases/settling_grain.toml (embedded)";

impl Case {
    /// Parses and validates a case from TOML text; `origin` names it in error messages.
    pub fn from_toml_str(text: &str, origin: &str) -> Result<Case, CaseError> {
        let case: Case = toml::from_str(text)
            .map_err(|e| CaseError::Parse { origin: origin.to_string(), message: e.to_string() })?;
        case.validate()?;
        Ok(case)
    }

    /// Reads, parses and validates a case file.
    pub fn load(path: &Path) -> Result<Case, CaseError> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| CaseError::Io { path: path.display().to_string(), message: e.to_string() })?;
        Case::from_toml_str(&text, &path.display().to_string())
    }

    /// The embedded default case.
    pub fn default_case() -> Case {
        Case::from_toml_str(DEFAULT_CASE, DEFAULT_CASE_ORIGIN).expect("the embedded default case is valid")
    }

    /// Checks every value against its allowed range, reporting all offending keys at once.
    pub fn validate(&self) -> Result<(), CaseError> {
        let problems = validate::problems(self);
        if problems.is_empty() { Ok(()) } else { Err(CaseError::Invalid(problems)) }
    }
}
