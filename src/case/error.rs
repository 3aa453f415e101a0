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

/// The parser's message for an unknown key or choice (`unknown field `x`, expected one of `a`,
/// `b``), with the nearest valid one suggested when it is a likely misspelling.
pub fn with_suggestion(message: &str) -> String {
    let mut out = message.trim_end().to_string();
    let Some(line) = message.lines().find(|l| l.starts_with("unknown field `") || l.starts_with("unknown variant `"))
    else {
        return out;
    };
    let mut ticks = line.split('`').skip(1).step_by(2);
    let Some(given) = ticks.next() else { return out };
    let nearest = ticks.map(|c| (edit_distance(given, c), c)).min();
    if let Some((_, c)) = nearest.filter(|(d, c)| *d > 0 && *d <= 2.max(c.len() / 3)) {
        out.push_str(&format!("\ndid you mean `{c}`?"));
    }
    out
}

/// Optimal string alignment distance (Levenshtein with adjacent transpositions) between `a`
/// and `b`, in characters.
pub fn edit_distance(a: &str, b: &str) -> usize {
    let (a, b): (Vec<char>, Vec<char>) = (a.chars().collect(), b.chars().collect());
    let mut d = vec![vec![0usize; b.len() + 1]; a.len() + 1];
    for (i, row) in d.iter_mut().enumerate() {
        row[0] = i;
    }
    for j in 0..=b.len() {
        d[0][j] = j;
    }
    for i in 1..=a.len() {
        for j in 1..=b.len() {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            d[i][j] = (d[i - 1][j] + 1).min(d[i][j - 1] + 1).min(d[i - 1][j - 1] + cost);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                d[i][j] = d[i][j].min(d[i - 2][j - 2] + 1);
            }
        }
    }
    d[a.len()][b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn edit_distance_counts_insertions_deletions_substitutions_and_swaps() {
        assert_eq!(edit_distance("step", "step"), 0);
        assert_eq!(edit_distance("stepp", "step"), 1);
        assert_eq!(edit_distance("bouyancy_gravity", "buoyancy_gravity"), 1);
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        assert_eq!(edit_distance("", "abc"), 3);
    }

    #[test]
    fn a_misspelt_key_or_choice_gets_the_nearest_valid_one_and_a_stranger_none() {
        let m = "unknown field `bouyancy_gravity`, expected one of `drag`, `lift`, `buoyancy_gravity`";
        assert!(with_suggestion(m).ends_with("did you mean `buoyancy_gravity`?"), "{}", with_suggestion(m));
        let v = "unknown variant `schiler_naumann`, expected `schiller_naumann` or `stokes`";
        assert!(with_suggestion(v).ends_with("did you mean `schiller_naumann`?"));
        let far = "unknown field `colour`, expected one of `step`, `end`";
        assert_eq!(with_suggestion(far), far);
    }
}
