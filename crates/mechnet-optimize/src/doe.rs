//! The L27(3^13) orthogonal array.

/// The 13 columns of L27 as linear forms over GF(3) in the run's digits (a, b, c), run
/// r = 9a + 3b + c, in Taguchi's order: 1 = a, 2 = b, 5 = c are the basic columns and the
/// others their interactions (3, 4 = a×b; 6, 7 = a×c; 8, 11 = b×c; 9, 10, 12, 13 = a×b×c).
const FORMS: [[u8; 3]; 13] = [
    [1, 0, 0],
    [0, 1, 0],
    [1, 1, 0],
    [1, 2, 0],
    [0, 0, 1],
    [1, 0, 1],
    [1, 0, 2],
    [0, 1, 1],
    [1, 1, 1],
    [1, 2, 2],
    [0, 1, 2],
    [1, 2, 1],
    [1, 1, 2],
];

/// The columns (1-based) that the 1st, 2nd, … variable is assigned to: the basic columns and
/// then column 9 (a + b + c), with which four variables keep every main effect, square and
/// two-factor interaction estimable (a 3^(4−1) design of resolution IV); then the rest.
pub const L27_ASSIGNMENT: [usize; 13] = [1, 2, 5, 9, 10, 12, 13, 3, 4, 6, 7, 8, 11];

/// The array: 27 runs of 13 columns, levels 0, 1, 2. Every pair of columns shows each of the
/// nine level pairs exactly three times (strength 2).
pub fn l27() -> [[u8; 13]; 27] {
    let mut out = [[0u8; 13]; 27];
    for (r, row) in out.iter_mut().enumerate() {
        let digits = [r / 9, (r / 3) % 3, r % 3];
        for (cell, form) in row.iter_mut().zip(FORMS) {
            *cell = (form.iter().zip(digits).map(|(&f, d)| f as usize * d).sum::<usize>() % 3) as u8;
        }
    }
    out
}

/// The design for `n` variables: the columns used and the 27 runs in coded levels −1, 0, 1.
pub fn l27_design(n: usize) -> Option<(Vec<usize>, Vec<Vec<f64>>)> {
    if n == 0 || n > 13 {
        return None;
    }
    let columns = L27_ASSIGNMENT[..n].to_vec();
    let runs = l27().iter().map(|row| columns.iter().map(|&c| row[c - 1] as f64 - 1.0).collect()).collect();
    Some((columns, runs))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_pair_of_columns_is_balanced() {
        let a = l27();
        for i in 0..13 {
            for j in 0..13 {
                if i == j {
                    continue;
                }
                let mut count = [[0; 3]; 3];
                for row in &a {
                    count[row[i] as usize][row[j] as usize] += 1;
                }
                assert!(count.iter().flatten().all(|&c| c == 3), "columns {} and {}", i + 1, j + 1);
            }
        }
    }

    #[test]
    fn the_first_rows_are_taguchis() {
        let a = l27();
        assert_eq!(a[0], [0; 13]);
        assert_eq!(a[1][..5], [0, 0, 0, 0, 1]);
        assert_eq!(a[26][..5], [2, 2, 1, 0, 2]);
    }
}
