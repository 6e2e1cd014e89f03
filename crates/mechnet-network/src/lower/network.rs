//! Lowering of networks: expressions and netlists built into two-terminal multigraphs,
//! validated, in an order where each network follows the networks it names.

use std::collections::HashMap;

use mechnet_syntax::ast::{self, Expr, ExprKind, Item, NetworkBody};
use mechnet_syntax::limits::MAX_ELEMENTS;
use mechnet_syntax::{Code, Diagnostic, Span};
use petgraph::graph::{NodeIndex, UnGraph};

use super::{Entry, Kind, Lowerer};
use crate::ir::{Element, ElementKind, ElementValue, Form, Network, Node};

impl<'a> Lowerer<'a> {
    /// Network items in dependency order (each after the networks it names). Networks in a
    /// reference cycle are reported and left out.
    pub(super) fn network_order(&mut self) -> Vec<usize> {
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
                    if let Some((Entry::Network(i), _)) = self.lookup(id) {
                        out.push((i, id.span));
                    }
                }
                ExprKind::Element(..) | ExprKind::Admittance(_) => {}
            }
        }
        out
    }

    pub(super) fn network(&mut self, decl: &'a ast::Network) -> Option<Network> {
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
            ExprKind::Ref(id) => match self.lookup(id) {
                Some((Entry::Network(i), _)) => match self.lowered.get(&i) {
                    // Named, not copied: its reduced Q(s) stands in for it. The handle is the
                    // item's index until every network has lowered ([`super::lower`] fixes it).
                    Some(sub) => {
                        let network = crate::handle::NetworkId::new(i);
                        let value = ElementValue::Network { network, elements: sub.element_count() };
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
}
