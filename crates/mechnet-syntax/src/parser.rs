//! A recursive-descent parser over nom token parsers, with error recovery.
//!
//! Tokens (identifiers, numbers, units, whitespace and comments) are nom parsers; the
//! structure above them is hand-written so that each failure can say what was expected in
//! words. After an error the parser skips to the next line that begins an item, so one file
//! reports all its errors.

use nom::branch::alt;
use nom::bytes::complete::take_while;
use nom::character::complete::{char, digit0, digit1, multispace1, not_line_ending, one_of, satisfy};
use nom::combinator::{opt, recognize, value};
use nom::multi::many0_count;
use nom::{IResult, Parser as _};

use crate::ast::*;
use crate::limits::{MAX_DIAGNOSTICS, MAX_LINE_BYTES, MAX_NESTING, MAX_SOURCE_BYTES};
use crate::{Code, Diagnostic, ITEM_KEYWORDS, Span};

/// A tree together with the diagnostics found while building it.
#[derive(Clone, Debug)]
pub struct Parsed<T> {
    /// What could be parsed; items with errors are left out.
    pub tree: T,
    /// Every error found, in source order.
    pub diagnostics: Vec<Diagnostic>,
}

/// Parses a whole `.mnet` source. Never fails: errors come back in [`Parsed::diagnostics`].
pub fn parse(src: &str) -> Parsed<File> {
    parse_at(src, 0)
}

/// Parses a source whose spans start at byte offset `base` (a file of several: see the
/// facade's `Sources`, which gives each file its own range of offsets).
pub fn parse_at(src: &str, base: usize) -> Parsed<File> {
    if let Some(mut d) = check_size(src) {
        for l in &mut d.labels {
            l.span = Span::new(l.span.start as usize + base, l.span.end as usize + base);
        }
        return Parsed { tree: File::default(), diagnostics: vec![d] };
    }
    let mut p = Parser { src, base, diagnostics: Vec::new(), item_name: None, broken: Vec::new(), imports: Vec::new() };
    let items = p.file();
    Parsed { tree: File { items, broken: p.broken, imports: p.imports }, diagnostics: p.diagnostics }
}

/// Parses a lone quantity such as `25 kN/m` (for command-line overrides); spans are relative to `text`.
pub fn parse_quantity(text: &str) -> Result<Quantity, Diagnostic> {
    if text.len() > MAX_LINE_BYTES {
        return Err(Diagnostic::unlocated(Code::Limit, "the value is too long")
            .with_help("write a number with an optional unit"));
    }
    let mut p = Parser {
        src: text,
        base: 0,
        diagnostics: Vec::new(),
        item_name: None,
        broken: Vec::new(),
        imports: Vec::new(),
    };
    let i = ws(text);
    let (i, q) = p.quantity(i, "a value such as `25 kN/m`").map_err(Fail::into_diagnostic)?;
    let i = ws(i);
    if !i.is_empty() {
        return Err(p.unexpected(i, "a value such as `25 kN/m`").into_diagnostic());
    }
    Ok(q)
}

fn check_size(src: &str) -> Option<Diagnostic> {
    if src.len() > MAX_SOURCE_BYTES {
        return Some(
            Diagnostic::unlocated(
                Code::Limit,
                format!(
                    "the file is {} bytes long; mechnet reads files of at most {MAX_SOURCE_BYTES} bytes",
                    src.len()
                ),
            )
            .with_help("split the networks over several files"),
        );
    }
    // The first line over the limit, located where it crosses it.
    let mut start = 0;
    for (n, l) in src.split('\n').enumerate() {
        if l.len() > MAX_LINE_BYTES {
            let mut at = start + MAX_LINE_BYTES;
            while !src.is_char_boundary(at) {
                at -= 1;
            }
            let end = at + src[at..].chars().next().map_or(0, char::len_utf8);
            return Some(
                Diagnostic::new(
                    Code::Limit,
                    format!(
                        "line {} is {} bytes long; mechnet accepts lines of at most {MAX_LINE_BYTES} bytes",
                        n + 1,
                        l.len()
                    ),
                    Span::new(at, end),
                    "the limit is passed here",
                )
                .with_help("break the line, or check that this is a network file"),
            );
        }
        start += l.len() + 1;
    }
    None
}

type In<'a> = &'a str;

/// What a line that goes on past a complete declaration probably meant, from what follows.
fn continuation_help(rest: &str) -> &'static str {
    let starts_name = rest.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_' || c == '(');
    if rest.starts_with('-') || rest.starts_with('+') {
        "`-` and `+` do not combine networks: write `--` for series (velocities add) or `|` for parallel (forces add)"
    } else if rest.starts_with(['/', '*', '^']) {
        "a unit is written without spaces, e.g. `24 kN/m` or `1.2 kN*s/m`"
    } else if starts_name {
        "two networks side by side need an operator: `--` (series) or `|` (parallel); a unit has no spaces (`24 kN/m`); each declaration is on a line of its own"
    } else {
        "put each declaration on a line of its own"
    }
}

/// A parse failure on its way up to the item level.
struct Fail {
    diagnostic: Diagnostic,
    /// Where to resume: `None` means the next line that begins an item.
    resume_at: Option<usize>,
}

impl Fail {
    fn into_diagnostic(self) -> Diagnostic {
        self.diagnostic
    }
}

type PResult<'a, T> = Result<(In<'a>, T), Fail>;

// ---- tokens (nom) ----

fn nom_ident(i: In) -> IResult<In, In> {
    recognize((
        satisfy(|c| c.is_ascii_alphabetic() || c == '_'),
        take_while(|c: char| c.is_ascii_alphanumeric() || c == '_'),
    ))
    .parse(i)
}

/// A decimal number such as `24`, `-0.5`, `.25` or `1.2e4`.
///
/// The matched text is sliced off by hand: nom 8's `recognize` drops the last
/// digit of `1.5` when the number ends the input.
fn nom_number(i: In) -> IResult<In, In> {
    let (rest, _) = (
        opt(one_of("+-")),
        alt((recognize((digit1, opt((char('.'), digit0)))), recognize((char('.'), digit1)))),
        opt((one_of("eE"), opt(one_of("+-")), digit1)),
    )
        .parse(i)?;
    Ok((rest, &i[..i.len() - rest.len()]))
}

fn nom_ws(i: In) -> IResult<In, ()> {
    value((), many0_count(alt((multispace1, recognize((char('#'), not_line_ending)))))).parse(i)
}

/// Skips whitespace, newlines and comments.
fn ws(i: In) -> In {
    nom_ws(i).map_or(i, |(rest, ())| rest)
}

/// Skips spaces and tabs only.
fn inline_ws(i: In) -> In {
    i.trim_start_matches([' ', '\t'])
}

fn is_ident_char(c: char) -> bool {
    c.is_ascii_alphanumeric() || c == '_'
}

struct Parser<'s> {
    src: &'s str,
    /// The offset of `src`'s first byte in the spans made.
    base: usize,
    /// `import` lines.
    imports: Vec<Import>,
    diagnostics: Vec<Diagnostic>,
    /// The name of the item being parsed, once known.
    item_name: Option<Ident>,
    /// Names of items dropped because of errors.
    broken: Vec<Ident>,
}

impl<'s> Parser<'s> {
    fn pos(&self, i: In<'s>) -> usize {
        self.src.len() - i.len()
    }

    fn span(&self, from: In<'s>, to: In<'s>) -> Span {
        Span::new(self.base + self.pos(from), self.base + self.pos(to))
    }

    /// The position in `src` of a span's start.
    fn local(&self, span: Span) -> usize {
        (span.start as usize).saturating_sub(self.base).min(self.src.len())
    }

    /// The span and a description of the next token, for "found …" messages.
    fn next_token(&self, i: In<'s>) -> (Span, String) {
        let start = self.base + self.pos(i);
        let Some(c) = i.chars().next() else {
            return (Span::new(start, start), "the end of the file".into());
        };
        if c == '\n' || c == '\r' {
            return (Span::new(start, start + c.len_utf8()), "the end of the line".into());
        }
        let len = if let Ok((rest, _)) = nom_ident(i) {
            i.len() - rest.len()
        } else if let Ok((rest, _)) = nom_number(i) {
            i.len() - rest.len()
        } else if i.starts_with("--") || i.starts_with("..") {
            2
        } else {
            c.len_utf8()
        };
        let text = &i[..len];
        let shown: String = if c.is_control() || (!c.is_ascii() && !c.is_alphanumeric()) {
            format!("the character {:?}", c)
        } else if text.chars().count() > 24 {
            format!("`{}…`", text.chars().take(24).collect::<String>())
        } else {
            format!("`{text}`")
        };
        (Span::new(start, start + len), shown)
    }

    fn unexpected(&self, i: In<'s>, expected: &str) -> Fail {
        let (span, found) = self.next_token(i);
        Fail {
            diagnostic: Diagnostic::new(
                Code::Syntax,
                format!("expected {expected}, found {found}"),
                span,
                format!("expected {expected}"),
            )
            .with_help(format!("write {expected} here; the grammar is in grammar/mechnet.ebnf")),
            resume_at: None,
        }
    }

    fn fail(&self, d: Diagnostic) -> Fail {
        Fail { diagnostic: d, resume_at: None }
    }

    fn push(&mut self, d: Diagnostic) {
        if self.diagnostics.len() < MAX_DIAGNOSTICS {
            self.diagnostics.push(d);
        } else if self.diagnostics.len() == MAX_DIAGNOSTICS {
            self.diagnostics.push(crate::limits::too_many_diagnostics(None));
        }
    }

    fn too_many(&self) -> bool {
        self.diagnostics.len() > MAX_DIAGNOSTICS
    }

    fn ident(&self, i: In<'s>) -> Option<(In<'s>, Ident)> {
        let (rest, name) = nom_ident(i).ok()?;
        Some((rest, Ident { name: name.to_owned(), span: self.span(i, rest) }))
    }

    fn expect_ident(&self, i: In<'s>, what: &str) -> PResult<'s, Ident> {
        self.ident(i).ok_or_else(|| self.unexpected(i, what))
    }

    /// A name being declared: an identifier that is not a reserved word.
    fn declared_name(&self, i: In<'s>, what: &str) -> PResult<'s, Ident> {
        let (rest, id) = self.expect_ident(i, what)?;
        if ITEM_KEYWORDS.contains(&id.name.as_str()) {
            return Err(self.fail(
                Diagnostic::new(
                    Code::Syntax,
                    format!("`{}` is a keyword and cannot be a name", id.name),
                    id.span,
                    "a keyword",
                )
                .with_help("choose another name"),
            ));
        }
        Ok((rest, id))
    }

    /// Whether an item starts here: an item keyword not followed by `=` (inside a study,
    /// `vehicle = …` is a field).
    fn starts_item(&self, i: In<'s>) -> bool {
        ITEM_KEYWORDS.iter().any(|kw| self.keyword(i, kw).is_some_and(|rest| !inline_ws(rest).starts_with('=')))
    }

    fn keyword(&self, i: In<'s>, kw: &str) -> Option<In<'s>> {
        let rest = i.strip_prefix(kw)?;
        (!rest.starts_with(is_ident_char)).then_some(rest)
    }

    fn expect_punct(&self, i: In<'s>, p: &str, context: &str) -> PResult<'s, Span> {
        match i.strip_prefix(p) {
            Some(rest) => Ok((rest, self.span(i, rest))),
            None => Err(self.unexpected(i, &format!("`{p}` {context}"))),
        }
    }

    /// Requires the rest of the line to be blank or a comment.
    fn end_of_line(&self, i: In<'s>, what: &str) -> PResult<'s, ()> {
        let j = inline_ws(i);
        let j =
            if j.starts_with('#') { not_line_ending::<_, nom::error::Error<In>>(j).map_or(j, |(r, _)| r) } else { j };
        if j.is_empty() || j.starts_with('\n') || j.starts_with("\r\n") {
            Ok((j, ()))
        } else {
            let (span, found) = self.next_token(j);
            Err(self.fail(
                Diagnostic::new(
                    Code::Syntax,
                    format!("unexpected {found} after {what}"),
                    span,
                    "expected the end of the line",
                )
                .with_help(continuation_help(j)),
            ))
        }
    }

    /// Offset of the start of the line containing `at`.
    fn line_start(&self, at: usize) -> usize {
        self.src[..at].rfind('\n').map_or(0, |n| n + 1)
    }

    /// Where to resume after an error at `at` in an item starting at `item`: the first line
    /// that begins an item, not before the error's own line when that line follows the item's.
    fn recovery_point(&self, item: usize, at: usize) -> usize {
        let own = self.line_start(at);
        if own > item {
            let line = self.src[own..].trim_start_matches([' ', '\t']);
            if self.starts_item(line) {
                return own;
            }
        }
        let mut at = at;
        loop {
            match self.src[at..].find('\n') {
                None => return self.src.len(),
                Some(nl) => at += nl + 1,
            }
            let line = self.src[at..].trim_start_matches([' ', '\t']);
            if self.starts_item(line) {
                return at;
            }
        }
    }

    // ---- items ----

    fn file(&mut self) -> Vec<Item> {
        let mut items = Vec::new();
        // A UTF-8 byte-order mark, as editors on Windows write one, is skipped; spans stay
        // byte offsets into the text as given.
        let mut i = ws(self.src.strip_prefix('\u{feff}').unwrap_or(self.src));
        while !i.is_empty() && !self.too_many() {
            self.item_name = None;
            let errors_before = self.diagnostics.len();
            let parsed = match self.import(i) {
                Some(result) => result.map(|(rest, ())| (rest, None)),
                None => self.item(i).map(|(rest, item)| (rest, Some(item))),
            };
            match parsed {
                Ok((rest, None)) => i = rest,
                Ok((rest, Some(item))) => {
                    if self.diagnostics.len() == errors_before {
                        items.push(item);
                    } else {
                        self.broken.push(item.name().clone());
                    }
                    i = rest;
                }
                Err(fail) => {
                    self.broken.extend(self.item_name.take());
                    let at = fail.diagnostic.span().map_or(self.pos(i), |s| self.local(s));
                    let resume = fail.resume_at.unwrap_or_else(|| self.recovery_point(self.pos(i), at));
                    self.push(fail.diagnostic);
                    i = &self.src[resume.max(self.pos(i) + 1).min(self.src.len())..];
                    // Never resume inside a multi-byte character.
                    while !self.src.is_char_boundary(self.pos(i)) {
                        i = &self.src[self.pos(i) + 1..];
                    }
                }
            }
            i = ws(i);
        }
        items
    }

    fn item(&mut self, i: In<'s>) -> PResult<'s, Item> {
        let expected =
            "a declaration (`param`, `network`, `vehicle`, `road`, `optimize`, `search`, `sweep`, `check` or `import`)";
        let Some((rest, kw)) = self.ident(i) else {
            return Err(self.unexpected(i, expected));
        };
        match kw.name.as_str() {
            "param" => self.param(i, rest).map(|(r, p)| (r, Item::Param(p))),
            "network" => self.network(i, rest).map(|(r, n)| (r, Item::Network(n))),
            "vehicle" => self.vehicle(i, rest).map(|(r, v)| (r, Item::Vehicle(v))),
            "road" => self.road(i, rest).map(|(r, v)| (r, Item::Road(v))),
            "optimize" => self.study(i, rest, "optimize").map(|(r, v)| (r, Item::Optimize(v))),
            "search" => self.study(i, rest, "search").map(|(r, v)| (r, Item::Search(v))),
            "sweep" => self.study(i, rest, "sweep").map(|(r, v)| (r, Item::Sweep(v))),
            "check" => self.check(i, rest).map(|(r, v)| (r, Item::Check(v))),
            _ => Err(self.unexpected(i, expected)),
        }
    }

    /// `import "PATH"`, kept aside in `imports`; `None` when the line is not an import.
    fn import(&mut self, i: In<'s>) -> Option<PResult<'s, ()>> {
        let rest = self.keyword(i, "import")?;
        Some((|| {
            let (rest, (path, path_span)) = match inline_ws(rest) {
                r if r.starts_with('"') => self.string(r)?,
                r => return Err(self.unexpected(r, "a quoted path after `import`, e.g. `import \"car.mnet\"`")),
            };
            let span = self.span(i, rest);
            let (rest, ()) = self.end_of_line(rest, "the import")?;
            self.imports.push(Import { path, path_span, span });
            Ok((rest, ()))
        })())
    }

    fn check(&mut self, start: In<'s>, i: In<'s>) -> PResult<'s, Check> {
        let (i, name) = self.declared_name(ws(i), "a check name after `check`")?;
        self.item_name = Some(name.clone());
        let (rest, (assertions, span)) = self.block(start, ws(i), "check", |this, line| this.assertion(line))?;
        Ok((rest, Check { name, assertions, span }))
    }

    /// `OPERAND [OP OPERAND [± TOLERANCE]]`.
    fn assertion(&mut self, i: In<'s>) -> PResult<'s, Assertion> {
        let (rest, lhs) = self.operand(i)?;
        let j = inline_ws(rest);
        let ops = [
            ("<=", CompareOp::AtMost),
            (">=", CompareOp::AtLeast),
            ("==", CompareOp::Equal),
            ("<", CompareOp::Less),
            (">", CompareOp::Greater),
        ];
        let Some((after, op)) = ops.iter().find_map(|(text, op)| j.strip_prefix(text).map(|r| (r, *op))) else {
            return Ok((rest, Assertion { lhs, comparison: None, span: self.span(i, rest) }));
        };
        let op_span = self.span(j, after);
        let (rest, rhs) = self.operand(inline_ws(after))?;
        let (rest, tolerance) = self.tolerance(rest)?;
        let comparison = Comparison { op, op_span, rhs, tolerance };
        Ok((rest, Assertion { lhs, comparison: Some(comparison), span: self.span(i, rest) }))
    }

    /// `± N %` or `± QUANTITY`, if the text goes on with one.
    fn tolerance(&mut self, rest: In<'s>) -> PResult<'s, Option<Tolerance>> {
        let k = inline_ws(rest);
        Ok(match k.strip_prefix('±').or_else(|| k.strip_prefix("+-")) {
            None => (rest, None),
            Some(after) => {
                let t = inline_ws(after);
                let (r, q) = self.quantity(t, "a tolerance such as `1 %` or `0.5 mm` after `±`")?;
                match inline_ws(&t[q.number.len()..]).strip_prefix('%') {
                    Some(r) if q.unit.is_none() => (r, Some(Tolerance::Percent(q.number, self.span(t, r)))),
                    _ => (r, Some(Tolerance::Absolute(q))),
                }
            }
        })
    }

    /// `QUANTITY`, `NAME(arg, …)` or `NUMBER * NAME(arg, …)`.
    fn operand(&mut self, i: In<'s>) -> PResult<'s, Operand> {
        let what = "a measure such as `J1(car)`, a value such as `0.075 m`, or `0.97 * J1(car)`";
        let (rest, factor) = if nom_number(i).is_ok() {
            let (rest, q) = self.quantity(i, what)?;
            match inline_ws(rest).strip_prefix('*') {
                Some(after) if q.unit.is_none() => (inline_ws(after), Some(q)),
                _ => return Ok((rest, Operand::Value(q))),
            }
        } else {
            (i, None)
        };
        let (after, name) = self.expect_ident(rest, what)?;
        let Some(args) = inline_ws(after).strip_prefix('(') else {
            return Err(self.unexpected(inline_ws(after), &format!("`(` and the arguments of `{}`", name.name)));
        };
        let (rest, args) = self.call_args(ws(args))?;
        Ok((rest, Operand::Measure(MeasureCall { factor, name, args, span: self.span(i, rest) })))
    }

    fn param(&mut self, start: In<'s>, i: In<'s>) -> PResult<'s, Param> {
        let (i, name) = self.declared_name(ws(i), "a parameter name after `param`")?;
        self.item_name = Some(name.clone());
        let (i, _) = self.expect_punct(ws(i), "=", "after the parameter name")?;
        let (i, value) = self.quantity(ws(i), "a value such as `24 kN/m`")?;
        let j = ws(i);
        let (i, bounds) = match self.keyword(j, "in") {
            Some(after_in) => {
                let (k, lower) = self.quantity(ws(after_in), "a lower bound after `in`")?;
                let (k, _) = self.expect_punct(ws(k), "..", "between the lower and upper bound")?;
                let (k, upper) = self.quantity(ws(k), "an upper bound after `..`")?;
                let span = self.span(j, k);
                (k, Some(Box::new(Bounds { lower, upper, span })))
            }
            None => (i, None),
        };
        let span = self.span(start, i);
        let (i, ()) = self.end_of_line(i, "the parameter declaration")?;
        Ok((i, Param { name, value, bounds, span }))
    }

    fn network(&mut self, start: In<'s>, i: In<'s>) -> PResult<'s, Network> {
        let (i, name) = self.declared_name(ws(i), "a network name after `network`")?;
        self.item_name = Some(name.clone());
        let i = ws(i);
        let (i, body) = if let Some(rest) = i.strip_prefix('=') {
            let (rest, e) = self.expr(ws(rest))?;
            (rest, NetworkBody::Expr(e))
        } else if let Some(rest) = i.strip_prefix('{') {
            let (rest, g) = self.graph(i, rest)?;
            (rest, NetworkBody::Graph(g))
        } else {
            return Err(self.unexpected(i, "`=` (an expression) or `{` (a netlist) after the network name"));
        };
        let span = self.span(start, i);
        let (i, ()) = self.end_of_line(i, "the network declaration")?;
        Ok((i, Network { name, body, span }))
    }

    fn road(&mut self, start: In<'s>, i: In<'s>) -> PResult<'s, Road> {
        let (i, name) = self.declared_name(ws(i), "a road name after `road`")?;
        self.item_name = Some(name.clone());
        let (i, _) = self.expect_punct(ws(i), "=", "after the road name")?;
        let (mut i, kind) = self.expect_ident(ws(i), "a road profile such as `step(…)` or `bump(…)`")?;
        let mut args = Vec::new();
        let mut path = None;
        if let Some(rest) = inline_ws(i).strip_prefix('(') {
            let mut j = ws(rest);
            if j.starts_with('"') {
                let (r, lit) = self.string(j)?;
                path = Some(lit);
                let r = ws(r);
                j = match r.strip_prefix(',') {
                    Some(r) => ws(r),
                    None => r,
                };
            }
            if let Some(r) = j.strip_prefix(')') {
                i = r;
            } else {
                loop {
                    let (r, key) = self.expect_ident(j, "an argument name such as `height`")?;
                    let (r, _) = self.expect_punct(ws(r), "=", "after the argument name")?;
                    let (r, value) = self.value(ws(r), "a value such as `0.05 m`, or a name")?;
                    args.push((key, value));
                    let r = ws(r);
                    if let Some(r) = r.strip_prefix(',') {
                        j = ws(r);
                    } else if let Some(r) = r.strip_prefix(')') {
                        i = r;
                        break;
                    } else {
                        return Err(self.unexpected(r, "`,` or `)` in the road's arguments"));
                    }
                }
            }
        }
        let span = self.span(start, i);
        let (i, ()) = self.end_of_line(i, "the road declaration")?;
        Ok((i, Road { name, kind, path, args, span }))
    }

    fn vehicle(&mut self, start: In<'s>, i: In<'s>) -> PResult<'s, Vehicle> {
        let (i, name) = self.declared_name(ws(i), "a vehicle name after `vehicle`")?;
        self.item_name = Some(name.clone());
        let (i, _) = self.expect_punct(ws(i), "=", "after the vehicle name")?;
        let (i, model) = self.expect_ident(ws(i), "a vehicle model (`quarter_car` or `half_car`)")?;
        let vehicle = name.name.clone();
        let (rest, (fields, span)) = self.block(start, ws(i), "vehicle", |this, line| {
            let (rest, key) = this.expect_ident(line, "a field name such as `sprung_mass`")?;
            let (rest, _) = this.expect_punct(ws(rest), "=", "after the field name")?;
            let at = ws(rest);
            let (rest, value) = this.value(at, "a value such as `63 kg`, a parameter or a network")?;
            // A network written in place (`strut = spring(…) | damper(…)`): a field names one.
            let after = inline_ws(rest);
            if matches!(value, Value::Name(_)) && (after.starts_with(['(', '|']) || after.starts_with("--")) {
                let end = at.find(['\n', '#']).unwrap_or(at.len());
                let written = at[..end].trim_end();
                let network = format!("{vehicle}_{}", key.name);
                return Err(this.fail(
                    Diagnostic::new(
                        Code::Syntax,
                        format!("a network is written in the field `{}`, which names one declared above", key.name),
                        this.span(at, &at[written.len()..]),
                        "a network written in a vehicle's field",
                    )
                    .with_help(format!(
                        "declare it above the vehicle, `network {network} = {written}`, and write `{} = {network}` here",
                        key.name
                    )),
                ));
            }
            Ok((rest, Field { key, value, span: this.span(line, rest) }))
        })?;
        Ok((rest, Vehicle { name, model, fields, span }))
    }

    /// `optimize NAME { … }` or `search NAME { … }` (`keyword`): lines of `key = term, …`.
    fn study(&mut self, start: In<'s>, i: In<'s>, keyword: &str) -> PResult<'s, Study> {
        let (i, name) = self.declared_name(ws(i), &format!("a name after `{keyword}`"))?;
        self.item_name = Some(name.clone());
        let (rest, (fields, span)) = self.block(start, ws(i), "study", |this, line| {
            let (mut rest, key) = this.expect_ident(line, "a field name such as `vary` or `minimize`")?;
            (rest, _) = this.expect_punct(ws(rest), "=", "after the field name")?;
            let mut terms = Vec::new();
            loop {
                let (r, term) = this.study_term(inline_ws(rest))?;
                terms.push(term);
                match inline_ws(r).strip_prefix(',') {
                    Some(r) => rest = r,
                    None => {
                        rest = r;
                        break;
                    }
                }
            }
            Ok((rest, StudyField { key, terms, span: this.span(line, rest) }))
        })?;
        Ok((rest, Study { name, fields, span }))
    }

    /// `{`, then lines parsed by `line` until a `}` on its own line; returns them and the span
    /// from `start` to the `}`.
    fn block<T>(
        &mut self,
        start: In<'s>,
        i: In<'s>,
        what: &str,
        mut line: impl FnMut(&mut Self, In<'s>) -> PResult<'s, T>,
    ) -> PResult<'s, (Vec<T>, Span)> {
        let Some(rest) = i.strip_prefix('{') else {
            return Err(self.unexpected(i, &format!("`{{` to start the {what}'s fields")));
        };
        let open_span = self.span(i, rest);
        let mut lines = Vec::new();
        // `{ a = 1, b = 2 }` on one line.
        let inline = inline_ws(rest);
        if !(inline.is_empty() || inline.starts_with(['\n', '\r', '#'])) {
            let mut at = inline;
            loop {
                if let Some(after) = at.strip_prefix('}') {
                    let span = self.span(start, after);
                    let (after, ()) = self.end_of_line(after, &format!("the {what} declaration"))?;
                    return Ok((after, (lines, span)));
                }
                let (after, item) = line(self, at)?;
                lines.push(item);
                let after = inline_ws(after);
                at = match after.strip_prefix(',') {
                    Some(r) => inline_ws(r),
                    None if after.starts_with('}') => after,
                    None => {
                        return Err(self.unexpected(after, &format!("`,` or `}}` to close the {what} on this line")));
                    }
                };
            }
        }
        let (mut next, ()) = self.end_of_line(rest, "`{`")?;
        loop {
            let i = ws(next);
            if let Some(rest) = i.strip_prefix('}') {
                let span = self.span(start, rest);
                let (rest, ()) = self.end_of_line(rest, &format!("the {what} declaration"))?;
                return Ok((rest, (lines, span)));
            }
            if i.is_empty() || self.starts_item(i) {
                let (span, found) = self.next_token(i);
                return Err(Fail {
                    diagnostic: Diagnostic::new(
                        Code::Syntax,
                        format!("expected `}}` to close the {what}, found {found}"),
                        span,
                        "expected `}`",
                    )
                    .with_label(open_span, format!("the {what} opened here"))
                    .with_help(format!("end the {what} with `}}` on a line of its own")),
                    resume_at: Some(self.pos(i)),
                });
            }
            let (rest, item) = line(self, i)?;
            lines.push(item);
            let (rest, ()) = self.end_of_line(rest, "the field")?;
            next = rest;
        }
    }

    /// A study term: `NAME`, `QUANTITY` or `NAME(arg, …)`, then optionally `in LO .. HI`,
    /// `<= HI` or `>= LO`.
    fn study_term(&mut self, i: In<'s>) -> PResult<'s, StudyTerm> {
        let what = "a name, a value such as `5 s`, or a measure such as `peak(zs, hump)`";
        let (rest, head) = self.term_head(i, what)?;
        let j = inline_ws(rest);
        // `NAME LO .. HI`: a range of values.
        if matches!(head, TermHead::Name(_)) && nom_number(j).is_ok() {
            let (k, lo) = self.quantity(j, "a lower end")?;
            let (k, _) = self.expect_punct(inline_ws(k), "..", "between the lower and upper end")?;
            let (k, hi) = self.quantity(inline_ws(k), "an upper end after `..`")?;
            let after = inline_ws(k);
            let (k, step) = if let Some(r) = self.keyword(after, "by") {
                let (r, q) = self.quantity(inline_ws(r), "a step after `by`")?;
                (r, Some(Step::By(q)))
            } else if let Some(r) = self.keyword(after, "in") {
                let (r, q) = self.quantity(inline_ws(r), "a number of points after `in`")?;
                (r, Some(Step::Count(q)))
            } else {
                (k, None)
            };
            return Ok((k, StudyTerm { head, limit: Some(Limit::Range(lo, hi, step)), span: self.span(i, k) }));
        }
        let relative = |this: &mut Self, after: In<'s>, at_most: bool| -> PResult<'s, Limit> {
            let after = inline_ws(after);
            let (k, q) = this.quantity(after, "a limit")?;
            match inline_ws(k).strip_prefix('*') {
                Some(r) if q.unit.is_none() => {
                    let (k, reference) = this.term_head(inline_ws(r), "a measure such as `J3(new)` after `*`")?;
                    Ok((k, Limit::Relative { at_most, factor: q, reference }))
                }
                _ => Ok((k, if at_most { Limit::AtMost(q) } else { Limit::AtLeast(q) })),
            }
        };
        let (rest, limit) = if let Some(after) = self.keyword(j, "in") {
            let (k, lo) = self.quantity(inline_ws(after), "a lower limit after `in`")?;
            let (k, _) = self.expect_punct(inline_ws(k), "..", "between the lower and upper limit")?;
            let (k, hi) = self.quantity(inline_ws(k), "an upper limit after `..`")?;
            (k, Some(Limit::Within(lo, hi)))
        } else if let Some(after) = j.strip_prefix("<=") {
            let (k, l) = relative(self, after, true)?;
            (k, Some(l))
        } else if let Some(after) = j.strip_prefix(">=") {
            let (k, l) = relative(self, after, false)?;
            (k, Some(l))
        } else if let Some(after) = j.strip_prefix("==") {
            let (k, q) = self.quantity(inline_ws(after), "a value after `==`")?;
            let (k, tolerance) = self.tolerance(k)?;
            (k, Some(Limit::Equal(q, tolerance)))
        } else {
            (rest, None)
        };
        Ok((rest, StudyTerm { head, limit, span: self.span(i, rest) }))
    }

    /// The head of a study term: `NAME`, `QUANTITY` or `NAME(arg, …)`.
    fn term_head(&mut self, i: In<'s>, what: &str) -> PResult<'s, TermHead> {
        Ok(if let Some((rest, id)) = self.ident(i) {
            match inline_ws(rest).strip_prefix('(') {
                Some(args) => {
                    let (rest, args) = self.call_args(ws(args))?;
                    (rest, TermHead::Call(id, args))
                }
                None => (rest, TermHead::Name(id)),
            }
        } else if nom_number(i).is_ok() {
            let (rest, q) = self.quantity(i, what)?;
            (rest, TermHead::Quantity(q))
        } else {
            return Err(self.unexpected(i, what));
        })
    }

    /// A call's arguments after `(`, through the closing `)`.
    fn call_args(&mut self, mut i: In<'s>) -> PResult<'s, Vec<CallArg>> {
        let mut args = Vec::new();
        if let Some(rest) = i.strip_prefix(')') {
            return Ok((rest, args));
        }
        loop {
            let (rest, arg) = if let Some((rest, id)) = self.ident(i) {
                let after = inline_ws(rest);
                if let Some(r) = after.strip_prefix(':') {
                    let (r, out) = self.expect_ident(inline_ws(r), "an output name after `:`")?;
                    (r, CallArg::Path(id, out))
                } else if let Some(r) = after.strip_prefix('=').filter(|r| !r.starts_with('=')) {
                    let (r, q) = self.quantity(inline_ws(r), &format!("a value for `{}`", id.name))?;
                    (r, CallArg::Named(id, q))
                } else if let Some(r) = after.strip_prefix("<=") {
                    let (r, q) = self.quantity(inline_ws(r), &format!("a bound for `{}`", id.name))?;
                    (r, CallArg::AtMost(id, q))
                } else {
                    (rest, CallArg::Name(id))
                }
            } else {
                let (rest, lo) = self.quantity(i, "an output, a road, `INPUT:OUTPUT` or a value")?;
                match inline_ws(rest).strip_prefix("..") {
                    Some(r) => {
                        let (r, hi) = self.quantity(inline_ws(r), "an upper end after `..`")?;
                        (r, CallArg::Range(lo, hi))
                    }
                    None => (rest, CallArg::Quantity(lo)),
                }
            };
            args.push(arg);
            let r = inline_ws(rest);
            if let Some(r) = r.strip_prefix(',') {
                i = inline_ws(r);
            } else if let Some(r) = r.strip_prefix(')') {
                return Ok((r, args));
            } else {
                return Err(self.unexpected(r, "`,` or `)` in the arguments"));
            }
        }
    }

    /// `N` or `N / D` inside `admittance(…)`; each side is a parenthesised sum or one term.
    fn rational(&mut self, i: In<'s>) -> PResult<'s, Rational> {
        let (i, num) = self.polynomial(ws(i))?;
        let j = ws(i);
        if let Some(rest) = j.strip_prefix('/') {
            let (rest, den) = self.polynomial(ws(rest))?;
            return Ok((rest, Rational { num, den: Some(den) }));
        }
        Ok((i, Rational { num, den: None }))
    }

    fn polynomial(&mut self, i: In<'s>) -> PResult<'s, Vec<Term>> {
        let Some(rest) = i.strip_prefix('(') else {
            let (negative, j) = match i.strip_prefix('-') {
                Some(r) => (true, ws(r)),
                None => (false, i),
            };
            let (rest, t) = self.term(j, negative)?;
            return Ok((rest, vec![t]));
        };
        let mut terms = Vec::new();
        let mut j = ws(rest);
        let mut negative = false;
        if let Some(r) = j.strip_prefix('-') {
            negative = true;
            j = ws(r);
        } else if let Some(r) = j.strip_prefix('+') {
            j = ws(r);
        }
        loop {
            let (r, t) = self.term(j, negative)?;
            terms.push(t);
            let r = ws(r);
            if let Some(r) = r.strip_prefix('+') {
                negative = false;
                j = ws(r);
            } else if let Some(r) = r.strip_prefix('-') {
                negative = true;
                j = ws(r);
            } else if let Some(r) = r.strip_prefix(')') {
                return Ok((r, terms));
            } else {
                return Err(self.unexpected(r, "`+`, `-` or `)` in the polynomial"));
            }
        }
    }

    fn term(&mut self, i: In<'s>, negative: bool) -> PResult<'s, Term> {
        let mut factors = Vec::new();
        let mut j = i;
        loop {
            let what = "a number, a parameter or `s`";
            let (rest, f) = if let Some((rest, id)) = self.ident(j) {
                if id.name == "s" {
                    match rest.strip_prefix('^') {
                        Some(p) => match digit1::<_, nom::error::Error<In>>(p) {
                            Ok((after, d)) if d.len() <= 2 => {
                                (after, Factor::S(d.parse().expect("digits"), self.span(j, after)))
                            }
                            _ => return Err(self.unexpected(p, "a power of `s` from 0 to 99")),
                        },
                        None => (rest, Factor::S(1, id.span)),
                    }
                } else {
                    (rest, Factor::Param(id))
                }
            } else if j.starts_with(|c: char| c.is_ascii_digit() || c == '.') {
                let (rest, n) = nom_number(j).map_err(|_| self.unexpected(j, what))?;
                (rest, Factor::Number(n.to_owned(), self.span(j, rest)))
            } else {
                return Err(self.unexpected(j, what));
            };
            factors.push(f);
            match rest.strip_prefix('*') {
                Some(r) => j = r,
                None => return Ok((rest, Term { negative, factors, span: self.span(i, rest) })),
            }
        }
    }

    fn graph(&mut self, open: In<'s>, i: In<'s>) -> PResult<'s, Graph> {
        let open_span = self.span(open, &open[1..]);
        let mut terminals: Option<Terminals> = None;
        let mut branches = Vec::new();
        let (after_open, ()) = self.end_of_line(i, "`{`")?;
        let mut line = after_open;
        loop {
            let i = ws(line);
            if let Some(rest) = i.strip_prefix('}') {
                return Ok((rest, Graph { terminals, branches, span: open_span.to(self.span(i, rest)) }));
            }
            let starts_item = self.starts_item(i);
            if i.is_empty() || starts_item {
                let (span, found) = self.next_token(i);
                return Err(Fail {
                    diagnostic: Diagnostic::new(
                        Code::Syntax,
                        format!("expected `}}` to close the netlist, found {found}"),
                        span,
                        "expected `}`",
                    )
                    .with_label(open_span, "the netlist opened here")
                    .with_help("end the netlist with `}` on a line of its own"),
                    resume_at: Some(self.pos(i)),
                });
            }
            if self.too_many() {
                return Err(self.unexpected(i, "`}`"));
            }
            let result = if let Some(rest) = self.keyword(i, "terminals") {
                self.terminals(i, rest).map(|(r, t)| {
                    if let Some(first) = &terminals {
                        self.push(
                            Diagnostic::new(
                                Code::Syntax,
                                "a netlist declares its terminals once",
                                t.span,
                                "second `terminals` line",
                            )
                            .with_label(first.span, "first declared here")
                            .with_help("keep one `terminals` line"),
                        );
                    } else {
                        terminals = Some(t);
                    }
                    r
                })
            } else {
                self.branch(i).map(|(r, b)| {
                    branches.push(b);
                    r
                })
            };
            match result.and_then(|r| self.end_of_line(r, "the netlist line")) {
                Ok((r, ())) => line = r,
                Err(fail) => {
                    let at = fail.diagnostic.span().map_or(self.pos(i), |s| self.local(s));
                    self.push(fail.diagnostic);
                    // Resume on the error's own line when the branch ran onto it (say, onto
                    // the closing `}`), else on the next line.
                    let own = self.line_start(at);
                    let resume = if own > self.pos(i) {
                        own
                    } else {
                        self.src[at..].find('\n').map_or(self.src.len(), |n| at + n)
                    };
                    line = &self.src[resume..];
                }
            }
        }
    }

    fn terminals(&mut self, start: In<'s>, i: In<'s>) -> PResult<'s, Terminals> {
        let (i, first) = self.expect_ident(inline_ws(i), "a terminal name after `terminals`")?;
        let (i, _) = self.expect_punct(inline_ws(i), ",", "between the two terminal names")?;
        let (i, second) = self.expect_ident(inline_ws(i), "the second terminal name")?;
        Ok((i, Terminals { first, second, span: self.span(start, i) }))
    }

    fn branch(&mut self, start: In<'s>) -> PResult<'s, Branch> {
        let (i, element) = self.expr(start)?;
        let (i, from) = self.expect_ident(inline_ws(i), "the first node name after the element")?;
        let (i, to) = self.expect_ident(inline_ws(i), "the second node name")?;
        Ok((i, Branch { element, from, to, span: self.span(start, i) }))
    }

    // ---- expressions ----

    /// Parses an expression without recursion: open `(`, `parallel(` and `series(` groups sit
    /// on an explicit stack, so nesting depth costs heap, not call stack.
    fn expr(&mut self, i: In<'s>) -> PResult<'s, Expr> {
        const EXPECTED: &str = "an element such as `spring(k)`, a network name or `(`";
        let mut groups = vec![Group::new(GroupKind::Top, Span::default())];
        let mut i = i;
        loop {
            // An operand is expected here.
            let j = ws(i);
            let operand = if let Some(rest) = j.strip_prefix('(') {
                self.open_group(&mut groups, GroupKind::Paren, self.span(j, rest), j)?;
                i = rest;
                continue;
            } else if let Some((rest, id)) = self.ident(j).filter(|(_, id)| !ITEM_KEYWORDS.contains(&id.name.as_str()))
            {
                let call = inline_ws(rest).strip_prefix('(');
                let element = match id.name.as_str() {
                    "spring" => Some(ElementKind::Spring),
                    "damper" => Some(ElementKind::Damper),
                    "inerter" => Some(ElementKind::Inerter),
                    _ => None,
                };
                match (call, element, id.name.as_str()) {
                    (Some(args), None, "admittance") => {
                        let (args, r) = self.rational(ws(args))?;
                        let after = ws(args);
                        if after.starts_with(['+', '-']) {
                            let (span, _) = self.next_token(after);
                            return Err(self.fail(
                                Diagnostic::new(
                                    Code::Syntax,
                                    "a polynomial of several terms must be in parentheses",
                                    span,
                                    "the polynomial goes on here",
                                )
                                .with_help("wrap it: `admittance((s^2 + s + 1) / (s + 2))`"),
                            ));
                        }
                        let (end, _) = self.expect_punct(after, ")", "to close `admittance(`")?;
                        i = end;
                        Expr { kind: ExprKind::Admittance(r), span: self.span(j, end) }
                    }
                    (Some(args), Some(kind), _) => {
                        let what = format!("a parameter name or a value with a unit inside `{}(…)`", kind.keyword());
                        let (args, value) = self.value(ws(args), &what)?;
                        let (end, _) = self.expect_punct(ws(args), ")", &format!("to close `{}(`", kind.keyword()))?;
                        i = end;
                        Expr { kind: ExprKind::Element(kind, value), span: self.span(j, end) }
                    }
                    (Some(args), None, name @ ("parallel" | "series")) => {
                        let kind = if name == "parallel" { GroupKind::Parallel } else { GroupKind::Series };
                        self.open_group(&mut groups, kind, self.span(j, args), j)?;
                        i = args;
                        continue;
                    }
                    (Some(_), None, _) => {
                        return Err(self.fail(
                            Diagnostic::new(Code::Syntax, format!("`{}` is not an element or a combinator", id.name), id.span, "unknown")
                                .with_help("the elements are `spring(…)`, `damper(…)`, `inerter(…)` and `admittance(…)`; combine them with `parallel(…)`, `series(…)`, `|` and `--`"),
                        ));
                    }
                    (None, _, _) => {
                        i = rest;
                        Expr { span: id.span, kind: ExprKind::Ref(id) }
                    }
                }
            } else if nom_number(j).is_ok() {
                let (span, _) = self.next_token(j);
                return Err(self.fail(
                    Diagnostic::new(Code::Syntax, "a number is not a network", span, "a bare number").with_help(
                        "wrap the value in an element: `spring(24 kN/m)`, `damper(1200 N*s/m)` or `inerter(20 kg)`",
                    ),
                ));
            } else if j.starts_with('|') {
                let (span, _) = self.next_token(j);
                return Err(self.fail(
                    Diagnostic::new(Code::Syntax, "`||` is not an operator", span, "a second `|`")
                        .with_help("parallel is one `|`: `spring(k) | damper(c)`; series is `--`"),
                ));
            } else {
                return Err(self.unexpected(j, EXPECTED));
            };
            groups.last_mut().expect("the top group").series.push(operand);
            // An operator, a separator or a closing parenthesis may follow.
            loop {
                let j = ws(i);
                let group = groups.last_mut().expect("the top group");
                if let Some(rest) = j.strip_prefix('|') {
                    group.end_series();
                    i = rest;
                    break;
                } else if let Some(rest) = j.strip_prefix("--") {
                    i = rest;
                    break;
                } else if let (Some(rest), GroupKind::Parallel | GroupKind::Series) = (j.strip_prefix(','), group.kind)
                {
                    let arg = group.finish();
                    group.args.push(arg);
                    i = rest;
                    break;
                } else if let (Some(rest), GroupKind::Paren | GroupKind::Parallel | GroupKind::Series) =
                    (j.strip_prefix(')'), group.kind)
                {
                    let mut g = groups.pop().expect("an open group");
                    let inner = g.finish();
                    let span = g.open.to(self.span(j, rest));
                    let closed = match g.kind {
                        GroupKind::Paren => Expr { span, ..inner },
                        GroupKind::Parallel | GroupKind::Series => {
                            g.args.push(inner);
                            let kind = if g.kind == GroupKind::Parallel {
                                ExprKind::Parallel(g.args)
                            } else {
                                ExprKind::Series(g.args)
                            };
                            Expr { kind, span }
                        }
                        GroupKind::Top => unreachable!("the top group is never closed"),
                    };
                    groups.last_mut().expect("the top group").series.push(closed);
                    i = rest;
                } else if group.kind == GroupKind::Top {
                    return Ok((i, group.finish()));
                } else {
                    let what = match group.kind {
                        GroupKind::Paren => "`)`".to_owned(),
                        _ => "`,` or `)`".to_owned(),
                    };
                    let open = group.open;
                    let mut f = self.unexpected(j, &what);
                    f.diagnostic = f.diagnostic.with_label(open, "to close this");
                    return Err(f);
                }
            }
        }
    }

    fn open_group(&self, groups: &mut Vec<Group>, kind: GroupKind, open: Span, at: In<'s>) -> Result<(), Fail> {
        if groups.len() > MAX_NESTING {
            let (span, _) = self.next_token(at);
            return Err(self.fail(
                Diagnostic::new(
                    Code::Limit,
                    format!("expression nested more than {MAX_NESTING} levels deep"),
                    span,
                    "too deep",
                )
                .with_help("give inner parts names with `network NAME = …` and use the names"),
            ));
        }
        groups.push(Group::new(kind, open));
        Ok(())
    }

    /// A `"…"` string on one line, without escapes; returns its text and span (quotes included).
    fn string(&mut self, i: In<'s>) -> PResult<'s, (String, Span)> {
        let body = &i[1..];
        let end = body.find(['"', '\n']).filter(|&e| body.as_bytes()[e] == b'"');
        let Some(end) = end else {
            let span = self.span(i, &i[1..]);
            return Err(Fail {
                diagnostic: Diagnostic::new(Code::Syntax, "this string is not closed", span, "opened here")
                    .with_help("close the path with `\"` on the same line"),
                resume_at: None,
            });
        };
        let rest = &body[end + 1..];
        Ok((rest, (body[..end].to_owned(), self.span(i, rest))))
    }

    fn value(&mut self, i: In<'s>, what: &str) -> PResult<'s, Value> {
        if let Some((rest, id)) = self.ident(i) {
            return Ok((rest, Value::Name(id)));
        }
        let (rest, q) = self.quantity(i, what)?;
        Ok((rest, Value::Literal(q)))
    }

    fn quantity(&mut self, i: In<'s>, what: &str) -> PResult<'s, Quantity> {
        let Ok((mut rest, mut number)) = nom_number(i) else {
            return Err(self.unexpected(i, what));
        };
        // An exact fraction, `1/3 N/m`: a denominator of digits right after the slash.
        if let Some(after) = rest.strip_prefix('/')
            && let Ok((r, _)) = digit1::<_, nom::error::Error<In>>(after)
        {
            // `1/3.5` or `1/2e3`: a denominator is digits only.
            if r.starts_with('.')
                || (r.starts_with(['e', 'E'])
                    && r[1..].starts_with(|c: char| c.is_ascii_digit() || c == '-' || c == '+'))
            {
                return Err(self.unexpected(
                    r,
                    "a unit or the end of the value (a fraction's denominator is digits only, as in `1/3`)",
                ));
            }
            number = &i[..i.len() - r.len()];
            rest = r;
        }
        let number_span = self.span(i, rest);
        let after_space = inline_ws(rest);
        let (rest, unit) = match self.unit(after_space)? {
            Some((r, u)) => (r, Some(u)),
            None => (rest, None),
        };
        Ok((rest, Quantity { number: number.to_owned(), number_span, unit, span: self.span(i, rest) }))
    }

    /// A unit, if one starts here. `in` cannot start a unit: it introduces bounds
    /// (inches are written after `/` or `*`, as in `lbf/in`).
    fn unit(&mut self, i: In<'s>) -> Result<Option<(In<'s>, Unit)>, Fail> {
        match self.ident(i) {
            Some((_, id)) if id.name == "in" => return Ok(None),
            None => return Ok(None),
            Some(_) => {}
        }
        let mut factors = Vec::new();
        let (mut rest, first) = self.unit_factor(i, 1)?;
        factors.push(first);
        loop {
            let sign = if rest.starts_with('*') {
                1
            } else if rest.starts_with('/') {
                -1
            } else {
                break;
            };
            let (r, f) = self.unit_factor(&rest[1..], sign)?;
            factors.push(f);
            rest = r;
        }
        Ok(Some((rest, Unit { factors, span: self.span(i, rest) })))
    }

    fn unit_factor(&mut self, i: In<'s>, sign: i32) -> PResult<'s, UnitFactor> {
        let (rest, id) = self.expect_ident(i, "a unit symbol such as `N`, `m`, `s` or `kg`")?;
        let Some(exp) = rest.strip_prefix('^') else {
            return Ok((rest, UnitFactor { symbol: id.name, power: sign, span: id.span }));
        };
        let (neg, digits) = match exp.strip_prefix('-') {
            Some(d) => (true, d),
            None => (false, exp),
        };
        let Ok((after, d)) = digit1::<_, nom::error::Error<In>>(digits) else {
            return Err(self.unexpected(digits, "an integer power after `^`"));
        };
        let span = self.span(i, after);
        let power: i32 = match d.parse::<i32>() {
            Ok(p) if p <= 9 => p,
            _ => {
                return Err(self.fail(
                    Diagnostic::new(Code::BadValue, "unit powers go up to 9", span, "too large")
                        .with_help("write a power from -9 to 9, e.g. `kg*m^2`"),
                ));
            }
        };
        Ok((after, UnitFactor { symbol: id.name, power: sign * if neg { -power } else { power }, span }))
    }
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum GroupKind {
    Top,
    Paren,
    Parallel,
    Series,
}

/// An open group while parsing an expression: the parallel parts finished so far and the
/// series chain being built.
struct Group {
    kind: GroupKind,
    open: Span,
    /// Finished arguments of `parallel(…)` / `series(…)`.
    args: Vec<Expr>,
    parallel: Vec<Expr>,
    series: Vec<Expr>,
}

impl Group {
    fn new(kind: GroupKind, open: Span) -> Group {
        Group { kind, open, args: Vec::new(), parallel: Vec::new(), series: Vec::new() }
    }

    fn combine(mut parts: Vec<Expr>, make: fn(Vec<Expr>) -> ExprKind) -> Expr {
        if parts.len() == 1 {
            return parts.pop().expect("one part");
        }
        let span = parts[0].span.to(parts[parts.len() - 1].span);
        Expr { kind: make(parts), span }
    }

    fn end_series(&mut self) {
        let chain = std::mem::take(&mut self.series);
        self.parallel.push(Group::combine(chain, ExprKind::Series));
    }

    fn finish(&mut self) -> Expr {
        self.end_series();
        Group::combine(std::mem::take(&mut self.parallel), ExprKind::Parallel)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ok(src: &str) -> File {
        let p = parse(src);
        assert!(p.diagnostics.is_empty(), "{src}: {:#?}", p.diagnostics);
        p.tree
    }
    fn errors(src: &str) -> Vec<String> {
        parse(src).diagnostics.into_iter().map(|d| d.message).collect()
    }

    #[test]
    fn a_network_written_in_a_vehicle_field_says_what_to_write() {
        let src = "vehicle car = quarter_car {\n  sprung_mass = 63 kg\n  strut = spring(24 kN/m) | damper(c) # the strut\n  unsprung_mass = 12 kg\n}\n";
        let p = parse(src);
        assert_eq!(p.diagnostics.len(), 1, "{:#?}", p.diagnostics);
        let d = &p.diagnostics[0];
        assert!(d.message.contains("field `strut`"), "{}", d.message);
        assert_eq!(
            d.help.as_deref(),
            Some(
                "declare it above the vehicle, `network car_strut = spring(24 kN/m) | damper(c)`, and write `strut = car_strut` here"
            )
        );
        assert_eq!(&src[d.span().unwrap().range()], "spring(24 kN/m) | damper(c)");
        // A series written in place, and a plain name, which is right.
        assert_eq!(errors("vehicle car = quarter_car {\n  strut = a -- b\n}\n").len(), 1);
        assert!(ok("vehicle car = quarter_car {\n  strut = base\n}\n").items.len() == 1);
    }

    #[test]
    fn precedence_series_binds_tighter() {
        let f = ok("network n = spring(k) | damper(c) -- inerter(b)\n");
        let Item::Network(n) = &f.items[0] else { panic!() };
        let NetworkBody::Expr(e) = &n.body else { panic!() };
        let ExprKind::Parallel(parts) = &e.kind else { panic!("{e:?}") };
        assert!(matches!(parts[0].kind, ExprKind::Element(ElementKind::Spring, _)));
        assert!(matches!(&parts[1].kind, ExprKind::Series(s) if s.len() == 2));
    }

    #[test]
    fn units_and_bounds() {
        let f = ok("param c = 1.2 kN*s/m in 1e3 Ns/m .. 1400 N*s/m  # damping\nparam r = 100 lbf/in\n");
        let Item::Param(p) = &f.items[0] else { panic!() };
        assert_eq!(p.value.number, "1.2");
        let u = p.value.unit.as_ref().unwrap();
        let syms: Vec<_> = u.factors.iter().map(|f| (f.symbol.as_str(), f.power)).collect();
        assert_eq!(syms, [("kN", 1), ("s", 1), ("m", -1)]);
        assert!(p.bounds.is_some());
        let Item::Param(r) = &f.items[1] else { panic!() };
        assert_eq!(r.value.unit.as_ref().unwrap().factors[1].symbol, "in");
    }

    #[test]
    fn keywords_are_contextual() {
        ok("network series = spring(k) -- spring(k)\nnetwork parallel = series | series(series, series)\n");
    }

    #[test]
    fn recovers_and_reports_every_error() {
        let src = "param = 3\nnetwork a = spring(k) |\nparam ok = 1\nnetwork b = spring(\nparam ok2 = 2\n";
        let p = parse(src);
        let errs: Vec<_> = p.diagnostics.iter().map(|d| d.message.clone()).collect();
        assert_eq!(errs.len(), 3, "{errs:?}");
        assert_eq!(p.tree.items.len(), 2, "both good parameters survive");
        assert!(errs[0].contains("a parameter name"));
    }

    #[test]
    fn graph_lines_recover_individually() {
        let src = "network g {\n  terminals a, b\n  spring(k) a\n  damper(c) a b\n  inerter(\n}\n";
        let p = parse(src);
        assert_eq!(p.diagnostics.len(), 2, "{:#?}", p.diagnostics);
        assert!(p.diagnostics[1].message.contains("inside `inerter(…)`, found `}`"));
        assert!(p.tree.items.is_empty(), "a netlist with errors is left out");
        assert_eq!(p.tree.broken[0].name, "g", "but its name is kept");
    }

    #[test]
    fn nesting_limit() {
        let deep = |n: usize| format!("network n = {}spring(k){}\n", "(\n".repeat(n), ")\n".repeat(n));
        ok(&deep(512));
        let errs = errors(&deep(10_000));
        assert_eq!(errs.len(), 1);
        assert!(errs[0].contains("nested more than"));
    }

    #[test]
    fn long_lines_are_refused() {
        let errs = errors(&"x".repeat(MAX_LINE_BYTES + 1));
        assert!(errs[0].contains("bytes long"), "{errs:?}");
    }

    #[test]
    fn quantities_for_overrides() {
        let q = parse_quantity(" 25 kN/m ").unwrap();
        assert_eq!(q.number, "25");
        assert!(parse_quantity("25 kN/m x").is_err());
        assert!(parse_quantity("").is_err());
        // A number that ends the text keeps every digit.
        for text in ["1.5", "-0.25", ".5", "2.", "1.5e-3", "7"] {
            assert_eq!(parse_quantity(text).unwrap().number, text);
        }
    }
}
