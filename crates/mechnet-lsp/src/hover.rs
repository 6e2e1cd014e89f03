//! Hover: what a name refers to (a parameter's value, a network's Q(s), a vehicle's poles), or
//! what a keyword, a model, a field, a measure or a unit means.

use lsp_types::{Hover, HoverContents, MarkupContent, MarkupKind, Position};
use mechnet::report::Written;
use mechnet::stages::network::{self as network, VehicleModel, models, units};
use mechnet::stages::syntax::ast::{ElementKind, Item};

use crate::world::Analysis;

/// The hover at `position`: markdown, with the range of the word it describes.
pub(crate) fn hover(analysis: &Analysis, position: Position) -> Option<Hover> {
    let offset = analysis.offset(position);
    let text = analysis.text();
    let local = analysis.local(position);
    if in_comment(text, local) {
        return None;
    }
    let word = word_at(text, local)?;
    let inspection = &analysis.inspection;
    let (value, range) = match inspection.declaration_at(offset).and_then(|d| inspection.item(d)) {
        Some(item) => (declared(analysis, item), word),
        None => documented(text, word)?,
    };
    Some(Hover {
        contents: HoverContents::Markup(MarkupContent { kind: MarkupKind::Markdown, value }),
        range: Some(analysis.root_range(range)),
    })
}

/// Whether byte `at` of `text` is inside a comment: after a `#` on its line that no string
/// holds.
pub(crate) fn in_comment(text: &str, at: usize) -> bool {
    let line = &text[text[..at].rfind('\n').map_or(0, |i| i + 1)..at];
    let mut quoted = false;
    for c in line.chars() {
        match c {
            '"' => quoted = !quoted,
            '#' if !quoted => return true,
            _ => {}
        }
    }
    false
}

/// The identifier around byte `at`.
pub(crate) fn word_at(text: &str, at: usize) -> Option<std::ops::Range<usize>> {
    let part = |c: char| c.is_ascii_alphanumeric() || c == '_';
    let start = text[..at].char_indices().rev().take_while(|&(_, c)| part(c)).last().map_or(at, |(i, _)| i);
    let end = text[at..].char_indices().find(|&(_, c)| !part(c)).map_or(text.len(), |(i, _)| at + i);
    (start < end && !text[start..].starts_with(|c: char| c.is_ascii_digit())).then_some(start..end)
}

/// What a declared name is.
fn declared(analysis: &Analysis, item: &Item) -> String {
    let inspection = &analysis.inspection;
    let name = &item.name().name;
    let head = format!("```mnet\n{} {name}\n```\n", keyword_of(item));
    let body = match item {
        Item::Param(_) => match inspection.parameters().iter().find(|p| p.span == item.span()) {
            Some(p) => parameter(p),
            None => "its value does not resolve: see the diagnostics".to_owned(),
        },
        Item::Network(_) => match inspection.networks().iter().find(|n| n.network.span == item.span()) {
            Some(n) => network_text(n),
            None => "not reduced: the file has an error in it or in a network it names".to_owned(),
        },
        Item::Vehicle(_) => {
            let compiled =
                inspection.module.as_ref().and_then(|m| m.vehicles().iter().find(|v| v.vehicle.span == item.span()));
            match compiled {
                Some(v) => vehicle_text(v),
                None => "not built: the file has errors (its poles show once it compiles)".to_owned(),
            }
        }
        Item::Road(_) | Item::Optimize(_) | Item::Search(_) | Item::Sweep(_) | Item::Check(_) => {
            let first = analysis.inspection.sources.text(item.span()).lines().next().unwrap_or("").to_owned();
            format!("a {} declared as `{}`", item.kind_name(), first.trim())
        }
    };
    head + &body
}

/// The keyword that declares an item.
fn keyword_of(item: &Item) -> &'static str {
    match item {
        Item::Param(_) => "param",
        Item::Network(_) => "network",
        Item::Vehicle(_) => "vehicle",
        Item::Road(_) => "road",
        Item::Optimize(_) => "optimize",
        Item::Search(_) => "search",
        Item::Sweep(_) => "sweep",
        Item::Check(_) => "check",
    }
}

fn parameter(p: &network::Parameter) -> String {
    let mut out = format!("value **{}**", units::format_si(&p.value, p.dimension));
    if let Some(d) = p.dimension {
        out.push_str(&format!(" ({})", d.describe()));
    }
    if let Some((lo, hi)) = &p.bounds {
        out.push_str(&format!(
            "\n\nbounds {} .. {}",
            units::format_si(lo, p.dimension),
            units::format_si(hi, p.dimension)
        ));
    }
    if p.overridden {
        out.push_str("\n\n(overridden)");
    }
    out
}

/// A network's structure, Q(s), exact verdict and static stiffness.
fn network_text(n: &mechnet::CompiledNetwork) -> String {
    let a = &n.reduction.admittance;
    let elements = n.network.element_count();
    let mut out =
        format!("{}, {elements} element{}\n\n", n.reduction.structure.as_str(), if elements == 1 { "" } else { "s" });
    let (numeric, written) = mechnet::report::admittance_text(&a.exact);
    match &a.symbolic {
        Some(Ok(s)) => out.push_str(&format!("```\nQ(s) = {}\n     = {numeric}\n```\n", s.display())),
        _ => out.push_str(&format!("```\nQ(s) = {numeric}\n```\n")),
    }
    match written {
        Written::Monic => {}
        Written::Integers => out.push_str("\n(exact integer coefficients: the monic form's decimals do not terminate)\n"),
        Written::Rounded => out.push_str(
            "\n(**coefficients rounded to f64**: `mechnet compile --json` has them exactly, as num_exact and den_exact)\n",
        ),
        Written::BeyondF64 => {
            out.push_str("\n(exact integer coefficients: the monic form exceeds the range of f64)\n")
        }
    }
    let verdict = mechnet::stages::eval::positive_real(&a.exact);
    out.push_str(&format!("\n**{}** (decided exactly)", verdict.describe()));
    match a.exact.static_stiffness() {
        Some(k) => out.push_str(&format!(
            "\n\nstatic stiffness {} (lim s→0 of s·Q(s))",
            units::format_si(&k, Some(units::Dimension::STIFFNESS))
        )),
        None => out.push_str("\n\nno static stiffness: Q(s) has a multiple pole at s = 0"),
    }
    out
}

/// A vehicle's model, exact stability and poles with their natural frequencies (certified
/// once, and kept with the vehicle until the file changes).
fn vehicle_text(v: &mechnet::CompiledVehicle) -> String {
    let model = v.vehicle.model.description();
    let mut out = format!("{} ({}), {} states", model.keyword, model.summary, v.model.a.nrows());
    let (stability, poles) = match v.certified() {
        Ok(certified) => certified,
        Err(d) => return out + &format!("\n\nnot analysed: {}", d.message),
    };
    out.push_str(&format!("\n\n**{}** (decided exactly)\n\n", stability.stability.as_str()));
    out.push_str("| pole (1/s) | natural frequency | damping ratio |\n|---|---|---|\n");
    for p in poles.iter().filter(|p| p.im >= 0.0) {
        let pole = if p.im == 0.0 { format!("{:.4}", p.re) } else { format!("{:.4} ± {:.4}j", p.re, p.im) };
        let (hz, zeta) = if p.im == 0.0 {
            ("—".to_owned(), "(real)".to_owned())
        } else {
            (format!("{:.3} Hz", p.hz()), p.damping_ratio().map_or("—".into(), |z| format!("{z:.4}")))
        };
        out.push_str(&format!("| {pole} | {hz} | {zeta} |\n"));
    }
    out
}

/// What a word that names no declaration means (a unit after a number, a keyword, a model, a
/// field, a measure), and the text it describes (a whole unit, such as `N*s/m`).
fn documented(text: &str, word: std::ops::Range<usize>) -> Option<(String, std::ops::Range<usize>)> {
    let unit = unit_at(text, word.clone());
    if after_number(text, unit.start) {
        return Some((unit_doc(&text[unit.clone()])?, unit));
    }
    Some((word_doc(&text[word.clone()])?, word))
}

/// What a word of the language means.
fn word_doc(w: &str) -> Option<String> {
    if let Some(model) = VehicleModel::from_keyword(w) {
        let d = model.description();
        let fields: Vec<&str> = d.fields.iter().map(|f| f.name).collect();
        return Some(format!("`{}`: {}\n\nfields: {}", d.keyword, d.summary, fields.join(", ")));
    }
    if let Some(kind) = ElementKind::ALL.into_iter().find(|k| k.keyword() == w) {
        let (admittance, dimension) = match kind {
            ElementKind::Spring => ("k/s", units::Dimension::STIFFNESS),
            ElementKind::Damper => ("c", units::Dimension::DAMPING),
            ElementKind::Inerter => ("b·s", units::Dimension::MASS),
        };
        return Some(format!(
            "`{w}(VALUE)`: an element of admittance {admittance}; its value is a {} in {}",
            dimension.describe(),
            dimension.si_unit()
        ));
    }
    if let Some(m) = network::measures::MeasureDescription::find(w) {
        return Some(format!("`{}{}`: {}\n\ne.g. `{}`", m.keyword, m.arguments, m.summary, m.example));
    }
    if let Some((model, field)) = VehicleModel::ALL.iter().find_map(|m| Some((m, m.description().field(w)?))) {
        let what = match field.kind {
            models::FieldKind::Quantity(d) => format!("a {} ({})", d.describe(), d.si_unit()),
            models::FieldKind::Strut => "a network's name: the strut".to_owned(),
        };
        return Some(format!("`{w}`: a field of `{}` and other models; {what}", model.keyword()));
    }
    keyword_doc(w).map(|d| format!("`{w}`: {d}"))
}

/// Whether the text at `start` follows a number (a unit does): digits that end no name.
pub(crate) fn after_number(text: &str, start: usize) -> bool {
    let before = text[..start].trim_end_matches(' ');
    let number = before.trim_end_matches(|c: char| c.is_ascii_digit() || c == '.');
    // `1.2e4 kN`: an exponent's digits, after its `e` and sign.
    let number = match number.strip_suffix(['+', '-']).unwrap_or(number).strip_suffix(['e', 'E']) {
        Some(mantissa)
            if mantissa.ends_with(|c: char| c.is_ascii_digit() || c == '.') && number.len() < before.len() =>
        {
            mantissa.trim_end_matches(|c: char| c.is_ascii_digit() || c == '.')
        }
        _ => number,
    };
    number.len() < before.len() && !number.ends_with(|c: char| c.is_ascii_alphanumeric() || c == '_')
}

/// The whole unit expression the word at `word` is part of, e.g. `N*s/m`.
fn unit_at(text: &str, word: std::ops::Range<usize>) -> std::ops::Range<usize> {
    let part = |c: char| c.is_ascii_alphanumeric() || matches!(c, '*' | '/' | '^' | '_' | 'µ');
    let start =
        text[..word.start].char_indices().rev().take_while(|&(_, c)| part(c)).last().map_or(word.start, |(i, _)| i);
    let start = start + text[start..].find(|c: char| !c.is_ascii_digit() && c != '.').unwrap_or(0);
    let end = text[word.end..].char_indices().find(|&(_, c)| !part(c)).map_or(text.len(), |(i, _)| word.end + i);
    let trimmed = text[start..end].trim_end_matches(['*', '/']);
    start..start + trimmed.len()
}

fn unit_doc(unit: &str) -> Option<String> {
    let q = mechnet::ast_quantity(&format!("1 {unit}")).ok()?;
    let (value, dimension) = units::resolve_quantity(&q).ok()?;
    let dimension = dimension?;
    Some(format!(
        "`{unit}`: a unit of {}; 1 {unit} = {}",
        dimension.describe(),
        units::format_si(&value, Some(dimension))
    ))
}

/// What a keyword of the language does.
fn keyword_doc(word: &str) -> Option<&'static str> {
    Some(match word {
        "param" => "`param NAME = QUANTITY [in LO .. HI]` declares a parameter, with optional bounds",
        "network" => "`network NAME = EXPR` (or `{ … }`, a netlist) declares a two-terminal network",
        "vehicle" => "`vehicle NAME = MODEL { key = value … }` declares a vehicle model with its struts",
        "road" => "`road NAME = KIND(key = value, …)` declares a road profile",
        "optimize" => "`optimize NAME { … }` declares an optimisation study",
        "search" => "`search NAME { … }` declares a search over networks for a vehicle's strut",
        "sweep" => "`sweep NAME { … }` declares measures over a grid of parameter values",
        "check" => "`check NAME { assertion … }` declares requirements that `mechnet check` enforces",
        "import" => "`import \"PATH\"` brings every declaration of another file into this one's namespace",
        "terminals" => "`terminals A B` names a netlist's two terminals",
        "parallel" => "`parallel(a, b, …)`: elements side by side (also written `a | b`)",
        "series" => "`series(a, b, …)`: elements end to end (also written `a -- b`)",
        "positive_real" => "`positive_real(NETWORK)`: the exact verdict that Q(s) is positive-real (passive)",
        "stable" => "`stable(VEHICLE)`: the exact verdict that every pole is in the open left half-plane",
        _ => return None,
    })
}
