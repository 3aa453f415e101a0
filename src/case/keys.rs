//! The case-file reference (docs/guide/case-files.md), generated from the rows of its keys that
//! each table's room holds beside its spec and checks
//! (`saltus schema --markdown`; `tests/case_reference.rs` checks the committed table is current
//! and that every key the parser takes has a row, and every row a key).

pub use super::key::Key;

/// Every row, in the reference's order.
pub fn rows() -> impl Iterator<Item = &'static Key> {
    [
        super::schema::KEYS,
        super::fluid::KEYS,
        super::les::KEYS,
        super::particles::KEYS,
        super::forces::KEYS,
        super::time::KEYS,
        super::contacts::KEYS,
        super::surfaces::KEYS,
        super::domain::KEYS,
        super::statistics::KEYS,
    ]
    .into_iter()
    .flatten()
}

/// The header of the reference table.
pub const TABLE_HEADER: &str = "| key | unit | default | allowed | meaning |\n|---|---|---|---|---|\n";

/// The reference table in Markdown, header included.
pub fn reference_markdown() -> String {
    let mut out = TABLE_HEADER.to_string();
    for k in rows() {
        for cell in [k.name, k.unit, k.default, k.allowed, k.meaning] {
            out.push_str("| ");
            out.push_str(cell);
            if !cell.is_empty() {
                out.push(' ');
            }
        }
        out.push_str("|\n");
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_row_renders_as_five_cells() {
        let md = reference_markdown();
        // A `|` inside a cell would split it.
        assert!(md.lines().all(|l| l.matches('|').count() == 6), "a row that is not five cells");
        assert_eq!(md.lines().count(), rows().count() + 2);
    }
}
