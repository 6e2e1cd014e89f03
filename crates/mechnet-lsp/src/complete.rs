//! Completion: what fits where the cursor is, read from the text before it (which may not
//! parse yet) and from the declarations that compiled.

use lsp_types::{CompletionItem, CompletionItemKind, Position};
use mechnet::stages::network::{self as network, VehicleModel, models, units};
use mechnet::stages::syntax::ast::{ElementKind, Item};

use crate::world::Analysis;

/// Where the cursor is, as far as completion is concerned.
#[derive(Debug)]
enum Place {
    /// After a number: a unit.
    Unit,
    /// At a field's key inside a vehicle's block, of this model when known.
    Field(Option<VehicleModel>),
    /// At a field's value inside a vehicle's block.
    FieldValue(Option<&'static models::Field>),
    /// Inside a check, study, search or sweep: measures and declared names.
    Measure,
    /// In a network's expression or netlist: element kinds, networks, parameters.
    Network,
    /// At the start of a declaration.
    Item,
    /// Anywhere else: declared names.
    Name,
}

/// The completions at `position`.
pub(crate) fn complete(analysis: &Analysis, position: Position) -> Vec<CompletionItem> {
    let text = analysis.text();
    let offset = analysis.local(position);
    if crate::hover::in_comment(text, offset) {
        return Vec::new();
    }
    let place = place(analysis, text, offset);
    let items = &analysis.inspection.items;
    let names = |keep: &dyn Fn(&Item) -> bool| -> Vec<CompletionItem> {
        (items.iter()).filter(|i| keep(i)).map(|i| item(&i.name().name, name_kind(i), i.kind_name())).collect()
    };
    match place {
        Place::Unit => unit_spellings().map(|u| item(u, CompletionItemKind::UNIT, "unit")).collect(),
        Place::Field(model) => {
            let models: Vec<VehicleModel> = model.map_or(VehicleModel::ALL.to_vec(), |m| vec![m]);
            let mut out: Vec<CompletionItem> = Vec::new();
            for m in models {
                for f in m.description().fields {
                    if !out.iter().any(|i| i.label == f.name) {
                        out.push(item(f.name, CompletionItemKind::FIELD, &field_detail(f)));
                    }
                }
            }
            out
        }
        Place::FieldValue(Some(models::Field { kind: models::FieldKind::Strut, .. })) => {
            names(&|i| matches!(i, Item::Network(_)))
        }
        Place::FieldValue(_) => {
            let mut out = names(&|i| matches!(i, Item::Param(_) | Item::Vehicle(_)));
            out.extend(VehicleModel::ALL.iter().map(|m| item(m.keyword(), CompletionItemKind::CLASS, "model")));
            out
        }
        Place::Measure => {
            let mut out: Vec<CompletionItem> = network::every_measure()
                .map(|m| {
                    let detail = network::measures::MeasureDescription::find(m).map_or("measure", |d| d.summary);
                    item(m, CompletionItemKind::FUNCTION, detail)
                })
                .collect();
            out.extend(names(&|i| matches!(i, Item::Param(_) | Item::Network(_) | Item::Vehicle(_) | Item::Road(_))));
            out
        }
        Place::Network => {
            let mut out: Vec<CompletionItem> = (ElementKind::ALL.into_iter())
                .map(|k| item(k.keyword(), CompletionItemKind::KEYWORD, "element"))
                .chain(["parallel", "series", "terminals"].map(|k| item(k, CompletionItemKind::KEYWORD, "keyword")))
                .collect();
            out.extend(names(&|i| matches!(i, Item::Param(_) | Item::Network(_))));
            out
        }
        Place::Item => mechnet::stages::syntax::ITEM_KEYWORDS
            .iter()
            .map(|k| item(k, CompletionItemKind::KEYWORD, "declaration"))
            .collect(),
        Place::Name => names(&|_| true),
    }
}

fn item(label: &str, kind: CompletionItemKind, detail: &str) -> CompletionItem {
    CompletionItem { label: label.to_owned(), kind: Some(kind), detail: Some(detail.to_owned()), ..Default::default() }
}

fn name_kind(item: &Item) -> CompletionItemKind {
    match item {
        Item::Param(_) => CompletionItemKind::CONSTANT,
        Item::Network(_) => CompletionItemKind::FUNCTION,
        Item::Vehicle(_) => CompletionItemKind::STRUCT,
        Item::Road(_) => CompletionItemKind::VALUE,
        Item::Optimize(_) | Item::Search(_) | Item::Sweep(_) | Item::Check(_) => CompletionItemKind::EVENT,
    }
}

fn field_detail(f: &models::Field) -> String {
    match f.kind {
        models::FieldKind::Quantity(d) => format!("{} ({})", d.describe(), d.si_unit()),
        models::FieldKind::Strut => "a network".to_owned(),
    }
}

/// The unit spellings the language documents, each checked to resolve.
fn unit_spellings() -> impl Iterator<Item = &'static str> {
    let listed = units::KNOWN_UNITS.split(';').next().unwrap_or("");
    listed.split([',', '(', ')']).map(|u| u.trim().trim_start_matches("or ")).filter(|u| {
        !u.is_empty() && mechnet::ast_quantity(&format!("1 {u}")).is_ok_and(|q| units::resolve_quantity(&q).is_ok())
    })
}

/// Where `offset` of `text` is: read from the text before it.
fn place(analysis: &Analysis, text: &str, offset: usize) -> Place {
    let before = &text[..offset];
    let partial = before.trim_end_matches(|c: char| c.is_ascii_alphanumeric() || c == '_' || c == '/' || c == '*');
    let line = &partial[partial.rfind('\n').map_or(0, |i| i + 1)..];
    let line = line.split('#').next().unwrap_or(line);
    if crate::hover::after_number(text, partial.len()) && !line.trim().is_empty() {
        return Place::Unit;
    }
    // The innermost block the cursor is in: the last unclosed `{`, and the line that opens it.
    let mut depth = 0usize;
    let mut open = None;
    for (i, c) in before.char_indices().rev() {
        match c {
            '}' => depth += 1,
            '{' if depth == 0 => {
                open = Some(i);
                break;
            }
            '{' => depth -= 1,
            _ => {}
        }
    }
    // The words of the line that opens the block, each with its offset.
    let header = |at: usize| {
        let start = text[..at].rfind('\n').map_or(0, |i| i + 1);
        let line = &text[start..at];
        line.split_whitespace()
            .map(|w| (w.to_owned(), start + w.as_ptr() as usize - line.as_ptr() as usize))
            .collect::<Vec<(String, usize)>>()
    };
    let words = open.map(header);
    let first = words.as_ref().and_then(|w| w.first()).map(|(w, _)| w.as_str());
    match (words.as_ref(), first) {
        (Some(words), Some("vehicle")) => {
            // `vehicle NAME = MODEL {`: the model, or the vehicle it derives from.
            let model = words.get(3).and_then(|(m, at)| model_of(analysis, m, *at));
            match line.split_once('=') {
                None => Place::Field(model),
                Some((key, _)) => {
                    let key = key.trim();
                    let field = model
                        .map_or(VehicleModel::ALL.to_vec(), |m| vec![m])
                        .into_iter()
                        .find_map(|m| m.description().field(key));
                    Place::FieldValue(field)
                }
            }
        }
        (Some(_), Some("network")) => Place::Network,
        (Some(_), Some("check" | "optimize" | "search" | "sweep")) => Place::Measure,
        (Some(_), _) => Place::Name,
        (None, _) if line.trim().is_empty() => Place::Item,
        (None, _) if line.trim_start().starts_with("network") => Place::Network,
        (None, _) => Place::Name,
    }
}

/// The model a vehicle block's `MODEL` (the word `word` at byte `at` of the root file) names:
/// a model keyword, or a vehicle it derives from, followed through the names lowering
/// resolved (a chain of derivations is at most as long as the file's vehicles).
fn model_of(analysis: &Analysis, word: &str, at: usize) -> Option<VehicleModel> {
    if let Some(m) = VehicleModel::from_keyword(word) {
        return Some(m);
    }
    let inspection = &analysis.inspection;
    let base = inspection.sources.files.first().map_or(0, |f| f.base);
    let mut declaration = inspection.declaration_at(base + at as u32)?;
    for _ in 0..inspection.items.len() {
        let Some(Item::Vehicle(v)) = inspection.item(declaration) else {
            return None;
        };
        if let Some(m) = VehicleModel::from_keyword(&v.model.name) {
            return Some(m);
        }
        declaration = inspection.declaration_at(v.model.span.start)?;
    }
    None
}
