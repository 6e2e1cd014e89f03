//! Go to definition, find references, rename, and the outline.

use std::collections::HashMap;

use lsp_types::{DocumentSymbol, Location, Position, Range, SymbolKind, TextEdit, Url, WorkspaceEdit};
use mechnet::stages::syntax::ast::Item;

use crate::world::{Analysis, World};

/// Where the name at `position` is declared, or the file an `import` there names.
pub(crate) fn definition(analysis: &Analysis, position: Position) -> Option<Location> {
    let offset = analysis.offset(position);
    let inspection = &analysis.inspection;
    if let Some(import) = inspection.imports.iter().find(|i| i.path_span.start <= offset && offset <= i.path_span.end) {
        // The path resolved against the folder of the file that holds the import, as the
        // program read it.
        let importer = inspection.sources.file_at(import.span.start)?;
        let folder = std::path::Path::new(&importer.path).parent().unwrap_or(std::path::Path::new(""));
        let path = mechnet::lexically_normal(&folder.join(&import.path));
        return Some(Location::new(analysis.uri(&path.display().to_string())?, Range::default()));
    }
    analysis.location(inspection.declaration_at(offset)?)
}

/// Every occurrence of the name at `position`, across the open documents.
pub(crate) fn references(world: &World, analysis: &Analysis, position: Position, declaration: bool) -> Vec<Location> {
    let Some(at) = analysis.inspection.declaration_at(analysis.offset(position)) else {
        return Vec::new();
    };
    let mut all = world.occurrences(analysis, at);
    if !declaration && let Some(decl) = analysis.location(at) {
        all.retain(|l| *l != decl);
    }
    all
}

/// The range of the name at `position`, when it can be renamed.
pub(crate) fn prepare_rename(analysis: &Analysis, position: Position) -> Option<Range> {
    let offset = analysis.offset(position);
    let inspection = &analysis.inspection;
    let declaration = inspection.declaration_at(offset)?;
    let at = (inspection.occurrences(declaration).into_iter()).find(|s| s.start <= offset && offset <= s.end)?;
    Some(analysis.location(at)?.range)
}

/// Why a name cannot be the new name of a declaration.
#[derive(Debug, thiserror::Error)]
pub(crate) enum RenameError {
    #[error("no declared name is here: put the cursor on a parameter, network, vehicle, road or study")]
    NoName,
    #[error("`{0}` is not a name: a name is a letter or `_` followed by letters, digits and `_`")]
    NotAName(String),
    #[error("`{0}` is a keyword of the language: choose another name")]
    Keyword(String),
    #[error("`{0}` is declared already: names share one namespace, so choose another")]
    Taken(String),
    #[error("`{0}` is a word the language reads itself ({1}): choose another name")]
    Reserved(String, &'static str),
    #[error("renaming to `{0}` would change what the file means ({1}): choose another name")]
    ChangesMeaning(String, String),
}

/// The words the language reads in places where a name may stand, so that no declaration
/// should take them: what each is.
fn reserved(word: &str) -> Option<&'static str> {
    use mechnet::stages::network::{VehicleModel, every_measure};
    if word == "s" {
        return Some("the Laplace variable of an admittance");
    }
    if VehicleModel::ALL.iter().any(|m| m.keyword() == word) {
        return Some("a vehicle model");
    }
    if every_measure().any(|m| m == word) {
        return Some("a measure");
    }
    ["flat", "cosine", "half_sine", "trapezoid"].contains(&word).then_some("a road's profile or shape")
}

/// The edits that rename the declaration at `position` and every use of it to `new_name`.
pub(crate) fn rename(
    world: &World,
    analysis: &Analysis,
    position: Position,
    new_name: &str,
) -> Result<WorkspaceEdit, RenameError> {
    let declaration = analysis.inspection.declaration_at(analysis.offset(position)).ok_or(RenameError::NoName)?;
    let mut chars = new_name.chars();
    let identifier = chars.next().is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_');
    if !identifier {
        return Err(RenameError::NotAName(new_name.to_owned()));
    }
    if mechnet::ast_keywords().any(|k| k == new_name) {
        return Err(RenameError::Keyword(new_name.to_owned()));
    }
    if let Some(what) = reserved(new_name) {
        return Err(RenameError::Reserved(new_name.to_owned(), what));
    }
    if analysis.inspection.items.iter().any(|i| i.name().name == new_name) {
        return Err(RenameError::Taken(new_name.to_owned()));
    }
    let edits: Vec<(Location, String)> =
        world.occurrences(analysis, declaration).into_iter().map(|l| (l, new_name.to_owned())).collect();
    // Every program that holds the declaration, compiled again with the edits: each of its
    // uses still resolves, no use resolves that did not (an undeclared use of the new name
    // would be captured), and nothing is reported that was not (what goes away may).
    for program in world.programs_with(analysis, declaration) {
        let Some(after) = program.root_uri().and_then(|root| world.inspect_edited(&root, &program.edited(&edits)))
        else {
            continue;
        };
        let before = &program.inspection;
        if after.uses.len() != before.uses.len() {
            let why = format!("{} uses of names resolve before, {} after", before.uses.len(), after.uses.len());
            return Err(RenameError::ChangesMeaning(new_name.to_owned(), why));
        }
        let mut was: Vec<&str> = before.diagnostics.iter().map(|d| d.code.as_str()).collect();
        for d in &after.diagnostics {
            match was.iter().position(|c| *c == d.code.as_str()) {
                Some(i) => {
                    was.swap_remove(i);
                }
                None => {
                    let why = format!("it would be reported: {}", d.message);
                    return Err(RenameError::ChangesMeaning(new_name.to_owned(), why));
                }
            }
        }
    }
    let mut changes: HashMap<Url, Vec<TextEdit>> = HashMap::new();
    for (location, new) in edits {
        changes.entry(location.uri).or_default().push(TextEdit::new(location.range, new));
    }
    Ok(WorkspaceEdit::new(changes))
}

/// The outline of the root file: each declaration with its kind.
#[allow(deprecated)] // `DocumentSymbol::deprecated` must be written, though deprecated.
pub(crate) fn symbols(analysis: &Analysis) -> Vec<DocumentSymbol> {
    let inspection = &analysis.inspection;
    let root = inspection.sources.files.first();
    let in_root =
        |start: u32| root.is_some_and(|r| inspection.sources.file_at(start).is_some_and(|f| f.base == r.base));
    (inspection.items.iter())
        .filter(|item| in_root(item.span().start))
        .filter_map(|item| {
            let range = analysis.location(item.span())?.range;
            let selection_range = analysis.location(item.name().span)?.range;
            Some(DocumentSymbol {
                name: item.name().name.clone(),
                detail: Some(item.kind_name().to_owned()),
                kind: symbol_kind(item),
                tags: None,
                deprecated: None,
                range,
                selection_range,
                children: None,
            })
        })
        .collect()
}

/// The protocol's nearest kind of symbol for each kind of declaration.
fn symbol_kind(item: &Item) -> SymbolKind {
    match item {
        Item::Param(_) => SymbolKind::CONSTANT,
        Item::Network(_) => SymbolKind::FUNCTION,
        Item::Vehicle(_) => SymbolKind::STRUCT,
        Item::Road(_) => SymbolKind::OBJECT,
        Item::Optimize(_) | Item::Search(_) | Item::Sweep(_) => SymbolKind::EVENT,
        Item::Check(_) => SymbolKind::INTERFACE,
    }
}
