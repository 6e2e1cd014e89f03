//! Text layout shared by the subcommands' reports.

/// A text table, each column as wide as its widest cell, numbers right-aligned (and the first
/// column left-aligned when it holds names), indented by `indent` spaces.
pub(crate) fn table(
    headers: &[String],
    rows: impl Iterator<Item = Vec<String>>,
    indent: usize,
    names_first: bool,
) -> String {
    let rows: Vec<Vec<String>> = std::iter::once(headers.to_vec()).chain(rows).collect();
    let width = |c: usize| rows.iter().map(|r| r.get(c).map_or(0, |cell| cell.chars().count())).max().unwrap_or(0);
    let widths: Vec<usize> = (0..headers.len()).map(width).collect();
    let mut out = String::new();
    for row in &rows {
        let cells: Vec<String> = row
            .iter()
            .zip(&widths)
            .enumerate()
            .map(|(c, (cell, &w))| if c == 0 && names_first { format!("{cell:<w$}") } else { format!("{cell:>w$}") })
            .collect();
        out.push_str(&format!("{:indent$}{}\n", "", cells.join("  ").trim_end()));
    }
    out
}
