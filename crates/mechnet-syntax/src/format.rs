//! `mechnet fmt`: one canonical layout of `.mnet` text, by lines and tokens, so that nothing
//! the parser reads moves between lines and every comment stays on its line.
//!
//! - Indentation: two spaces per open `{` or `(` left by the lines before; a line that
//!   starts by closing one is indented as its opener.
//! - Spacing: one space around `=`, `==`, `<=`, `>=`, `<`, `>`, `|`, `--`, `..`, `±` and `+-`,
//!   and after `,`; none before `,` or `)` nor after `(`; elsewhere one space where the source
//!   had any (so `kN*s/m` and `1.0 * J3(car)` keep theirs), none where it had none.
//! - Inside a block, the values of its `KEY = VALUE` lines are aligned; so are the `=` of a
//!   run of consecutive top-level declarations of one keyword, and a netlist's connections in
//!   columns.
//! - A trailing comment keeps its gap to the code (at least one space), or, in a run of lines
//!   with trailing comments, takes the run's column (two spaces after its longest code); a
//!   comment line is indented as code there would be; text inside `"…"` and comments is
//!   never touched.
//! - Blank lines: at most one in a row, none at the start or the end; one final newline;
//!   `\r\n` becomes `\n`.

/// The canonical layout of `source`. It never fails: text it does not understand (an
/// unclosed string, a stray character) is spaced by the same rules, so a file that does not
/// parse is formatted as far as its lines go and still does not parse.
pub fn format(source: &str) -> String {
    let (bom, text) = match source.strip_prefix('\u{feff}') {
        Some(rest) => ("\u{feff}", rest),
        None => ("", source),
    };
    let mut lines: Vec<Line> = Vec::new();
    let mut depth: usize = 0;
    for raw in text.split('\n') {
        let raw = raw.strip_suffix('\r').unwrap_or(raw);
        let (code, gap, comment) = split_comment(raw);
        let tokens = tokenize(code);
        let closes_first = tokens.first().is_some_and(|t| matches!(t.text.as_str(), "}" | ")"));
        let indent = if closes_first { depth.saturating_sub(1) } else { depth };
        for t in &tokens {
            match t.text.as_str() {
                "{" | "(" => depth += 1,
                "}" | ")" => depth = depth.saturating_sub(1),
                _ => {}
            }
        }
        lines.push(Line { indent, tokens, gap, comment: comment.map(str::to_owned) });
    }
    align_netlists(&mut lines);
    align_blocks(&mut lines);
    align_declarations(&mut lines);
    align_comments(&mut lines);

    let mut out = String::from(bom);
    let mut blank_run = 0;
    let mut started = false;
    for line in &lines {
        let body = line.render();
        if body.is_empty() {
            blank_run += 1;
            continue;
        }
        if started && blank_run > 0 {
            out.push('\n');
        }
        blank_run = 0;
        started = true;
        out.push_str(&"  ".repeat(line.indent));
        out.push_str(&body);
        out.push('\n');
    }
    out
}

/// One source line: its indentation depth, its code's tokens, the whitespace before its
/// comment (when it has code) and the comment, `#` included.
#[derive(Clone)]
struct Line {
    indent: usize,
    tokens: Vec<Token>,
    gap: usize,
    comment: Option<String>,
}

impl Line {
    /// The line without its indentation.
    fn render(&self) -> String {
        let mut code = String::new();
        for (i, t) in self.tokens.iter().enumerate() {
            if i > 0 && space_between(&self.tokens[i - 1], t) {
                code.push(' ');
            }
            code.push_str(&t.text);
        }
        match &self.comment {
            Some(c) if code.is_empty() => c.clone(),
            Some(c) => format!("{code}{}{c}", " ".repeat(self.gap.max(1))),
            None => code,
        }
    }

    /// Whether it reads `KEY = …`: a name, then `=`.
    fn is_field(&self) -> bool {
        matches!(&self.tokens[..], [key, eq, ..] if eq.text == "=" && is_name(&key.text))
    }
}

/// Pads the keys of each block's `KEY = VALUE` lines (those at the block's own depth) to the
/// longest, so that their values line up.
fn align_blocks(lines: &mut [Line]) {
    let mut start = 0;
    while start < lines.len() {
        let opens = lines[start].tokens.last().is_some_and(|t| t.text == "{");
        if !opens {
            start += 1;
            continue;
        }
        let inner = lines[start].indent + 1;
        let end = block_end(lines, start, inner);
        let fields: Vec<usize> =
            (start + 1..end).filter(|&i| lines[i].indent == inner && lines[i].is_field()).collect();
        let width = fields.iter().map(|&i| lines[i].tokens[0].text.chars().count()).max().unwrap_or(0);
        for i in fields {
            let key = &mut lines[i].tokens[0];
            let pad = width - key.text.chars().count();
            key.text.push_str(&" ".repeat(pad));
        }
        start += 1;
    }
}

/// One past the last line of the block opened on line `start` whose lines are at depth
/// `inner`: the first line after it with code at a lower depth.
fn block_end(lines: &[Line], start: usize, inner: usize) -> usize {
    (start + 1..lines.len()).find(|&i| lines[i].indent < inner && !lines[i].tokens.is_empty()).unwrap_or(lines.len())
}

/// Pads the names of each run of consecutive top-level `KEYWORD NAME = …` lines of one
/// keyword (`param`, `network`, `road`, …) to the longest, so that their `=` line up.
fn align_declarations(lines: &mut [Line]) {
    let keyword = |l: &Line| match &l.tokens[..] {
        [kw, name, eq, ..] if l.indent == 0 && is_name(&kw.text) && is_name(&name.text) && eq.text == "=" => {
            Some(kw.text.clone())
        }
        _ => None,
    };
    let mut i = 0;
    while i < lines.len() {
        let Some(kw) = keyword(&lines[i]) else {
            i += 1;
            continue;
        };
        let mut end = i;
        while end < lines.len() && keyword(&lines[end]).as_deref() == Some(kw.as_str()) {
            end += 1;
        }
        let width = lines[i..end].iter().map(|l| l.tokens[1].text.chars().count()).max().unwrap_or(0);
        for l in &mut lines[i..end] {
            let pad = width - l.tokens[1].text.chars().count();
            l.tokens[1].text.push_str(&" ".repeat(pad));
        }
        i = end.max(i + 1);
    }
}

/// Sets the trailing comments of each run of two or more consecutive lines that have code
/// and a comment in one column: two spaces after the longest code.
fn align_comments(lines: &mut [Line]) {
    let trailing = |l: &Line| !l.tokens.is_empty() && l.comment.is_some();
    let width = |l: &Line| 2 * l.indent + Line { comment: None, ..l.clone() }.render().chars().count();
    let mut i = 0;
    while i < lines.len() {
        let mut end = i;
        while end < lines.len() && trailing(&lines[end]) {
            end += 1;
        }
        if end - i >= 2 {
            let column = lines[i..end].iter().map(width).max().unwrap_or(0) + 2;
            for l in &mut lines[i..end] {
                l.gap = column - width(l);
            }
        }
        i = end.max(i + 1);
    }
}

/// Lays the connections of a netlist block out in columns: `ELEMENT  NODE NODE`, the
/// elements padded to the longest and two spaces, the first nodes to the longest.
fn align_netlists(lines: &mut [Line]) {
    let mut start = 0;
    while start < lines.len() {
        let l = &lines[start];
        let netlist = matches!(&l.tokens[..], [kw, name, open] if kw.text == "network" && is_name(&name.text) && open.text == "{");
        if !netlist {
            start += 1;
            continue;
        }
        let inner = l.indent + 1;
        let end = block_end(lines, start, inner);
        // A connection: an element or network, then two node names.
        let connections: Vec<usize> = (start + 1..end)
            .filter(|&i| {
                let t = &lines[i].tokens;
                lines[i].indent == inner
                    && t.len() >= 3
                    && t[0].text != "terminals"
                    && is_name(&t[t.len() - 1].text)
                    && is_name(&t[t.len() - 2].text)
                    && (t.len() == 3 || t[t.len() - 3].text == ")")
            })
            .collect();
        let head = |l: &Line| {
            let n = l.tokens.len() - 2;
            Line { indent: 0, tokens: l.tokens[..n].to_vec(), gap: 0, comment: None }.render()
        };
        let width = connections.iter().map(|&i| head(&lines[i]).chars().count()).max().unwrap_or(0);
        let node_width = connections
            .iter()
            .map(|&i| lines[i].tokens[lines[i].tokens.len() - 2].text.chars().count())
            .max()
            .unwrap_or(0);
        for &i in &connections {
            let h = head(&lines[i]);
            let n = lines[i].tokens.len();
            let (first, second) = (lines[i].tokens[n - 2].text.clone(), lines[i].tokens[n - 1].text.clone());
            let text = format!(
                "{h}{}  {first}{} {second}",
                " ".repeat(width - h.chars().count()),
                " ".repeat(node_width - first.chars().count())
            );
            lines[i].tokens = vec![Token { text, spaced: false }];
        }
        start = end;
    }
}

/// A token: its text and whether whitespace preceded it in the source.
#[derive(Clone, Debug)]
struct Token {
    text: String,
    spaced: bool,
}

/// The operators spaced on both sides, longest first where one begins another.
const SPACED: [&str; 11] = ["==", "<=", ">=", "--", "..", "+-", "±", "=", "<", ">", "|"];
/// Punctuation that is a token of its own.
const PUNCTUATION: [&str; 5] = [",", "(", ")", "{", "}"];

fn is_name(text: &str) -> bool {
    let mut chars = text.trim_end().chars();
    chars.next().is_some_and(|c| c.is_alphabetic() || c == '_') && chars.all(|c| c.is_alphanumeric() || c == '_')
}

/// Whether a space goes between `a` and `b`.
fn space_between(a: &Token, b: &Token) -> bool {
    let (x, y) = (a.text.trim_end(), b.text.as_str());
    if y == "," || y == ")" || x == "(" {
        return false;
    }
    if x == "," || SPACED.contains(&x) || SPACED.contains(&y) || y == "{" {
        return true;
    }
    b.spaced
}

/// The code of a line, the whitespace between it and its comment, and the comment: a `#`
/// outside a string begins it.
fn split_comment(line: &str) -> (&str, usize, Option<&str>) {
    let mut in_string = false;
    for (i, c) in line.char_indices() {
        match c {
            '"' => in_string = !in_string,
            '#' if !in_string => {
                let code = &line[..i];
                let trimmed = code.trim_end();
                return (trimmed, code.len() - trimmed.len(), Some(line[i..].trim_end()));
            }
            _ => {}
        }
    }
    (line.trim_end(), 0, None)
}

/// The tokens of a line's code: strings whole, the operators and punctuation above, and runs
/// of anything else.
fn tokenize(code: &str) -> Vec<Token> {
    let mut tokens = Vec::new();
    let mut rest = code.trim_start();
    let mut spaced = false;
    while !rest.is_empty() {
        let trimmed = rest.trim_start();
        if trimmed.len() != rest.len() {
            spaced = true;
            rest = trimmed;
            continue;
        }
        let len = if let Some(inside) = rest.strip_prefix('"') {
            inside.find('"').map_or(rest.len(), |end| end + 2)
        } else if let Some(op) = SPACED.iter().chain(&PUNCTUATION).find(|op| rest.starts_with(**op)) {
            op.len()
        } else {
            // A run up to whitespace, a string, an operator or punctuation.
            rest.char_indices()
                .find(|&(i, c)| {
                    i > 0
                        && (c.is_whitespace()
                            || c == '"'
                            || SPACED.iter().chain(&PUNCTUATION).any(|op| rest[i..].starts_with(*op)))
                })
                .map_or(rest.len(), |(i, _)| i)
        };
        tokens.push(Token { text: rest[..len].to_owned(), spaced });
        rest = &rest[len..];
        spaced = false;
    }
    tokens
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_messy_file_takes_the_canonical_layout() {
        let messy = "# head\r\n\r\n\r\nparam   k=24 kN/m   # stiffness\nnetwork n = spring( k )|damper(1.2 kN*s/m)\n\
                     vehicle car=quarter_car{\n sprung_mass = 250 kg\n      strut=n\n# note\n}\n\n\n\
                     check c {\n  J3(car) <= 1.0 * J3(car)\n}\n";
        let expected = "# head\n\nparam k = 24 kN/m   # stiffness\nnetwork n = spring(k) | damper(1.2 kN*s/m)\n\
                        vehicle car = quarter_car {\n  sprung_mass = 250 kg\n  strut       = n\n  # note\n}\n\n\
                        check c {\n  J3(car) <= 1.0 * J3(car)\n}\n";
        assert_eq!(format(messy), expected);
        assert_eq!(format(expected), expected);
    }

    #[test]
    fn strings_comments_and_operators_keep_their_text() {
        let text = "road r = table(\"a  b.csv\")  # a  |  b\nsearch s {\n  require = static_stiffness == 60 kN/m ± 0.5 %\n  vary = k 10 kN/m..40 kN/m by 1 kN/m\n}\n";
        let formatted = format(text);
        assert!(formatted.contains("table(\"a  b.csv\")  # a  |  b"), "{formatted}");
        assert!(formatted.contains("static_stiffness == 60 kN/m ± 0.5 %"), "{formatted}");
        assert!(formatted.contains("k 10 kN/m .. 40 kN/m by 1 kN/m"), "{formatted}");
        assert_eq!(format(&formatted), formatted);
    }

    #[test]
    fn nesting_indents_and_closers_dedent() {
        let text = "network n = parallel(\nspring(1 kN/m),\nseries(\ndamper(1 N*s/m),\ninerter(1 kg)\n)\n)\n";
        let expected =
            "network n = parallel(\n  spring(1 kN/m),\n  series(\n    damper(1 N*s/m),\n    inerter(1 kg)\n  )\n)\n";
        assert_eq!(format(text), expected);
    }
}
