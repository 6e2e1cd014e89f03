//! "Did you mean …?" for misspelt names.

/// The candidate closest to `name` by edit distance, if it is close enough to be a typo.
/// Case is compared last: `K` finds `k` before `b`.
pub fn closest<'a>(name: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let limit = (name.len() / 3).max(1);
    let lower = name.to_lowercase();
    candidates
        .into_iter()
        .map(|c| ((edit_distance(&lower, &c.to_lowercase()), edit_distance(name, c)), c))
        .filter(|&((folded, _), _)| folded <= limit)
        .min()
        .map(|(_, c)| c)
}

/// "did you mean `x`?" for the closest candidate, else `otherwise()`.
pub fn suggest<'a>(
    name: &str,
    candidates: impl IntoIterator<Item = &'a str>,
    otherwise: impl FnOnce() -> String,
) -> String {
    match closest(name, candidates) {
        Some(c) => format!("did you mean `{c}`?"),
        None => otherwise(),
    }
}

/// Levenshtein distance.
fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut prev = row[0];
        row[0] = i + 1;
        for (j, &cb) in b.iter().enumerate() {
            let cur = row[j + 1];
            row[j + 1] = (prev + usize::from(ca != cb)).min(row[j] + 1).min(cur + 1);
            prev = cur;
        }
    }
    row[b.len()]
}

#[cfg(test)]
mod tests {
    #[test]
    fn typos_are_found() {
        assert_eq!(super::closest("kk", ["k", "c", "b"]), Some("k"));
        assert_eq!(super::closest("stiffnes", ["stiffness", "c"]), Some("stiffness"));
        assert_eq!(super::closest("xyz", ["k", "c"]), None);
        assert_eq!(super::closest("K", ["b", "c", "k"]), Some("k"));
        assert_eq!(super::closest("Sprung_Mass", ["sprung_mass", "unsprung_mass"]), Some("sprung_mass"));
    }
}
