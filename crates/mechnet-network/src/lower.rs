//! Lowering: names resolved in one namespace, parameters evaluated (with overrides), every
//! network expanded into a validated two-terminal multigraph.

mod check;
mod search;
mod study;
mod sweep;

pub use study::MAX_RSM_VARIABLES;

use std::collections::{HashMap, HashSet};

use mechnet_algebra::BigRational;
use mechnet_syntax::ast::{self, ElementKind as AstKind, Expr, ExprKind, Item, NetworkBody, Value};
use mechnet_syntax::limits::{MAX_ELEMENTS, MAX_FILE_ELEMENTS};
use mechnet_syntax::{Code, Diagnostic, Span, parse_quantity};
use num_traits::Signed;
use petgraph::graph::{NodeIndex, UnGraph};

use crate::ir::{
    BumpShape, Element, ElementKind, ElementValue, FieldSource, Form, Network, Node, Parameter, PolyTerm, Road,
    RoadProfile, Study, Vehicle, VehicleModel,
};
use crate::models::{Field, FieldKind, StrutPosition};
use crate::suggest::suggest;
use crate::units::{Dimension, format_si, resolve_quantity};

/// A `--set NAME=VALUE` override of a parameter's value; `value` may carry a unit.
#[derive(Clone, PartialEq, Eq, Debug)]
pub struct Override {
    /// The parameter.
    pub name: String,
    /// The new value as written, e.g. `25 kN/m` or `25000`.
    pub value: String,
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

/// A derived vehicle's fields: its base's, each replaced by a field of its own with the same
/// key, then its own others in order (its own repeats are kept, to be reported).
fn over(mut fields: Vec<ast::Field>, own: &[ast::Field]) -> Vec<ast::Field> {
    let mut replaced = vec![false; fields.len()];
    for f in own {
        let slot = (0..replaced.len()).find(|&i| !replaced[i] && fields[i].key.name == f.key.name);
        match slot {
            Some(i) => {
                fields[i] = f.clone();
                replaced[i] = true;
            }
            None => fields.push(f.clone()),
        }
    }
    fields
}

fn quantity_name(kind: AstKind) -> &'static str {
    match kind {
        AstKind::Spring => "stiffness",
        AstKind::Damper => "damping",
        AstKind::Inerter => "inertance",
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
        warned: std::collections::HashSet::new(),
        negative: std::collections::HashSet::new(),
        derived: HashMap::new(),
        network_ids: HashMap::new(),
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
    let vehicles: Vec<Vehicle> = file
        .items
        .iter()
        .enumerate()
        .filter_map(|(i, item)| match item {
            Item::Vehicle(v) if matches!(l.names.get(v.name.name.as_str()), Some((Entry::Vehicle(j), _)) if *j == i) => {
                l.vehicle(v)
            }
            _ => None,
        })
        .collect();
    let mut roads: Vec<Road> = Vec::new();
    for (i, item) in file.items.iter().enumerate() {
        if let Item::Road(r) = item
            && matches!(l.names.get(r.name.name.as_str()), Some((Entry::Road(j), _)) if *j == i)
            && let Some(road) = l.road(r, &roads)
        {
            roads.push(road);
        }
    }
    let mut studies = Vec::new();
    for (i, item) in file.items.iter().enumerate() {
        if let Item::Optimize(s) = item
            && matches!(l.names.get(s.name.name.as_str()), Some((Entry::Study(j), _)) if *j == i)
            && let Some(study) = l.study(s, &vehicles, &roads)
        {
            studies.push(study);
        }
    }
    let mut searches = Vec::new();
    for (i, item) in file.items.iter().enumerate() {
        if let Item::Search(s) = item
            && matches!(l.names.get(s.name.name.as_str()), Some((Entry::Study(j), _)) if *j == i)
            && let Some(search) = l.search(s, &vehicles, &roads)
        {
            searches.push(search);
        }
    }
    let mut sweeps = Vec::new();
    for (i, item) in file.items.iter().enumerate() {
        if let Item::Sweep(s) = item
            && matches!(l.names.get(s.name.name.as_str()), Some((Entry::Study(j), _)) if *j == i)
            && let Some(sweep) = l.sweep(s, &vehicles, &roads)
        {
            sweeps.push(sweep);
        }
    }
    let mut checks = Vec::new();
    for (i, item) in file.items.iter().enumerate() {
        if let Item::Check(c) = item
            && matches!(l.names.get(c.name.name.as_str()), Some((Entry::Check(j), _)) if *j == i)
            && let Some(check) = l.check(c, &vehicles, &roads)
        {
            checks.push(check);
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
    };
    let mut diags = l.diags;
    diags.sort_by_key(|d| d.span().map_or(u32::MAX, |s| s.start));
    (lowered, diags)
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
    /// Where an `implausible` warning was given (a parameter's declaration, or a value).
    warned: std::collections::HashSet<Span>,
    /// Parameters (by declaration) already reported as negative element values.
    negative: std::collections::HashSet<Span>,
    /// Each derived vehicle's model and fields, by the span of its name ([`Lowerer::derivation`]).
    derived: HashMap<Span, Option<(ast::Ident, Vec<ast::Field>)>>,
    /// Each lowered network's handle, by item index (set once every network is lowered).
    network_ids: HashMap<usize, crate::handle::NetworkId>,
}

impl<'a> Lowerer<'a> {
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

    fn parameter(&mut self, p: &ast::Param) -> Option<Parameter> {
        let (value, mut dim) = self.resolve(&p.value)?;
        let mut bounds = None;
        if let Some(b) = &p.bounds {
            let (lower, ldim) = self.resolve(&b.lower)?;
            let (upper, udim) = self.resolve(&b.upper)?;
            for (q, d, which) in [(&b.lower, ldim, "lower bound"), (&b.upper, udim, "upper bound")] {
                match (dim, d) {
                    (Some(v), Some(d)) if v != d => {
                        self.diags.push(
                            Diagnostic::new(
                                Code::WrongDimension,
                                format!(
                                    "the {which} of `{}` is {}, but its value is {}",
                                    p.name.name,
                                    d.describe(),
                                    v.describe()
                                ),
                                q.span,
                                "wrong dimension",
                            )
                            .with_label(p.value.span, "the value")
                            .with_help("write the bounds in a unit of the same dimension as the value"),
                        );
                        return None;
                    }
                    (None, Some(d)) => dim = Some(d),
                    _ => {}
                }
            }
            if lower > upper {
                self.diags.push(
                    Diagnostic::new(
                        Code::OutOfBounds,
                        format!("the bounds of `{}` are reversed", p.name.name),
                        b.span,
                        "lower bound above upper bound",
                    )
                    .with_help("write the smaller bound first: `in LOW .. HIGH`"),
                );
                return None;
            }
            if value < lower || value > upper {
                self.diags.push(
                    Diagnostic::new(
                        Code::OutOfBounds,
                        format!(
                            "`{}` = {} lies outside its bounds {} .. {}",
                            p.name.name,
                            format_si(&value, dim),
                            format_si(&lower, dim),
                            format_si(&upper, dim)
                        ),
                        p.value.span,
                        "outside the bounds",
                    )
                    .with_label(b.span, "bounds declared here")
                    .with_help("change the value or widen the bounds"),
                );
                return None;
            }
            bounds = Some((lower, upper));
        }
        Some(Parameter { name: p.name.name.clone(), value, dimension: dim, bounds, overridden: false, span: p.span })
    }

    fn resolve(&mut self, q: &ast::Quantity) -> Option<(BigRational, Option<Dimension>)> {
        resolve_quantity(q).map_err(|d| self.diags.push(d)).ok()
    }

    fn apply_overrides(&mut self, overrides: &[Override]) {
        for o in overrides {
            let what = format!("--set {}={}", o.name, o.value);
            let fail = |message: String| Diagnostic::unlocated(Code::BadOverride, format!("{what}: {message}"));
            let index = match self.names.get(o.name.as_str()) {
                Some((Entry::Param(i), _)) => *i,
                Some((Entry::Broken, _)) => continue,
                Some((
                    entry
                    @ (Entry::Network(_) | Entry::Vehicle(_) | Entry::Road(_) | Entry::Study(_) | Entry::Check(_)),
                    _,
                )) => {
                    let what = entry.word();
                    self.diags.push(
                        fail(format!("`{}` is a {what}, not a parameter", o.name))
                            .with_help("--set changes parameters only"),
                    );
                    continue;
                }
                None => {
                    let names = self.params.iter().map(|p| p.name.as_str());
                    let help = suggest(&o.name, names, || {
                        format!(
                            "the parameters are: {}",
                            self.params.iter().map(|p| format!("`{}`", p.name)).collect::<Vec<_>>().join(", ")
                        )
                    });
                    self.diags.push(fail(format!("no parameter named `{}`", o.name)).with_help(help));
                    continue;
                }
            };
            let resolved = parse_quantity(&o.value).and_then(|q| resolve_quantity(&q));
            let (value, dim) = match resolved {
                Ok(v) => v,
                Err(d) => {
                    self.diags
                        .push(fail(d.message).with_help("write a number with an optional unit, e.g. `--set k=25kN/m`"));
                    continue;
                }
            };
            let p = &self.params[index];
            if let (None, Some(d)) = (p.dimension, dim) {
                self.unit_overrides.push((index, d, what.clone()));
            }
            if let (Some(pd), Some(d)) = (p.dimension, dim)
                && pd != d
            {
                let d = fail(format!("`{}` is {}, but the value is {}", p.name, pd.describe(), d.describe()))
                    .with_label(p.span, "declared here")
                    .with_help(format!("give the value in a unit of {}", pd.describe()));
                self.diags.push(d);
                continue;
            }
            if let Some((lo, hi)) = &p.bounds
                && (&value < lo || &value > hi)
            {
                let d = fail(format!(
                    "{} lies outside the bounds {} .. {} of `{}`",
                    format_si(&value, p.dimension),
                    format_si(lo, p.dimension),
                    format_si(hi, p.dimension),
                    p.name
                ))
                .with_label(p.span, "bounds declared here")
                .with_help("choose a value within the bounds, or widen them in the file");
                self.diags.push(d);
                continue;
            }
            let p = &mut self.params[index];
            p.value = value;
            p.overridden = true;
        }
    }

    /// Network items in dependency order (each after the networks it names). Networks in a
    /// reference cycle are reported and left out.
    fn network_order(&mut self) -> Vec<usize> {
        let deps: HashMap<usize, Vec<(usize, Span)>> = self
            .file
            .items
            .iter()
            .enumerate()
            .filter_map(|(i, item)| match item {
                Item::Network(n) if matches!(self.names.get(n.name.name.as_str()), Some((Entry::Network(j), _)) if *j == i) => {
                    Some((i, self.references(n)))
                }
                _ => None,
            })
            .collect();
        let mut keys: Vec<usize> = deps.keys().copied().collect();
        keys.sort_unstable();
        // Iterative depth-first search: 0 unvisited, 1 on the stack, 2 done.
        let mut state: HashMap<usize, u8> = HashMap::new();
        let mut in_cycle = std::collections::HashSet::new();
        let mut order = Vec::new();
        for &root in &keys {
            if state.contains_key(&root) {
                continue;
            }
            let mut stack: Vec<(usize, usize)> = vec![(root, 0)];
            state.insert(root, 1);
            while let Some(&mut (node, ref mut next)) = stack.last_mut() {
                let edges = &deps[&node];
                if *next == edges.len() {
                    stack.pop();
                    state.insert(node, 2);
                    order.push(node);
                    continue;
                }
                let (child, _) = edges[*next];
                *next += 1;
                match state.get(&child) {
                    None => {
                        state.insert(child, 1);
                        stack.push((child, 0));
                    }
                    Some(1) => {
                        let from = stack.iter().position(|&(n, _)| n == child).expect("on the stack");
                        let cycle: Vec<usize> = stack[from..].iter().map(|&(n, _)| n).collect();
                        self.report_cycle(&cycle, &deps);
                        in_cycle.extend(cycle);
                    }
                    _ => {}
                }
            }
        }
        order.retain(|i| !in_cycle.contains(i));
        order
    }

    fn report_cycle(&mut self, cycle: &[usize], deps: &HashMap<usize, Vec<(usize, Span)>>) {
        let name = |i: usize| self.file.items[i].name().name.clone();
        let reference =
            |from: usize, to: usize| deps[&from].iter().find(|(c, _)| *c == to).map(|(_, s)| *s).expect("edge");
        let first = reference(cycle[cycle.len() - 1], cycle[0]);
        let d = if cycle.len() == 1 {
            Diagnostic::new(
                Code::ReferenceCycle,
                format!("network `{}` refers to itself", name(cycle[0])),
                first,
                "refers to itself",
            )
        } else {
            let names: Vec<String> = cycle.iter().map(|&i| format!("`{}`", name(i))).collect();
            let mut d = Diagnostic::new(
                Code::ReferenceCycle,
                format!("networks {} refer to each other in a cycle", names.join(", ")),
                first,
                format!("`{}` refers to `{}`", name(cycle[cycle.len() - 1]), name(cycle[0])),
            );
            for w in cycle.windows(2) {
                d = d.with_label(reference(w[0], w[1]), format!("`{}` refers to `{}`", name(w[0]), name(w[1])));
            }
            d
        };
        self.diags
            .push(d.with_help("a network cannot contain itself; break the cycle by writing one of them out in full"));
    }

    /// The networks a declaration names, with where it names them.
    fn references(&self, n: &ast::Network) -> Vec<(usize, Span)> {
        let mut stack: Vec<&Expr> = match &n.body {
            NetworkBody::Expr(e) => vec![e],
            NetworkBody::Graph(g) => g.branches.iter().map(|b| &b.element).collect(),
        };
        let mut out = Vec::new();
        while let Some(e) = stack.pop() {
            match &e.kind {
                ExprKind::Parallel(parts) | ExprKind::Series(parts) => stack.extend(parts),
                ExprKind::Ref(id) => {
                    if let Some((Entry::Network(i), _)) = self.names.get(id.name.as_str()) {
                        out.push((*i, id.span));
                    }
                }
                ExprKind::Element(..) | ExprKind::Admittance(_) => {}
            }
        }
        out
    }

    fn network(&mut self, decl: &'a ast::Network) -> Option<Network> {
        let mut graph = UnGraph::<Node, Element>::new_undirected();
        let mut ok = true;
        let (top, bottom, form) = match &decl.body {
            NetworkBody::Expr(e) => {
                let top = graph.add_node(Node::default());
                let bottom = graph.add_node(Node::default());
                self.expr(e, top, bottom, &mut graph, &mut ok);
                (top, bottom, Form::Expression)
            }
            NetworkBody::Graph(g) => {
                let (top, bottom) = self.netlist(decl, g, &mut graph, &mut ok)?;
                (top, bottom, Form::Netlist)
            }
        };
        let network = Network { name: decl.name.name.clone(), span: decl.span, form, graph, top, bottom };
        // Named networks are shared, not copied, but what a network stands for bounds the
        // degree of its Q(s): the limit applies to it expanded.
        if ok && network.element_count() > MAX_ELEMENTS {
            self.diags.push(
                Diagnostic::new(
                    Code::Limit,
                    format!("`{}` has more than {MAX_ELEMENTS} elements once the networks it names are expanded", network.name),
                    decl.name.span,
                    "too many elements",
                )
                .with_help("mechnet reduces networks of up to 100000 elements; check for networks that name each other many times over"),
            );
            return None;
        }
        ok.then_some(network)
    }

    fn netlist(
        &mut self,
        decl: &ast::Network,
        g: &'a ast::Graph,
        graph: &mut UnGraph<Node, Element>,
        ok: &mut bool,
    ) -> Option<(NodeIndex, NodeIndex)> {
        let name = &decl.name.name;
        let Some(t) = &g.terminals else {
            self.diags.push(
                Diagnostic::new(
                    Code::MissingTerminal,
                    format!("netlist `{name}` has no `terminals` line"),
                    g.span,
                    "no terminals declared",
                )
                .with_help("add a line `terminals top, bottom` naming the two nodes the network is measured between"),
            );
            return None;
        };
        if t.first.name == t.second.name {
            self.diags.push(
                Diagnostic::new(
                    Code::MissingTerminal,
                    format!("the terminals of `{name}` are the same node"),
                    t.span,
                    "both terminals are the same",
                )
                .with_help("name two different nodes"),
            );
            return None;
        }
        let mut nodes: HashMap<&str, (NodeIndex, Span)> = HashMap::new();
        let mut node = |id: &'a ast::Ident, graph: &mut UnGraph<Node, Element>| {
            nodes
                .entry(id.name.as_str())
                .or_insert_with(|| (graph.add_node(Node { name: Some(id.name.clone()) }), id.span))
                .0
        };
        let top = node(&t.first, graph);
        let bottom = node(&t.second, graph);
        // The netlist's own topology: branch i joins ends[i].
        let mut ends = Vec::new();
        for b in &g.branches {
            let (from, to) = (node(&b.from, graph), node(&b.to, graph));
            if from == to {
                self.diags.push(
                    Diagnostic::new(
                        Code::DisconnectedNode,
                        format!("both ends of this element are node `{}`, so it carries no force", b.from.name),
                        b.span,
                        "joins a node to itself",
                    )
                    .with_help("connect the element between two different nodes"),
                );
                *ok = false;
                continue;
            }
            self.expr(&b.element, from, to, graph, ok);
            ends.push((from, to, b));
        }
        let span_of: HashMap<NodeIndex, (&str, Span)> = nodes.iter().map(|(n, (i, s))| (*i, (*n, *s))).collect();
        let mut neighbours: HashMap<NodeIndex, Vec<NodeIndex>> = HashMap::new();
        for &(a, b, _) in &ends {
            neighbours.entry(a).or_default().push(b);
            neighbours.entry(b).or_default().push(a);
        }
        for v in neighbours.values_mut() {
            v.sort_unstable();
            v.dedup();
        }
        for term in [&t.first, &t.second] {
            let idx = nodes[term.name.as_str()].0;
            if !neighbours.contains_key(&idx) {
                self.diags.push(
                    Diagnostic::new(
                        Code::MissingTerminal,
                        format!("terminal `{}` is not connected to any element", term.name),
                        term.span,
                        "nothing connects here",
                    )
                    .with_help(format!("connect an element to `{}`, or name another node as the terminal", term.name)),
                );
                *ok = false;
            }
        }
        if !*ok {
            return None;
        }
        let mut dangling: Vec<(NodeIndex, NodeIndex)> = neighbours
            .iter()
            .filter(|(n, nb)| **n != top && **n != bottom && nb.len() == 1)
            .map(|(n, nb)| (*n, nb[0]))
            .collect();
        dangling.sort_unstable();
        for (n, only) in dangling {
            let (nname, span) = span_of[&n];
            self.diags.push(
                Diagnostic::new(
                    Code::DisconnectedNode,
                    format!(
                        "node `{nname}` connects only to `{}`, so the elements between them carry no force",
                        span_of[&only].0
                    ),
                    span,
                    "a dead end",
                )
                .with_help(format!("connect `{nname}` to another node, or remove the elements that end there")),
            );
            *ok = false;
        }
        // Which nodes the top terminal reaches through the netlist's branches.
        let mut reached = std::collections::HashSet::from([top]);
        let mut frontier = vec![top];
        while let Some(n) = frontier.pop() {
            for &m in neighbours.get(&n).into_iter().flatten() {
                if reached.insert(m) {
                    frontier.push(m);
                }
            }
        }
        if !reached.contains(&bottom) {
            self.diags.push(
                Diagnostic::new(
                    Code::DisconnectedTerminals,
                    format!("the terminals `{}` and `{}` are not connected, so Q(s) = 0", t.first.name, t.second.name),
                    t.span,
                    "no path of elements joins these",
                )
                .with_help("add elements that form a path from one terminal to the other"),
            );
            return None;
        }
        let mut reported = std::collections::HashSet::new();
        for &(a, _, b) in &ends {
            if !reached.contains(&a) && reported.insert(a) {
                // Report each cut-off part once, at its first element.
                let mut part = vec![a];
                while let Some(n) = part.pop() {
                    for &m in neighbours.get(&n).into_iter().flatten() {
                        if reported.insert(m) {
                            part.push(m);
                        }
                    }
                }
                self.diags.push(
                    Diagnostic::new(
                        Code::DisconnectedNode,
                        "this element is not connected to the terminals",
                        b.span,
                        "cut off from the terminals",
                    )
                    .with_help("connect this part of the netlist to the rest, or remove it"),
                );
                *ok = false;
            }
        }
        ok.then_some((top, bottom))
    }

    fn expr(&mut self, e: &Expr, from: NodeIndex, to: NodeIndex, graph: &mut UnGraph<Node, Element>, ok: &mut bool) {
        match &e.kind {
            ExprKind::Element(kind, value) => match self.element(*kind, value) {
                Some(el) => {
                    graph.add_edge(from, to, Element { span: e.span, ..el });
                }
                None => *ok = false,
            },
            ExprKind::Parallel(parts) => {
                for p in parts {
                    self.expr(p, from, to, graph, ok);
                }
            }
            ExprKind::Series(parts) => {
                let mut a = from;
                for (i, p) in parts.iter().enumerate() {
                    let b = if i + 1 == parts.len() { to } else { graph.add_node(Node::default()) };
                    self.expr(p, a, b, graph, ok);
                    a = b;
                }
            }
            ExprKind::Admittance(r) => match self.admittance(r) {
                Some(value) => {
                    graph.add_edge(from, to, Element { kind: ElementKind::Admittance, value, span: e.span });
                }
                None => *ok = false,
            },
            ExprKind::Ref(id) => match self.names.get(id.name.as_str()) {
                Some((Entry::Network(i), _)) => match self.lowered.get(i) {
                    // Named, not copied: its reduced Q(s) stands in for it.
                    Some(sub) => {
                        let value = ElementValue::Network { name: sub.name.clone(), elements: sub.element_count() };
                        graph.add_edge(from, to, Element { kind: ElementKind::Network, value, span: id.span });
                    }
                    None => *ok = false, // failed or in a cycle: reported already
                },
                _ => {
                    self.misnamed(
                        id,
                        Kind::Network,
                        format!("declare it with `network {} = …`, or use an element such as `spring(…)`", id.name),
                        |kind| match kind {
                            Kind::Parameter => format!(
                                "use it inside an element: `spring({0})`, `damper({0})` or `inerter({0})`",
                                id.name
                            ),
                            _ => "a network is made of elements and other networks".into(),
                        },
                    );
                    *ok = false;
                }
            },
        }
    }

    fn element(&mut self, kind: AstKind, value: &Value) -> Option<Element> {
        let need = crate::units::element_dimension(kind);
        let (element_value, si, dim, declared) = match value {
            Value::Literal(q) => {
                let (v, d) = self.resolve(q)?;
                (ElementValue::Literal(v.clone()), v, d, None)
            }
            Value::Name(id) => match self.names.get(id.name.as_str()) {
                Some((Entry::Param(i), _)) => {
                    let i = *i;
                    let dim = self.dimension_of_use(i, need, id.span);
                    let p = &self.params[i];
                    (ElementValue::Param(i), p.value.clone(), dim, Some((p.span, p.name.clone())))
                }
                _ => {
                    self.misnamed(
                        id,
                        Kind::Parameter,
                        format!("declare it with `param {} = …`, or write a value such as `24 kN/m`", id.name),
                        |kind| match kind {
                            Kind::Network => format!(
                                "an element takes a parameter or a value; to use the network, write `{}` alone",
                                id.name
                            ),
                            _ => "an element takes a parameter or a value such as `24 kN/m`".into(),
                        },
                    );
                    return None;
                }
            },
        };
        if let Some(d) = dim
            && d != need
        {
            let what = match value {
                Value::Name(id) => format!("`{}` is {}", id.name, d.describe()),
                Value::Literal(_) => format!("this value is {}", d.describe()),
            };
            let mut diag = Diagnostic::new(
                Code::WrongDimension,
                format!("`{}` needs {}, but {what}", kind.keyword(), need.describe()),
                value.span(),
                format!("expected {}", need.describe()),
            );
            if let Some((span, name)) = &declared {
                diag = diag.with_label(*span, format!("`{name}` declared here"));
            }
            // The element that takes this dimension, if one does.
            let meant = AstKind::ALL.into_iter().find(|k| crate::units::element_dimension(*k) == d).map_or(
                String::new(),
                |k| {
                    let shown = match value {
                        Value::Name(id) => id.name.clone(),
                        Value::Literal(q) => q.number.clone() + q.unit.as_ref().map_or("", |_| " …"),
                    };
                    format!("; did you mean `{}({shown})`?", k.keyword())
                },
            );
            self.diags.push(diag.with_help(format!(
                "a spring takes a stiffness (N/m), a damper a damping (N*s/m), an inerter an inertance (kg){meant}"
            )));
            return None;
        }
        if si.is_negative() {
            // A negative parameter (often a `--set` value) is reported once, at its first use.
            if let Some((span, _)) = &declared
                && !self.negative.insert(*span)
            {
                return None;
            }
            let mut diag = Diagnostic::new(
                Code::BadValue,
                format!("a {}'s {} must not be negative", kind.keyword(), quantity_name(kind)),
                value.span(),
                format!("{} here", format_si(&si, Some(need))),
            )
            .with_help("passive elements have positive values (zero leaves the element open); to test a non-passive admittance, write it out");
            if let (Some((span, _)), ElementValue::Param(i)) = (declared, &element_value) {
                let from_set = if self.params[*i].overridden { "; its value is the --set one" } else { "" };
                diag = diag.with_label(span, format!("declared here{from_set}"));
            }
            self.diags.push(diag);
            return None;
        }
        self.plausibility(&si, need, value.span(), declared.map(|(span, _)| span));
        Some(Element { kind: kind.into(), value: element_value, span: value.span() })
    }

    /// Warns about a value that is legal but implausible for a vehicle — most often a number
    /// written without its unit (`spring(24)` is 24 N/m) — once per declared parameter.
    fn plausibility(&mut self, si: &BigRational, need: Dimension, at: Span, declared: Option<Span>) {
        let Some(&(_, lo, hi, what)) = PLAUSIBLE.iter().find(|(d, ..)| *d == need) else {
            return;
        };
        let v = num_traits::ToPrimitive::to_f64(si).unwrap_or(0.0);
        if v == 0.0 || (lo..=hi).contains(&v) || !self.warned.insert(declared.unwrap_or(at)) {
            return;
        }
        let unit = need.si_unit();
        let number = mechnet_algebra::display::f64_number;
        let (side, help) = if v < lo {
            let meant = if need == Dimension::MASS {
                String::new()
            } else {
                format!("; did you mean `{} k{unit}`?", number(v))
            };
            ("small", format!("a number without a unit is in SI units ({unit}){meant}"))
        } else {
            ("large", format!("check the unit: did you mean `{} {unit}`, a thousandth of it?", number(v / 1000.0)))
        };
        let mut d = Diagnostic::new(
            Code::Implausible,
            format!(
                "a {what} of {} is implausibly {side} for a vehicle (expected {} .. {})",
                display_si(v, &unit),
                display_si(lo, &unit),
                display_si(hi, &unit)
            ),
            at,
            "here",
        )
        .with_help(help)
        .warning();
        if let Some(span) = declared {
            d = d.with_label(span, "declared here");
        }
        self.diags.push(d);
    }
}

/// A roll stiffness, N·m/rad (a moment per unit angle).
const ROLL_STIFFNESS: Dimension = Dimension::new(1, 2, -2);

/// Values plausible for a vehicle, by dimension, in SI: outside, a value is legal but is
/// warned about (`implausible`).
const PLAUSIBLE: &[(Dimension, f64, f64, &str)] =
    &[(Dimension::STIFFNESS, 1e3, 1e9, "stiffness"), (Dimension::MASS, 1e-3, 1e5, "mass or inertance")];

fn display_si(v: f64, unit: &str) -> String {
    format!("{} {unit}", mechnet_algebra::display::f64_number(v))
}

impl Lowerer<'_> {
    /// A road declaration: a profile, or `sides(left = …, right = …)` of earlier roads.
    fn road(&mut self, r: &ast::Road, earlier: &[Road]) -> Option<Road> {
        let kinds = "`flat`, `step(height, at)`, `bump(height, length, speed, at, shape)`, `iso8608(class, speed, duration, seed)`, `table(\"FILE.csv\")`, `sides(left, right)`, or an earlier road";
        let mut args: HashMap<&str, &Value> = HashMap::new();
        for (k, v) in &r.args {
            if args.insert(k.name.as_str(), v).is_some() {
                self.diags.push(
                    Diagnostic::new(
                        Code::DuplicateName,
                        format!("argument `{}` is given twice", k.name),
                        k.span,
                        "again",
                    )
                    .with_help("give each argument once"),
                );
                return None;
            }
        }
        // A road given in time (no speed) may say how long a rear wheel takes to reach it.
        let allowed: &[&str] = match r.kind.name.as_str() {
            "flat" => &[],
            "step" => &["height", "at", "wheelbase_delay"],
            "bump" => &["height", "length", "speed", "at", "shape"],
            "sides" => &["left", "right", "wheelbase_delay"],
            "iso8608" => &["class", "speed", "duration", "seed"],
            _ => &[],
        };
        if let Some((_, span)) = &r.path
            && r.kind.name != "table"
        {
            self.diags.push(
                Diagnostic::new(Code::WrongKind, format!("`{}` does not read a file", r.kind.name), *span, "a path")
                    .with_help("only `table(\"FILE.csv\")` takes a file"),
            );
            return None;
        }
        for (k, _) in &r.args {
            if !allowed.contains(&k.name.as_str()) {
                let help = suggest(&k.name, allowed.iter().copied(), || {
                    format!(
                        "`{}` takes {}",
                        r.kind.name,
                        if allowed.is_empty() { "no arguments".to_owned() } else { allowed.join(", ") }
                    )
                });
                self.diags.push(
                    Diagnostic::new(
                        Code::UndefinedName,
                        format!("`{}` has no argument `{}`", r.kind.name, k.name),
                        k.span,
                        "unknown argument",
                    )
                    .with_help(help),
                );
                return None;
            }
        }
        let road_named = |this: &mut Self, v: &Value| -> Option<(RoadProfile, RoadProfile)> {
            match v {
                Value::Name(id) if id.name == "flat" => Some((RoadProfile::Flat, RoadProfile::Flat)),
                Value::Name(id) => match earlier.iter().find(|e| e.name == id.name) {
                    Some(e) => Some((e.left.clone(), e.right.clone())),
                    None => {
                        this.diags.push(
                            Diagnostic::new(
                                Code::UndefinedName,
                                format!("no earlier road named `{}`", id.name),
                                id.span,
                                "not a road declared above",
                            )
                            .with_help("declare the road before the one that uses it, or write `flat`"),
                        );
                        None
                    }
                },
                Value::Literal(q) => {
                    this.diags.push(
                        Diagnostic::new(Code::WrongKind, "a side takes a road, not a value", q.span, "a value")
                            .with_help("name a road declared above, or `flat`"),
                    );
                    None
                }
            }
        };
        let (left, right) = match r.kind.name.as_str() {
            "flat" => (RoadProfile::Flat, RoadProfile::Flat),
            "step" => {
                let height = self.road_quantity(r, &args, "height", Dimension::LENGTH, None)?;
                let at = self.road_quantity(r, &args, "at", Dimension::TIME, Some(0.0))?;
                let p = RoadProfile::Step { height, at };
                (p.clone(), p)
            }
            "bump" => {
                let height = self.road_quantity(r, &args, "height", Dimension::LENGTH, None)?;
                let length = self.road_quantity(r, &args, "length", Dimension::LENGTH, None)?;
                let speed = self.road_quantity(r, &args, "speed", Dimension::VELOCITY, None)?;
                let at = self.road_quantity(r, &args, "at", Dimension::TIME, Some(0.0))?;
                let shape = match args.get("shape") {
                    None => BumpShape::Cosine,
                    Some(Value::Name(id)) if id.name == "cosine" => BumpShape::Cosine,
                    Some(Value::Name(id)) if id.name == "half_sine" => BumpShape::HalfSine,
                    Some(Value::Name(id)) if id.name == "trapezoid" => BumpShape::Trapezoid,
                    Some(v) => {
                        self.diags.push(
                            Diagnostic::new(Code::UndefinedName, "no such bump shape", v.span(), "unknown shape")
                                .with_help("the shapes are `cosine`, `half_sine` and `trapezoid`"),
                        );
                        return None;
                    }
                };
                if length <= 0.0 || speed <= 0.0 {
                    self.diags.push(
                        Diagnostic::new(Code::BadValue, "a bump's length and speed must be positive", r.span, "here")
                            .with_help("give the bump a positive length and speed"),
                    );
                    return None;
                }
                let p = RoadProfile::Bump { height, length, speed, at, shape };
                (p.clone(), p)
            }
            "iso8608" => {
                let gd = match args.get("class") {
                    Some(Value::Name(id)) => crate::ISO_8608_GD
                        .iter()
                        .find(|(c, _)| id.name.len() == 1 && id.name.starts_with(*c))
                        .map(|(_, g)| *g),
                    _ => None,
                };
                let Some(gd) = gd else {
                    let span = args.get("class").map_or(r.kind.span, |v| v.span());
                    self.diags.push(
                        Diagnostic::new(
                            Code::BadValue,
                            "an ISO 8608 road needs a class from A to H",
                            span,
                            "no such class",
                        )
                        .with_help("write `class = C` (A is the smoothest, H the roughest)"),
                    );
                    return None;
                };
                let speed = self.road_quantity(r, &args, "speed", Dimension::VELOCITY, None)?;
                let duration = self.road_quantity(r, &args, "duration", Dimension::TIME, None)?;
                let seed = self.road_quantity(r, &args, "seed", Dimension::NONE, Some(1.0))?;
                if speed <= 0.0 || duration <= 0.0 || seed < 0.0 || seed.fract() != 0.0 || speed * duration > 1e6 {
                    self.diags.push(
                        Diagnostic::new(Code::BadValue, "an ISO 8608 road needs a positive speed and duration and a whole seed", r.span, "here")
                            .with_help("e.g. `iso8608(class = C, speed = 20 m/s, duration = 10 s, seed = 7)`; the road may be at most 1000 km"),
                    );
                    return None;
                }
                let p = RoadProfile::iso8608(gd, speed, duration, seed as u64);
                (p.clone(), p)
            }
            "table" => {
                let Some((path, span)) = &r.path else {
                    self.diags.push(
                        Diagnostic::new(Code::MissingField, "`table` needs a file", r.kind.span, "no file")
                            .with_help("write `table(\"logged.csv\")`: time and displacement columns, in s and m"),
                    );
                    return None;
                };
                let Some(text) = self.files.get(path) else {
                    self.diags.push(
                        Diagnostic::new(Code::Io, format!("the file `{}` was not read", mechnet_syntax::escape_name(path)), *span, "not read")
                            .with_help("the command line reads it relative to the .mnet file; a library caller passes its text in `CompileOptions::files`"),
                    );
                    return None;
                };
                match crate::table::parse_table(text) {
                    Ok(samples) => {
                        let p = RoadProfile::Table { samples };
                        (p.clone(), p)
                    }
                    Err(why) => {
                        self.diags.push(
                            Diagnostic::new(
                                Code::BadValue,
                                format!("{}: {why}", mechnet_syntax::escape_name(path)),
                                *span,
                                "in this file",
                            )
                            .with_help("a table has a time column (s, increasing) and a displacement column (m)"),
                        );
                        return None;
                    }
                }
            }
            "sides" => {
                let side = |this: &mut Self, key: &str| match args.get(key) {
                    Some(v) => road_named(this, v).map(|(l, _)| l),
                    None => Some(RoadProfile::Flat),
                };
                (side(self, "left")?, side(self, "right")?)
            }
            other => match earlier.iter().find(|e| e.name == other) {
                Some(e) if r.args.is_empty() => (e.left.clone(), e.right.clone()),
                _ => {
                    let help = suggest(other, ["flat", "step", "bump", "iso8608", "table", "sides"], || {
                        format!("a road is {kinds}")
                    });
                    self.diags.push(
                        Diagnostic::new(
                            Code::UndefinedName,
                            format!("no road profile named `{other}`"),
                            r.kind.span,
                            "unknown profile",
                        )
                        .with_help(help),
                    );
                    return None;
                }
            },
        };
        // Given here, or kept from the earlier road this one names.
        let rear_delay = match args.get("wheelbase_delay") {
            Some(_) => Some(self.road_quantity(r, &args, "wheelbase_delay", Dimension::TIME, None)?),
            None => earlier.iter().find(|e| e.name == r.kind.name).and_then(|e| e.rear_delay),
        };
        if let Some(delay) = rear_delay
            && (delay < 0.0 || left.speed().is_some() || right.speed().is_some())
        {
            let v = args["wheelbase_delay"];
            self.diags.push(
                Diagnostic::new(
                    Code::BadValue,
                    "`wheelbase_delay` is for a road given in time, and is not negative",
                    v.span(),
                    "here",
                )
                .with_help("a road with a speed (a bump, an ISO 8608 road) reaches the rear wheels a wheelbase over that speed later by itself"),
            );
            return None;
        }
        Some(Road { name: r.name.name.clone(), span: r.span, left, right, rear_delay })
    }

    /// A road argument's SI value, checked for dimension; `default` when absent (else required).
    fn road_quantity(
        &mut self,
        r: &ast::Road,
        args: &HashMap<&str, &Value>,
        key: &str,
        need: Dimension,
        default: Option<f64>,
    ) -> Option<f64> {
        let Some(v) = args.get(key) else {
            if default.is_none() {
                self.diags.push(
                    Diagnostic::new(
                        Code::MissingField,
                        format!("`{}` needs `{key}`", r.kind.name),
                        r.kind.span,
                        "incomplete",
                    )
                    .with_help(format!("add `{key} = …` to the arguments")),
                );
            }
            return default;
        };
        let (value, dim) = match v {
            Value::Literal(q) => self.resolve(q)?,
            Value::Name(id) => match self.names.get(id.name.as_str()) {
                Some((Entry::Param(i), _)) => {
                    let i = *i;
                    (self.params[i].value.clone(), self.dimension_of_use(i, need, id.span))
                }
                _ => {
                    let example = if need == Dimension::TIME { "1 s" } else { "0.05 m" };
                    self.misnamed(id, Kind::Parameter, format!("write a value such as `{example}`"), |_| {
                        format!("`{key}` takes a value such as `{example}` or a parameter")
                    });
                    return None;
                }
            },
        };
        if let Some(d) = dim
            && d != need
        {
            self.diags.push(
                Diagnostic::new(
                    Code::WrongDimension,
                    format!("`{key}` needs {}, but the value is {}", need.describe(), d.describe()),
                    v.span(),
                    format!("expected {}", need.describe()),
                )
                .with_help(format!("write `{key}` in a unit of {}", need.describe())),
            );
            return None;
        }
        Some(num_traits::ToPrimitive::to_f64(&value).unwrap_or(f64::NAN))
    }

    /// The dimension of parameter `i` at a use that needs `need`: its declared one, or, for
    /// a parameter declared without a unit, `need` (the use is recorded, and
    /// [`Lowerer::settle_dimensions`] checks that every use agrees with the first).
    fn dimension_of_use(&mut self, i: usize, need: Dimension, at: Span) -> Option<Dimension> {
        if let Some(d) = self.params[i].dimension {
            return Some(d);
        }
        self.uses.push((i, need, at));
        Some(need)
    }

    /// Fixes the dimension of each parameter declared without a unit by its first use in
    /// the file; a later use or a `--set` value of another dimension is an error.
    fn settle_dimensions(&mut self) {
        let mut uses = std::mem::take(&mut self.uses);
        uses.sort_by_key(|(i, _, at)| (*i, at.start));
        let mut first: HashMap<usize, (Dimension, Span)> = HashMap::new();
        for (i, need, at) in uses {
            let (d, first_at) = *first.entry(i).or_insert((need, at));
            if d == need {
                continue;
            }
            let p = &self.params[i];
            self.diags.push(
                Diagnostic::new(
                    Code::WrongDimension,
                    format!("`{}` is used as {} here, but as {} first", p.name, need.describe(), d.describe()),
                    at,
                    format!("{} here", need.describe()),
                )
                .with_label(first_at, format!("first used as {}", d.describe()))
                .with_label(p.span, "declared without a unit")
                .with_help(format!(
                    "a parameter has one dimension: give `{}` a unit where it is declared, and declare another parameter for the other use",
                    p.name
                )),
            );
        }
        for (i, (d, _)) in &first {
            self.params[*i].dimension = Some(*d);
        }
        for (i, d, what) in std::mem::take(&mut self.unit_overrides) {
            let p = &self.params[i];
            if let Some(pd) = p.dimension
                && pd != d
            {
                self.diags.push(
                    Diagnostic::unlocated(
                        Code::BadOverride,
                        format!(
                            "{what}: `{}` is {} (by its use), but the value is {}",
                            p.name,
                            pd.describe(),
                            d.describe()
                        ),
                    )
                    .with_label(p.span, "declared here")
                    .with_help(format!("give the value in a unit of {}", pd.describe())),
                );
            }
        }
    }

    /// Reports `id`, used where a declaration of kind `wanted` is needed: either it is not
    /// declared (a close name of that kind is suggested, else `undeclared` is the help), or
    /// it is declared as another kind, which the message names and points at (`instead`
    /// gives the help for that kind). A name broken by an earlier error is not reported again.
    fn misnamed(&mut self, id: &ast::Ident, wanted: Kind, undeclared: String, instead: impl Fn(Kind) -> String) {
        let found = self.names.get(id.name.as_str()).copied();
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

    /// A vehicle declared from another (`vehicle b = a { strut = s }`), as the model keyword
    /// and the fields of the chain it derives from, each field it gives replacing its base's;
    /// `None` after reporting a cycle, or when a base failed (reported at the base). Each
    /// vehicle's derivation is found once and kept, so a chain of n costs n, not n².
    fn derivation(&mut self, v: &ast::Vehicle) -> Option<(ast::Ident, Vec<ast::Field>)> {
        let file = self.file;
        // The chain from `v` down to a model, a vehicle derived before, or a cycle; `base` is
        // the derivation of what the chain's last vehicle derives from.
        let mut chain: Vec<&ast::Vehicle> = vec![v];
        let mut on_chain: HashSet<Span> = HashSet::from([v.name.span]);
        let mut base = loop {
            let current = *chain.last().expect("never empty");
            if let Some(done) = self.derived.get(&current.name.span) {
                chain.pop();
                break done.clone();
            }
            if VehicleModel::from_keyword(&current.model.name).is_some() {
                break Some((current.model.clone(), Vec::new()));
            }
            let Some((Entry::Vehicle(j), _)) = self.names.get(current.model.name.as_str()).copied() else {
                // Not a vehicle: the unknown model is reported at the declaration that names it,
                // so that one is not kept as failed (its derivers are).
                if chain.len() == 1 {
                    return Some((v.model.clone(), v.fields.clone()));
                }
                chain.pop();
                break None;
            };
            let Item::Vehicle(next) = &file.items[j] else { unreachable!("a vehicle entry is a vehicle item") };
            if !on_chain.insert(next.name.span) {
                self.report_derivation_cycle(&chain, next);
                break None;
            }
            chain.push(next);
        };
        // Each vehicle of the chain over its base, deepest first, each kept.
        while let Some(decl) = chain.pop() {
            base = base.map(|(model, fields)| (model, over(fields, &decl.fields)));
            self.derived.insert(decl.name.span, base.clone());
        }
        base
    }

    /// One diagnostic for a cycle of derived vehicles, at the first of the cycle that `chain`
    /// (ending at the vehicle that derives from `back`) reaches.
    fn report_derivation_cycle(&mut self, chain: &[&ast::Vehicle], back: &ast::Vehicle) {
        let at = chain.iter().position(|c| c.name.span == back.name.span).expect("on the chain");
        let cycle: Vec<&str> =
            chain[at..].iter().map(|c| c.name.name.as_str()).chain([back.name.name.as_str()]).collect();
        // A long cycle is named by its ends.
        let shown = if cycle.len() > 12 {
            let hidden = cycle.len() - 10;
            format!("{} → … {hidden} more … → {}", cycle[..5].join(" → "), cycle[cycle.len() - 5..].join(" → "))
        } else {
            cycle.join(" → ")
        };
        self.diags.push(
            Diagnostic::new(
                Code::ReferenceCycle,
                format!("vehicle `{}` derives from itself: {shown}", back.name.name),
                back.model.span,
                "derived from here",
            )
            .with_help(
                "derive each vehicle from a model (`quarter_car`, …) or from a vehicle that does not lead back to it",
            ),
        );
        // Every vehicle of the cycle has failed, and is not reported again.
        for c in &chain[at..] {
            self.derived.insert(c.name.span, None);
        }
    }

    fn vehicle(&mut self, declared: &ast::Vehicle) -> Option<Vehicle> {
        let (model_name, fields) = self.derivation(declared)?;
        let v = &ast::Vehicle { model: model_name, fields, ..declared.clone() };
        let Some(model) = VehicleModel::from_keyword(&v.model.name) else {
            {
                let other = v.model.name.as_str();
                let keywords = VehicleModel::ALL.map(|m| m.keyword());
                let help = suggest(other, keywords, || {
                    let all: Vec<String> = VehicleModel::ALL
                        .iter()
                        .map(|m| format!("`{}` ({})", m.keyword(), m.description().summary))
                        .collect();
                    format!("the models are {}; or name a vehicle to derive from it", all.join("; "))
                });
                self.diags.push(
                    Diagnostic::new(
                        Code::UndefinedName,
                        format!("no vehicle model named `{other}`"),
                        v.model.span,
                        "unknown model",
                    )
                    .with_help(help),
                );
                return None;
            }
        };
        let description = model.description();
        let table = description.fields;
        let mut ok = true;
        let mut quantities: HashMap<&str, BigRational> = HashMap::new();
        let mut struts: HashMap<&str, String> = HashMap::new();
        let mut seen: HashMap<&str, Span> = HashMap::new();
        let mut roll_rates: Vec<(&str, &str, BigRational, Option<usize>)> = Vec::new();
        let mut sources: std::collections::BTreeMap<&'static str, FieldSource> = std::collections::BTreeMap::new();
        // The parameter a field's value names, if it names one.
        let parameter_of = |this: &Self, f: &ast::Field| match &f.value {
            Value::Name(id) => match this.names.get(id.name.as_str()) {
                Some((Entry::Param(i), _)) => Some(*i),
                _ => None,
            },
            Value::Literal(_) => None,
        };
        let mut devices = std::collections::BTreeMap::new();
        for f in &v.fields {
            let key = f.key.name.as_str();
            let Some(&Field { name, kind, default, roll_track, .. }) = description.field(key) else {
                let help = suggest(key, table.iter().map(|f| f.name), || {
                    format!(
                        "a {} has the fields {}",
                        model.keyword(),
                        table.iter().map(|f| format!("`{}`", f.name)).collect::<Vec<_>>().join(", ")
                    )
                });
                self.diags.push(
                    Diagnostic::new(
                        Code::UndefinedName,
                        format!("a {} has no field `{key}`", model.keyword()),
                        f.key.span,
                        "unknown field",
                    )
                    .with_help(help),
                );
                ok = false;
                continue;
            };
            if let Some(first) = seen.insert(name, f.key.span) {
                self.diags.push(
                    Diagnostic::new(
                        Code::DuplicateName,
                        format!("field `{key}` is given twice"),
                        f.key.span,
                        "given again",
                    )
                    .with_label(first, "first given here")
                    .with_help("keep one of them"),
                );
                ok = false;
                continue;
            }
            match kind {
                FieldKind::Strut => match &f.value {
                    Value::Name(id) => match self.names.get(id.name.as_str()) {
                        Some((Entry::Network(i), _)) => {
                            if self.lowered.contains_key(i) {
                                struts.insert(name, id.name.clone());
                            } else {
                                ok = false; // reported where the network is
                            }
                        }
                        _ => {
                            self.misnamed(
                                id,
                                Kind::Network,
                                "declare the strut with `network NAME = …` and name it here".into(),
                                |_| "a strut is a network: name one of this file, e.g. `strut = base`".into(),
                            );
                            ok = false;
                        }
                    },
                    Value::Literal(q) => {
                        self.diags.push(
                            Diagnostic::new(Code::WrongKind, "a strut is a network, not a value", q.span, "a value")
                                .with_help("declare the strut with `network NAME = …` and name it here"),
                        );
                        ok = false;
                    }
                },
                // A rate at the wheels given as a network (an anti-roll device with an inerter):
                // its dynamic stiffness s·Q(s) is the rate.
                FieldKind::Quantity(_)
                    if roll_track.is_some()
                        && matches!(&f.value, Value::Name(id)
                            if matches!(self.names.get(id.name.as_str()), Some((Entry::Network(_), _)))) =>
                {
                    let Value::Name(id) = &f.value else { unreachable!("matched above") };
                    match self.names.get(id.name.as_str()) {
                        Some((Entry::Network(i), _)) if self.lowered.contains_key(i) => {
                            devices.insert(name, id.name.clone());
                        }
                        _ => ok = false, // reported where the network is
                    }
                }
                // A rate at the wheels given as a roll stiffness: converted once the track is known.
                FieldKind::Quantity(_)
                    if roll_track.is_some() && self.value_dimension(&f.value) == Some(ROLL_STIFFNESS) =>
                {
                    match self.field_quantity(f, ROLL_STIFFNESS, true) {
                        Some(x) => {
                            roll_rates.push((name, roll_track.expect("checked"), x, parameter_of(self, f)));
                        }
                        None => ok = false,
                    }
                }
                // A field whose default is 0 (tyre damping) may be 0; the others must be positive.
                FieldKind::Quantity(need) => match self.field_quantity(f, need, default == Some("0")) {
                    Some(x) => {
                        if let Some(i) = parameter_of(self, f) {
                            sources.insert(name, FieldSource::Parameter(i));
                        }
                        quantities.insert(name, x);
                    }
                    None => ok = false,
                },
            }
        }
        // Roll stiffnesses to rates at the wheels, K = 2·K_φ / t².
        for (name, track, k_roll, parameter) in roll_rates {
            if let Some(t) = quantities.get(track).filter(|t| **t != BigRational::default()) {
                let k = &k_roll * BigRational::from_integer(2.into()) / (t * t);
                quantities.insert(name, k);
                sources.insert(name, FieldSource::RollStiffness { parameter, stiffness: k_roll, track });
            }
        }
        // A field that sets several strut positions (`strut`), and one of those positions
        // given as well, would silently win or lose.
        for p in description.struts.iter().filter(|p| !p.overrides) {
            if let (Some(fallback), Some(&span)) = (p.fallback, seen.get(p.field))
                && let Some(&both) = seen.get(fallback)
            {
                let positions: Vec<String> = description
                    .struts
                    .iter()
                    .filter(|q| q.fallback == Some(fallback))
                    .map(|q| format!("`{}`", q.field))
                    .collect();
                self.diags.push(
                    Diagnostic::new(
                        Code::DuplicateName,
                        format!("vehicle `{}` gives both `{fallback}` and `{}`", v.name.name, p.field),
                        span,
                        "this position",
                    )
                    .with_label(both, format!("already set by `{fallback}`"))
                    .with_help(format!("give `{fallback}` for all of them, or each of {}", positions.join(" and "))),
                );
                ok = false;
            }
        }
        // Required fields, defaults, and the strut(s).
        let strut_fields = |name: &str| description.struts.iter().any(|p| p.field == name || p.fallback == Some(name));
        for &Field { name, kind, default, fallback, .. } in table {
            if strut_fields(name) && !description.struts.iter().any(|p| p.field == name && p.fallback.is_none()) {
                continue; // a position with a fallback, or the fallback itself: checked below
            }
            if quantities.contains_key(name) || struts.contains_key(name) {
                continue;
            }
            // Not given: its fallback's value, else its default, else it is missing.
            if let Some((from, value)) = fallback.and_then(|f| Some((f, quantities.get(f)?.clone()))) {
                quantities.insert(name, value);
                sources.insert(name, FieldSource::Field(from));
                continue;
            }
            match (kind, default) {
                (FieldKind::Quantity(_), Some("")) => {} // optional: only a fallback for others
                (FieldKind::Quantity(_), Some(d)) => {
                    quantities.insert(name, mechnet_algebra::parse_decimal(d).expect("default"));
                }
                (FieldKind::Quantity(_), None) | (FieldKind::Strut, None) => {
                    if ok {
                        let or = fallback.map_or(String::new(), |f| format!(" (or `{f}`)"));
                        self.diags.push(
                            Diagnostic::new(
                                Code::MissingField,
                                format!("vehicle `{}` has no `{name}`{or}", v.name.name),
                                v.name.span,
                                "incomplete",
                            )
                            .with_help(format!("add a line `{name} = …`")),
                        );
                        ok = false;
                    }
                }
                (FieldKind::Strut, Some(_)) => {}
            }
        }
        // Each position's network: its own field, else its fallback.
        let at = |p: &StrutPosition| struts.get(p.field).or_else(|| p.fallback.and_then(|f| struts.get(f))).cloned();
        let positions: Option<Vec<String>> = description.struts.iter().map(at).collect();
        let Some(positions) = positions else {
            if ok && !struts.is_empty() {
                let missing: Vec<String> =
                    description.struts.iter().filter(|p| at(p).is_none()).map(|p| format!("`{}`", p.field)).collect();
                self.diags.push(
                    Diagnostic::new(
                        Code::MissingField,
                        format!("vehicle `{}` has no {}", v.name.name, missing.join(" or ")),
                        v.name.span,
                        "no strut there",
                    )
                    .with_help("name a network for every strut position"),
                );
                return None;
            }
            if ok {
                self.diags.push(
                    Diagnostic::new(
                        Code::MissingField,
                        format!("vehicle `{}` has no strut", v.name.name),
                        v.name.span,
                        "no strut",
                    )
                    .with_help("add `strut = NETWORK` (or `strut_left` and `strut_right` for a half car)"),
                );
            }
            return None;
        };
        if !ok {
            return None;
        }
        let quantities = table
            .iter()
            .filter(|f| matches!(f.kind, FieldKind::Quantity(_)))
            .filter_map(|f| Some((f.name, quantities.remove(f.name)?)))
            .collect();
        Some(Vehicle {
            name: v.name.name.clone(),
            model,
            span: v.span,
            quantities,
            struts: positions,
            devices,
            sources,
        })
    }

    /// The dimension a field's value is written in, if it says (a unit, or a parameter's).
    fn value_dimension(&self, v: &Value) -> Option<Dimension> {
        match v {
            Value::Literal(q) => resolve_quantity(q).ok()?.1,
            Value::Name(id) => match self.names.get(id.name.as_str()) {
                Some((Entry::Param(i), _)) => self.params[*i].dimension,
                _ => None,
            },
        }
    }

    /// A vehicle field's value in SI: checked for dimension, positive (or zero, when
    /// `allowed_zero`: a field whose default is 0, such as tyre damping).
    fn field_quantity(&mut self, f: &ast::Field, need: Dimension, allowed_zero: bool) -> Option<BigRational> {
        let (value, dim, declared) = match &f.value {
            Value::Literal(q) => {
                let (v, d) = self.resolve(q)?;
                (v, d, None)
            }
            Value::Name(id) => match self.names.get(id.name.as_str()) {
                Some((Entry::Param(i), _)) => {
                    let i = *i;
                    let dim = self.dimension_of_use(i, need, id.span);
                    let p = &self.params[i];
                    (p.value.clone(), dim, Some(p.span))
                }
                _ => {
                    self.misnamed(
                        id,
                        Kind::Parameter,
                        format!("declare it with `param {} = …`, or write a value", id.name),
                        |_| format!("give `{}` a value such as `63 kg` or a parameter", f.key.name),
                    );
                    return None;
                }
            },
        };
        if let Some(d) = dim
            && d != need
            && !(need == Dimension::NONE && d == Dimension::NONE)
        {
            let mut diag = Diagnostic::new(
                Code::WrongDimension,
                format!("`{}` needs {}, but the value is {}", f.key.name, need.describe(), d.describe()),
                f.value.span(),
                format!("expected {}", need.describe()),
            )
            .with_help(format!("write `{}` in a unit of {}", f.key.name, need.describe()));
            if let Some(span) = declared {
                diag = diag.with_label(span, "declared here");
            }
            self.diags.push(diag);
            return None;
        }
        if value.is_negative() || (!allowed_zero && value == BigRational::default()) {
            self.diags.push(
                Diagnostic::new(
                    Code::BadValue,
                    format!("`{}` must be {}", f.key.name, if allowed_zero { "zero or positive" } else { "positive" }),
                    f.value.span(),
                    "here",
                )
                .with_help("masses, stiffnesses, lengths and the motion ratio are positive quantities"),
            );
            return None;
        }
        self.plausibility(&value, need, f.value.span(), declared);
        Some(value)
    }

    fn admittance(&mut self, r: &ast::Rational) -> Option<ElementValue> {
        let num = self.poly_terms(&r.num)?;
        let den = match &r.den {
            Some(d) => self.poly_terms(d)?,
            None => vec![PolyTerm {
                coefficient: mechnet_algebra::parse_decimal("1").expect("one"),
                params: vec![],
                s_power: 0,
            }],
        };
        let value = ElementValue::Rational(num, den);
        if crate::reduce::rational_element(&value, &self.params).is_none() {
            let span = r.den.as_ref().and_then(|d| Some(d.first()?.span.to(d.last()?.span))).unwrap_or_default();
            self.diags.push(
                Diagnostic::new(
                    Code::BadValue,
                    "the denominator of this admittance is zero",
                    span,
                    "zero for these values",
                )
                .with_help("give the admittance a nonzero denominator"),
            );
            return None;
        }
        Some(value)
    }

    fn poly_terms(&mut self, terms: &[ast::Term]) -> Option<Vec<PolyTerm>> {
        let mut out = Vec::new();
        for t in terms {
            let mut coefficient = mechnet_algebra::parse_decimal(if t.negative { "-1" } else { "1" }).expect("one");
            let mut params = Vec::new();
            let mut s_power = 0u32;
            for f in &t.factors {
                match f {
                    ast::Factor::Number(text, span) => match mechnet_algebra::parse_decimal(text) {
                        Ok(v) => coefficient *= v,
                        Err(e) => {
                            self.diags.push(
                                Diagnostic::new(Code::BadValue, e.to_string(), *span, "here")
                                    .with_help("write numbers like `24`, `0.5` or `1.2e4`"),
                            );
                            return None;
                        }
                    },
                    ast::Factor::S(p, _) => s_power += p,
                    ast::Factor::Param(id) => match self.names.get(id.name.as_str()) {
                        Some((Entry::Param(i), _)) => params.push(*i),
                        _ => {
                            let help = "the coefficients of an admittance are numbers and parameters";
                            self.misnamed(id, Kind::Parameter, help.into(), |_| help.into());
                            return None;
                        }
                    },
                }
            }
            if s_power > 64 {
                self.diags.push(
                    Diagnostic::new(Code::Limit, "powers of s in an admittance go up to 64", t.span, "too high")
                        .with_help("write a lower-order admittance"),
                );
                return None;
            }
            out.push(PolyTerm { coefficient, params, s_power });
        }
        Some(out)
    }
}
