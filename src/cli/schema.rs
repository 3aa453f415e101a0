//! `saltus schema`: the case-file reference.

/// The case-file reference, as Markdown or as one key per line.
pub(super) fn schema(markdown: bool) -> String {
    use saltus::case::keys;
    if markdown {
        return keys::reference_markdown();
    }
    let plain = |s: &str| s.replace('`', "");
    keys::rows()
        .map(|k| {
            let fields = [("unit", k.unit), ("default", k.default), ("allowed", k.allowed)];
            let facts: Vec<String> =
                fields.iter().filter(|f| !f.1.is_empty()).map(|(n, v)| format!("{n}: {}", plain(v))).collect();
            format!("{}\n    {}\n    {}\n", plain(k.name), facts.join("; "), plain(k.meaning))
        })
        .collect()
}
