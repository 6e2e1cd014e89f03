//! Logged road profiles: `time,displacement` text tables, SI units.

/// Most rows a table may have.
pub const MAX_TABLE_ROWS: usize = 10_000_000;

/// Most characters of a bad row a message quotes.
const MAX_QUOTED: usize = 24;

/// Parses a `time,displacement` table: one sample per line, in seconds and metres, times
/// strictly increasing. Columns are separated by a comma, a semicolon, a tab or spaces; blank
/// lines and `#` comments are skipped, and a first line that is not numbers is a header.
/// On failure, says which line is wrong and why.
pub fn parse_table(text: &str) -> Result<Vec<(f64, f64)>, String> {
    let mut samples: Vec<(f64, f64)> = Vec::new();
    let mut seen_line = false;
    for (index, raw) in text.lines().enumerate() {
        let line_no = index + 1;
        let line = raw.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let fields: Vec<&str> =
            line.split(|c: char| c == ',' || c == ';' || c.is_whitespace()).filter(|f| !f.is_empty()).collect();
        let numbers: Option<Vec<f64>> = fields.iter().map(|f| f.parse::<f64>().ok()).collect();
        let first = !seen_line;
        seen_line = true;
        let numbers = match numbers {
            Some(n) => n,
            None if first => continue, // a header
            // A bad row is quoted, cut short, only after a good one: a file that is no table
            // at all (a secret someone names) is never echoed.
            None if samples.is_empty() => {
                return Err(format!(
                    "line {line_no}: expected two numbers (time, displacement); this is not a table (its text is not shown)"
                ));
            }
            None => {
                let mut shown: String = line.chars().take(MAX_QUOTED).collect();
                if line.chars().count() > MAX_QUOTED {
                    shown.push('…');
                }
                return Err(format!("line {line_no}: expected two numbers (time, displacement), found `{shown}`"));
            }
        };
        let [t, z] = numbers[..] else {
            return Err(format!(
                "line {line_no}: expected two columns (time in s, displacement in m), found {}",
                numbers.len()
            ));
        };
        if !t.is_finite() || !z.is_finite() {
            return Err(format!("line {line_no}: values must be finite"));
        }
        if let Some(&(previous, _)) = samples.last()
            && t <= previous
        {
            return Err(format!("line {line_no}: time {t} s does not increase (the line before is at {previous} s)"));
        }
        if samples.len() == MAX_TABLE_ROWS {
            return Err(format!("more than {MAX_TABLE_ROWS} rows"));
        }
        samples.push((t, z));
    }
    if samples.len() < 2 {
        return Err("a table needs at least two samples".into());
    }
    Ok(samples)
}

#[cfg(test)]
mod tests {
    use super::parse_table;

    #[test]
    fn reads_headers_comments_and_separators() {
        let t = parse_table("time,displacement\n# logged\n0, 0\n0.5;0.01\n1\t0.02  # end\n\n").unwrap();
        assert_eq!(t, vec![(0.0, 0.0), (0.5, 0.01), (1.0, 0.02)]);
    }

    #[test]
    fn says_which_line_is_wrong() {
        assert_eq!(
            parse_table("0,0\n1,x\n").unwrap_err(),
            "line 2: expected two numbers (time, displacement), found `1,x`"
        );
        assert!(parse_table("0,0\n0,1\n").unwrap_err().starts_with("line 2: time 0 s does not increase"));
        assert!(parse_table("0,0,1\n").unwrap_err().contains("found 3"));
        assert!(parse_table("t,z\n0,0\n").unwrap_err().contains("at least two"));
        assert!(parse_table("0,0\n1,inf\n").unwrap_err().contains("finite"));
    }

    #[test]
    fn quotes_a_bad_row_only_after_a_good_one_and_cut_short() {
        // /etc/passwd's shape: a "header", then a row that is not numbers.
        let passwd = "root:x:0:0:root:/root:/bin/bash\ndaemon:x:1:1:daemon:/usr/sbin:/usr/sbin/nologin\n";
        let e = parse_table(passwd).unwrap_err();
        assert!(!e.contains("daemon") && e.contains("not a table"), "{e}");
        let e = parse_table("0,0\n1,TOKEN=ghp_0123456789abcdefghijklmnop\n").unwrap_err();
        assert!(e.ends_with("found `1,TOKEN=ghp_0123456789ab…`"), "{e}");
    }
}
