//! `extends = "BASE.toml"`: a case written as its differences from another. The base (a path
//! relative to the working directory, or else to the case file's folder) is read, itself
//! resolved, and the case's own tables merged over it key by key (a table into a table, any
//! other value replacing the base's); the merged case is then parsed and checked as one file.

use super::error::{CaseError, Invalid};
use std::path::{Path, PathBuf};
use toml::{Table, Value};

/// How many bases a chain may pass through: far more than a family of cases needs, and a cycle
/// stops at it.
const MAX_DEPTH: usize = 8;

/// The case text with its base merged in, or `None` when it names no base (or is not TOML,
/// which the parser then reports).
pub(super) fn resolve(text: &str, origin: &str) -> Result<Option<String>, CaseError> {
    let Ok(table) = text.parse::<Table>() else { return Ok(None) };
    if !table.contains_key("extends") {
        return Ok(None);
    }
    let merged = merged(table, origin, 0)?;
    toml::to_string(&merged).map(Some).map_err(|e| CaseError::Parse { origin: origin.into(), message: e.to_string() })
}

/// `table` merged over its base chain; `origin` is where it was read from.
fn merged(mut table: Table, origin: &str, depth: usize) -> Result<Table, CaseError> {
    let Some(base) = table.remove("extends") else { return Ok(table) };
    let refuse = |value: String, allowed: &str| {
        CaseError::Invalid(vec![Invalid { key: "extends".into(), value, allowed: allowed.into() }])
    };
    let Value::String(name) = base else {
        return Err(refuse(base.to_string(), "the path of a case file (a string)"));
    };
    if depth >= MAX_DEPTH {
        return Err(refuse(name, &format!("a chain of at most {MAX_DEPTH} bases (is it a cycle?)")));
    }
    let path = beside(&name, origin);
    let text = std::fs::read_to_string(&path)
        .map_err(|e| refuse(name.clone(), &format!("a readable case file ({}: {e})", path.display())))?;
    let base: Table =
        text.parse().map_err(|e| CaseError::Parse { origin: path.display().to_string(), message: format!("{e}") })?;
    let mut out = merged(base, &path.display().to_string(), depth + 1)?;
    overlay(&mut out, table);
    Ok(out)
}

/// `name` as given if it exists, else beside the file `origin`.
fn beside(name: &str, origin: &str) -> PathBuf {
    let given = Path::new(name);
    match Path::new(origin).parent().map(|d| d.join(name)) {
        Some(b) if !given.exists() && b.exists() => b,
        _ => given.to_path_buf(),
    }
}

/// Merges `top` into `base`: tables into tables, every other value replacing the base's.
fn overlay(base: &mut Table, top: Table) {
    for (key, value) in top {
        match (base.get_mut(&key), value) {
            (Some(Value::Table(b)), Value::Table(t)) => overlay(b, t),
            (_, value) => {
                base.insert(key, value);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tables_merge_key_by_key_and_other_values_replace() {
        let mut base: Table =
            "name = \"a\"\n[fluid]\nkind = \"log_law\"\nfriction_velocity = 0.02\n[time]\nend = 1.0\n".parse().unwrap();
        let top: Table = "name = \"b\"\n[fluid]\nfriction_velocity = 0.03\n".parse().unwrap();
        overlay(&mut base, top);
        assert_eq!(base["name"].as_str(), Some("b"));
        assert_eq!(base["fluid"]["friction_velocity"].as_float(), Some(0.03));
        assert_eq!(base["fluid"]["kind"].as_str(), Some("log_law"));
        assert_eq!(base["time"]["end"].as_float(), Some(1.0));
    }
}
