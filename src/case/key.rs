//! One row of the case-file reference: a key, its unit, default, allowed values and meaning.

/// One row of the reference: a key (or a table), its unit, default, allowed values and meaning,
/// each as the reference prints it (Markdown).
#[derive(Clone, Copy, Debug)]
pub struct Key {
    /// The key or keys, backticked: `a.b`, `a.b`, `.c` (siblings), `[table]` `key`.
    pub name: &'static str,
    pub unit: &'static str,
    /// A backticked value is the value an absent key takes (TOML); other text says what absence means.
    pub default: &'static str,
    pub allowed: &'static str,
    pub meaning: &'static str,
}

impl Key {
    /// The dotted keys this row names, list indices dropped (`surfaces[i].radius` is
    /// `surfaces.radius`), tables as their path (`[forces.drag]` is `forces.drag`).
    pub fn keys(&self) -> Vec<String> {
        let mut out: Vec<String> = Vec::new();
        let mut table: Option<String> = None;
        for token in self.name.split('`').skip(1).step_by(2) {
            let token = token.replace("[i]", "");
            if token.starts_with('[') {
                let path = token.trim_matches(|c| c == '[' || c == ']').to_string();
                out.push(path.clone());
                table = Some(path);
            } else if let Some(last) = token.strip_prefix('.') {
                let prev = out.last().cloned().unwrap_or_default();
                let parent = prev.rsplit_once('.').map_or(String::new(), |(p, _)| p.to_string());
                out.push(format!("{parent}.{last}"));
            } else if !token.contains('.') && (table.is_some() || !out.is_empty()) {
                let parent = match &table {
                    Some(t) => t.clone(),
                    None => out.last().and_then(|p| p.rsplit_once('.')).map_or(String::new(), |(p, _)| p.to_string()),
                };
                out.push(if parent.is_empty() { token } else { format!("{parent}.{token}") });
            } else {
                out.push(token);
            }
        }
        out
    }

    /// For each of [`Self::keys`], the value it takes when absent, where the default column
    /// gives one as a TOML value: `0.2`, or `73.1e9` (fused silica); a row of several keys
    /// gives one default each, comma-separated (`0`, required, required), or one for all.
    pub fn defaults(&self) -> Vec<Option<&'static str>> {
        let keys = self.keys().len();
        // Commas outside backticks separate the defaults of a row's keys.
        let mut parts = Vec::new();
        let (mut from, mut quoted) = (0, false);
        for (i, c) in self.default.char_indices() {
            match c {
                '`' => quoted = !quoted,
                ',' if !quoted => {
                    parts.push(self.default[from..i].trim());
                    from = i + 1;
                }
                _ => {}
            }
        }
        parts.push(self.default[from..].trim());
        let value = |cell: &'static str| {
            let (value, rest) = cell.strip_prefix('`')?.split_once('`')?;
            (!rest.contains('`')).then_some(value)
        };
        if parts.len() == keys && keys > 1 {
            parts.into_iter().map(value).collect()
        } else {
            vec![value(self.default); keys]
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_rows_names_read_as_dotted_keys() {
        let k = |name| Key { name, unit: "", default: "", allowed: "", meaning: "" }.keys();
        assert_eq!(
            k("`particles.lattice.spacing`, `.origin`, `.jitter`"),
            ["particles.lattice.spacing", "particles.lattice.origin", "particles.lattice.jitter"]
        );
        assert_eq!(k("`[forces.drag]` `law`"), ["forces.drag", "forces.drag.law"]);
        assert_eq!(k("`[[walls]]` `point`, `normal`"), ["walls", "walls.point", "walls.normal"]);
        assert_eq!(k("`surfaces[i].heights` or `.file`"), ["surfaces.heights", "surfaces.file"]);
        assert_eq!(k("`name`"), ["name"]);
    }

    #[test]
    fn a_rows_defaults_fall_to_its_keys_in_order() {
        let d = |name, default| Key { name, unit: "", default, allowed: "", meaning: "" }.defaults();
        assert_eq!(d("`a.seed`, `.diameter`, `.density`", "`0`, required, required"), [Some("0"), None, None]);
        assert_eq!(d("`a.b`", "`[0, 0, -9.81]`"), [Some("[0, 0, -9.81]")]);
        assert_eq!(d("`a.b`", "`73.1e9` (fused silica)"), [Some("73.1e9")]);
        assert_eq!(d("`a.b`", "`0.325` (WALE), `0.1` (Smagorinsky)"), [None]);
        assert_eq!(d("`a.b`, `.c`", "absent = rigid"), [None, None]);
    }
}
