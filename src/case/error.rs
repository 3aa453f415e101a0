use std::fmt;

/// One key whose value lies outside its allowed range.
#[derive(Clone, Debug, PartialEq)]
pub struct Invalid {
    /// Dotted path of the key, e.g. `particles.grains[0].diameter`.
    pub key: String,
    /// The offending value as written.
    pub value: String,
    /// The allowed range, with its unit.
    pub allowed: String,
}

/// Why a case was refused.
#[derive(Clone, Debug, PartialEq)]
pub enum CaseError {
    /// The file could not be read.
    Io { path: String, message: String },
    /// Not valid TOML, an unknown or missing key, or a value of the wrong type.
    Parse { origin: String, message: String },
    /// Well-formed, but values out of range.
    Invalid(Vec<Invalid>),
}

impl fmt::Display for Invalid {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "`{}` = {}: allowed {}", self.key, self.value, self.allowed)
    }
}

impl fmt::Display for CaseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CaseError::Io { path, message } => write!(f, "cannot read case file {path}: {message}"),
            CaseError::Parse { origin, message } => write!(f, "invalid case {origin}: {message}"),
            CaseError::Invalid(list) => {
                write!(f, "invalid case: {} value(s) out of range", list.len())?;
                for item in list {
                    write!(f, "\n  {item}")?;
                }
                Ok(())
            }
        }
    }
}

impl std::error::Error for CaseError {}
