//! Lowering: names resolved in one namespace, parameters evaluated (with overrides), every
//! network expanded into a validated two-terminal multigraph. This module declares the names
//! and runs the stages in order; each kind of declaration lowers in its own submodule.

mod check;
mod element;
mod network;
mod parameter;
mod road;
mod search;
mod study;
mod sweep;
mod vehicle;

pub use check::every_measure;
pub use search::{MAX_POSITIVE_REAL_DEGREE, MAX_SEARCH_ELEMENTS};
pub use study::MAX_RSM_VARIABLES;

use std::collections::HashMap;

use mechnet_syntax::ast::{self, Item};
use mechnet_syntax::limits::MAX_FILE_ELEMENTS;
use mechnet_syntax::{Code, Diagnostic, Span};

use crate::ir::{Network, Parameter, Road, Study, Vehicle};
use crate::suggest::suggest;
use crate::units::Dimension;

/// An override of a parameter's value from outside the file (`--set NAME=VALUE`, or the
/// Python package's `set={NAME: VALUE}`); `value` may carry a unit.
#[derive(Clone, PartialEq, Eq, Debug)]
pub struct Override {
    /// The parameter.
    pub name: String,
    /// The new value as written, e.g. `25 kN/m` or `25000`.
    pub value: String,
    /// How the caller wrote it, so that messages quote it so.
    pub spelling: Spelling,
}

/// How an [`Override`] was written.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Spelling {
    /// `--set NAME=VALUE` on the command line.
    Flag,
    /// `set={"NAME": VALUE}` in Python.
    Mapping,
}

impl Override {
    /// `--set NAME=VALUE`.
    pub fn flag(name: impl Into<String>, value: impl Into<String>) -> Override {
        Override { name: name.into(), value: value.into(), spelling: Spelling::Flag }
    }

    /// The override as its caller wrote it, e.g. `--set k=25kN/m` or `set={"k": "25kN/m"}`.
    pub fn written(&self) -> String {
        match self.spelling {
            Spelling::Flag => format!("--set {}={}", self.name, self.value),
            Spelling::Mapping => format!("set={{{:?}: {:?}}}", self.name, self.value),
        }
    }

    /// An example of the form, for help texts.
    fn example(&self) -> &'static str {
        match self.spelling {
            Spelling::Flag => "`--set k=25kN/m`",
            Spelling::Mapping => "`set={\"k\": \"25 kN/m\"}` or `set={\"k\": 25e3}` (SI)",
        }
    }
}

/// The resolved content of a file.
#[derive(Clone, Debug, Default)]
pub struct Lowered {
    /// Parameters that resolved, in source order.
    pub parameters: Vec<Parameter>,
    /// Networks that lowered without error, in source order.
    pub networks: Vec<Network>,
    /// Vehicles whose fields resolved, in source order.
    pub vehicles: Vec<Vehicle>,
    /// Roads that resolved, in source order.
    pub roads: Vec<Road>,
    /// Optimisation studies that resolved, in source order.
    pub studies: Vec<Study>,
    /// Checks that resolved, in source order.
    pub checks: Vec<crate::ir::Check>,
    /// Network searches that resolved, in source order.
    pub searches: Vec<crate::ir::Search>,
    /// Parameter sweeps that resolved, in source order.
    pub sweeps: Vec<crate::ir::Sweep>,
    /// Every use of a declared name that resolved, in source order: what an editor's
    /// definition, references and rename read.
    pub uses: Vec<NameUse>,
}

/// A name used where a declaration is referred to, and the declaration it resolved to.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub struct NameUse {
    /// The name as written at the use.
    pub at: Span,
    /// The name in its declaration.
    pub declaration: Span,
}

/// What a name refers to.
#[derive(Clone, Copy)]
enum Entry {
    /// Index into the parameter list.
    Param(usize),
    /// Index into the file's items.
    Network(usize),
    /// Index into the file's items.
    Vehicle(usize),
    /// Index into the file's items.
    Road(usize),
    /// Index into the file's items.
    Study(usize),
    /// Index into the file's items.
    Check(usize),
    /// Declared, but unusable because of an earlier error (already reported).
    Broken,
}

impl Entry {
    /// What kind of declaration (`None` for one broken by an earlier error).
    fn kind(self) -> Option<Kind> {
        match self {
            Entry::Param(_) => Some(Kind::Parameter),
            Entry::Network(_) => Some(Kind::Network),
            Entry::Vehicle(_) => Some(Kind::Vehicle),
            Entry::Road(_) => Some(Kind::Road),
            Entry::Study(_) => Some(Kind::Study),
            Entry::Check(_) => Some(Kind::Check),
            Entry::Broken => None,
        }
    }

    /// The file item it names, for a declaration other than a parameter.
    fn item(self) -> Option<usize> {
        match self {
            Entry::Network(i) | Entry::Vehicle(i) | Entry::Road(i) | Entry::Study(i) | Entry::Check(i) => Some(i),
            Entry::Param(_) | Entry::Broken => None,
        }
    }

    /// What kind of declaration, in words.
    fn word(self) -> &'static str {
        self.kind().map_or("declaration", Kind::word)
    }
}

/// The kinds of declaration a name can have.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Kind {
    Parameter,
    Network,
    Vehicle,
    Road,
    Study,
    Check,
}

impl Kind {
    fn word(self) -> &'static str {
        match self {
            Kind::Parameter => "parameter",
            Kind::Network => "network",
            Kind::Vehicle => "vehicle",
            Kind::Road => "road",
            Kind::Study => "study",
            Kind::Check => "check",
        }
    }
}

/// Resolves a parsed file. Returns what resolved, and a diagnostic for everything that did not.
/// `files` holds the text of each file the source names (a road's `table("…")`), keyed by the
/// path as written; reading them is the caller's job.
pub fn lower(file: &ast::File, overrides: &[Override], files: &Files) -> (Lowered, Vec<Diagnostic>) {
    let mut l = Lowerer {
        file,
        files,
        names: HashMap::new(),
        params: Vec::new(),
        diags: Vec::new(),
        lowered: HashMap::new(),
        uses: Vec::new(),
        unit_overrides: Vec::new(),
        set_from: HashMap::new(),
        warned: std::collections::HashSet::new(),
        negative: std::collections::HashSet::new(),
        derived: HashMap::new(),
        network_ids: HashMap::new(),
        vehicle_ids: HashMap::new(),
        road_ids: HashMap::new(),
        resolved: std::cell::RefCell::new(Vec::new()),
    };
    l.declare();
    l.apply_overrides(overrides);
    let order = l.network_order();
    // What the file's networks hold, named networks shared: the work of reducing them all.
    let mut held = 0usize;
    for item in order {
        let Item::Network(decl) = &file.items[item] else {
            continue;
        };
        if let Some(net) = l.network(decl) {
            held += net.graph.edge_count();
            if held > MAX_FILE_ELEMENTS {
                l.diags.push(
                    Diagnostic::new(
                        Code::Limit,
                        format!("the file's networks hold more than {MAX_FILE_ELEMENTS} elements by `{}`", net.name),
                        decl.name.span,
                        "over the limit here",
                    )
                    .with_help("mechnet reduces up to 1000000 elements per file; split the file"),
                );
                break;
            }
            l.lowered.insert(item, net);
        }
    }
    // Each lowered network's handle: its place among them in source order.
    let mut items: Vec<usize> = l.lowered.keys().copied().collect();
    items.sort_unstable();
    l.network_ids = items.into_iter().enumerate().map(|(id, item)| (item, crate::handle::NetworkId::new(id))).collect();
    // A named network's handle was its item's index while the networks lowered; now it is
    // its place (a network names only networks that lowered before it).
    for network in l.lowered.values_mut() {
        for element in network.graph.edge_weights_mut() {
            if let crate::ir::ElementValue::Network { network, .. } = &mut element.value {
                *network = l.network_ids[&network.index()];
            }
        }
    }
    // The items that own their name, in source order (a second declaration of a name was
    // reported in `declare`), each kind lowered after the kinds it refers to.
    let owned: Vec<(usize, &Item)> = (file.items.iter().enumerate())
        .filter(|(i, item)| l.names.get(item.name().name.as_str()).is_some_and(|(e, _)| e.item() == Some(*i)))
        .collect();
    // Each vehicle and road that lowered, with its handle by item, so that a name resolves to
    // its handle through the namespace.
    let mut vehicles: Vec<Vehicle> = Vec::new();
    for &(i, item) in &owned {
        if let Item::Vehicle(v) = item
            && let Some(vehicle) = l.vehicle(v)
        {
            l.vehicle_ids.insert(i, crate::handle::VehicleId::new(vehicles.len()));
            vehicles.push(vehicle);
        }
    }
    let mut roads: Vec<Road> = Vec::new();
    for &(i, item) in &owned {
        if let Item::Road(r) = item
            && let Some(road) = l.road(r, &roads)
        {
            l.road_ids.insert(i, crate::handle::RoadId::new(roads.len()));
            roads.push(road);
        }
    }
    let (mut studies, mut searches, mut sweeps, mut checks) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for (_, item) in &owned {
        match item {
            Item::Optimize(s) => studies.extend(l.study(s, &vehicles, &roads)),
            Item::Search(s) => searches.extend(l.search(s, &vehicles, &roads)),
            Item::Sweep(s) => sweeps.extend(l.sweep(s, &vehicles, &roads)),
            Item::Check(c) => checks.extend(l.check(c, &vehicles, &roads)),
            _ => {}
        }
    }
    l.settle_dimensions();
    let mut networks: Vec<(usize, Network)> = l.lowered.into_iter().collect();
    networks.sort_by_key(|(i, _)| *i);
    let lowered = Lowered {
        parameters: l.params,
        networks: networks.into_iter().map(|(_, n)| n).collect(),
        vehicles,
        roads,
        studies,
        checks,
        searches,
        sweeps,
        uses: Vec::new(),
    };
    let mut uses = l.resolved.into_inner();
    uses.sort_unstable_by_key(|u| (u.at.start, u.at.end));
    uses.dedup();
    let mut diags = l.diags;
    diags.sort_by_key(|d| d.span().map_or(u32::MAX, |s| s.start));
    (Lowered { uses, ..lowered }, diags)
}

/// The text of files a source refers to, keyed by the path as written in the source.
pub type Files = std::collections::BTreeMap<String, String>;

struct Lowerer<'a> {
    file: &'a ast::File,
    files: &'a Files,
    names: HashMap<&'a str, (Entry, Span)>,
    params: Vec<Parameter>,
    diags: Vec<Diagnostic>,
    /// Lowered networks by item index.
    lowered: HashMap<usize, Network>,
    /// Uses of parameters declared without a unit: the parameter, the dimension the use
    /// needs, where. The first in the file fixes the parameter's dimension.
    uses: Vec<(usize, Dimension, Span)>,
    /// `--set` values with a unit for parameters declared without one, checked once the
    /// parameter's dimension is known.
    unit_overrides: Vec<(usize, Dimension, String)>,
    /// Each overridden parameter's override, as its caller wrote it (for messages).
    set_from: HashMap<usize, String>,
    /// Where an `implausible` warning was given (a parameter's declaration, or a value).
    warned: std::collections::HashSet<Span>,
    /// Parameters (by declaration) already reported as negative element values.
    negative: std::collections::HashSet<Span>,
    /// Each derived vehicle's model and fields, by the span of its name ([`Lowerer::derivation`]).
    derived: HashMap<Span, Option<(ast::Ident, Vec<ast::Field>)>>,
    /// Each lowered network's handle, by item index (set once every network is lowered).
    network_ids: HashMap<usize, crate::handle::NetworkId>,
    /// Each lowered vehicle's handle, by item index (set as the vehicles lower).
    vehicle_ids: HashMap<usize, crate::handle::VehicleId>,
    /// Each lowered road's handle, by item index (set as the roads lower, in source order).
    road_ids: HashMap<usize, crate::handle::RoadId>,
    /// Each use of a name that resolved ([`Lowerer::lookup`]).
    resolved: std::cell::RefCell<Vec<NameUse>>,
}

impl<'a> Lowerer<'a> {
    /// What the name `id` refers to, its use recorded (a declaration broken by an error too, so
    /// that renaming it renames its uses): every reference to a declaration is resolved here.
    fn lookup(&self, id: &ast::Ident) -> Option<(Entry, Span)> {
        let found = self.names.get(id.name.as_str()).copied();
        if let Some((_, declaration)) = found {
            self.resolved.borrow_mut().push(NameUse { at: id.span, declaration });
        }
        found
    }

    /// The vehicle `id` names, when it is one that lowered.
    fn vehicle_id(&self, id: &ast::Ident) -> Option<crate::handle::VehicleId> {
        match self.lookup(id) {
            Some((Entry::Vehicle(item), _)) => self.vehicle_ids.get(&item).copied(),
            _ => None,
        }
    }

    /// The road `id` names, when it is one that lowered (above the one lowering now).
    fn road_id(&self, id: &ast::Ident) -> Option<crate::handle::RoadId> {
        match self.lookup(id) {
            Some((Entry::Road(item), _)) => self.road_ids.get(&item).copied(),
            _ => None,
        }
    }

    fn declare(&mut self) {
        // Reserved exactly: a file may be a million parameters, and a doubled vector's slack
        // would be a third of its memory.
        self.params.reserve_exact(self.file.items.iter().filter(|i| matches!(i, Item::Param(_))).count());
        for (index, item) in self.file.items.iter().enumerate() {
            let name = item.name();
            if let Some((_, first)) = self.names.get(name.name.as_str()) {
                self.diags.push(
                    Diagnostic::new(
                        Code::DuplicateName,
                        format!("`{}` is declared twice", name.name),
                        name.span,
                        "declared again here",
                    )
                    .with_label(*first, "first declared here")
                    .with_help(
                        "rename one of them: parameters, networks and everything else in a file and the files it imports share one namespace",
                    ),
                );
                continue;
            }
            let entry = match item {
                Item::Param(p) => match self.parameter(p) {
                    Some(param) => {
                        self.params.push(param);
                        Entry::Param(self.params.len() - 1)
                    }
                    None => Entry::Broken,
                },
                Item::Network(_) => Entry::Network(index),
                Item::Vehicle(_) => Entry::Vehicle(index),
                Item::Road(_) => Entry::Road(index),
                Item::Optimize(_) | Item::Search(_) | Item::Sweep(_) => Entry::Study(index),
                Item::Check(_) => Entry::Check(index),
            };
            self.names.insert(&name.name, (entry, name.span));
        }
        for b in &self.file.broken {
            self.names.entry(&b.name).or_insert((Entry::Broken, b.span));
        }
    }

    /// Reports `id`, used where a declaration of kind `wanted` is needed: either it is not
    /// declared (a close name of that kind is suggested, else `undeclared` is the help), or
    /// it is declared as another kind, which the message names and points at (`instead`
    /// gives the help for that kind). A name broken by an earlier error is not reported again.
    fn misnamed(&mut self, id: &ast::Ident, wanted: Kind, undeclared: String, instead: impl Fn(Kind) -> String) {
        let found = self.lookup(id);
        let d = match found.and_then(|(entry, at)| Some((entry.kind()?, at))) {
            Some((kind, at)) => {
                let (real, wanted) = (kind.word(), wanted.word());
                let help = instead(kind);
                let help = if help.is_empty() { format!("name a {wanted} here") } else { help };
                Diagnostic::new(
                    Code::WrongKind,
                    format!("`{}` is a {real}, not a {wanted}", id.name),
                    id.span,
                    format!("a {real}"),
                )
                .with_label(at, format!("`{}` is declared as a {real} here", id.name))
                .with_help(help)
            }
            None if found.is_some() => return, // broken: reported already
            None => {
                let mut names: Vec<&str> =
                    self.names.iter().filter(|(_, (e, _))| e.kind() == Some(wanted)).map(|(n, _)| *n).collect();
                names.sort_unstable();
                let help = suggest(&id.name, names, || undeclared);
                Diagnostic::new(
                    Code::UndefinedName,
                    format!("no {} named `{}`", wanted.word(), id.name),
                    id.span,
                    "not declared",
                )
                .with_help(help)
            }
        };
        self.diags.push(d);
    }
}
