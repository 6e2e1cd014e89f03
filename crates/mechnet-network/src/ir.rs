//! The network IR: parameters and two-terminal multigraphs of elements.

use mechnet_algebra::BigRational;
use mechnet_syntax::Span;
use mechnet_syntax::ast::ElementKind;
use petgraph::graph::{NodeIndex, UnGraph};

use crate::units::Dimension;

/// A declared parameter, its value in SI units.
#[derive(Clone, PartialEq, Debug)]
pub struct Parameter {
    /// Its name.
    pub name: String,
    /// The value in SI units: the declared one, or a `--set` override.
    pub value: BigRational,
    /// The dimension of the declared unit; `None` when declared without one (SI assumed).
    pub dimension: Option<Dimension>,
    /// `(lower, upper)` in SI units, if declared; `lower ≤ value ≤ upper` holds.
    pub bounds: Option<(BigRational, BigRational)>,
    /// Whether the value came from an override rather than the file.
    pub overridden: bool,
    /// The declaration.
    pub span: Span,
}

/// An element's value: a parameter or a literal.
#[derive(Clone, PartialEq, Debug)]
pub enum ElementValue {
    /// The parameter at this index of the parameter list.
    Param(usize),
    /// A literal, in SI units.
    Literal(BigRational),
}

/// A spring, damper or inerter between two nodes.
#[derive(Clone, PartialEq, Debug)]
pub struct Element {
    /// Which element.
    pub kind: ElementKind,
    /// Its stiffness, damping or inertance.
    pub value: ElementValue,
    /// Where the element is written.
    pub span: Span,
}

impl Element {
    /// The value in SI units.
    pub fn si_value<'a>(&'a self, parameters: &'a [Parameter]) -> &'a BigRational {
        match &self.value {
            ElementValue::Param(i) => &parameters[*i].value,
            ElementValue::Literal(v) => v,
        }
    }

    /// The power of `s` in the element's admittance: −1 for a spring (k/s), 0 for a damper
    /// (c), +1 for an inerter (b·s).
    pub fn s_power(&self) -> i32 {
        match self.kind {
            ElementKind::Spring => -1,
            ElementKind::Damper => 0,
            ElementKind::Inerter => 1,
        }
    }
}

/// A node of a network: a named netlist node or one made by lowering a series chain.
#[derive(Clone, PartialEq, Eq, Debug, Default)]
pub struct Node {
    /// The netlist name, for nodes written by the user.
    pub name: Option<String>,
}

/// How a network was written.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Form {
    /// `network NAME = EXPR`.
    Expression,
    /// `network NAME { … }`.
    Netlist,
}

/// A two-terminal network of elements.
///
/// Invariants after [`crate::lower`]: `top ≠ bottom`; the graph is connected; no element
/// joins a node to itself; every node other than the terminals touches at least two
/// neighbours (no dangling elements); there is at least one element. Networks named inside
/// another are expanded in place, so the graph holds only springs, dampers and inerters.
#[derive(Clone, Debug)]
pub struct Network {
    /// Its name.
    pub name: String,
    /// The declaration.
    pub span: Span,
    /// How it was written.
    pub form: Form,
    /// Nodes and elements; parallel elements are parallel edges.
    pub graph: UnGraph<Node, Element>,
    /// The first terminal (the strut's top).
    pub top: NodeIndex,
    /// The second terminal.
    pub bottom: NodeIndex,
}

impl Network {
    /// How many elements the network has.
    pub fn element_count(&self) -> usize {
        self.graph.edge_count()
    }
}
