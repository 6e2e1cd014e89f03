//! Networks built in code, without source text: elements with SI values combined in series
//! and parallel, lowered to the same IR a `.mnet` expression lowers to and reduced the same
//! way, so a program that generates topologies need not print and re-parse them.

use mechnet_algebra::BigRational;
use mechnet_network::{Element, ElementKind, ElementValue, Form, Network, Node, ReduceOptions, Subnetworks};
use mechnet_syntax::{Code, Diagnostic, Span};
use petgraph::graph::{NodeIndex, UnGraph};

use mechnet_vehicle::Strut;

use crate::{CompiledNetwork, CompiledVehicle, Module};

/// A series-parallel network, built in code.
///
/// ```
/// use mechnet::NetworkSpec as N;
/// // spring(24 kN/m) | (damper(1.5 kN*s/m) -- inerter(15 kg))
/// let s = N::parallel([N::spring(24e3), N::series([N::damper(1.5e3), N::inerter(15.0)])]);
/// let q = s.compile("s").unwrap().reduction.admittance.exact;
/// assert_eq!(q.coefficients_f64().1.len(), 3); // den of degree 2: (s + 100) s
/// ```
#[derive(Clone, Debug, PartialEq)]
pub enum NetworkSpec {
    /// A spring of this stiffness, N/m.
    Spring(f64),
    /// A damper of this damping, N·s/m.
    Damper(f64),
    /// An inerter of this inertance, kg.
    Inerter(f64),
    /// The parts in series (velocities add).
    Series(Vec<NetworkSpec>),
    /// The parts in parallel (forces add).
    Parallel(Vec<NetworkSpec>),
}

impl NetworkSpec {
    /// A spring, N/m.
    pub fn spring(k: f64) -> NetworkSpec {
        NetworkSpec::Spring(k)
    }

    /// A damper, N·s/m.
    pub fn damper(c: f64) -> NetworkSpec {
        NetworkSpec::Damper(c)
    }

    /// An inerter, kg.
    pub fn inerter(b: f64) -> NetworkSpec {
        NetworkSpec::Inerter(b)
    }

    /// Parts in series.
    pub fn series(parts: impl IntoIterator<Item = NetworkSpec>) -> NetworkSpec {
        NetworkSpec::Series(parts.into_iter().collect())
    }

    /// Parts in parallel.
    pub fn parallel(parts: impl IntoIterator<Item = NetworkSpec>) -> NetworkSpec {
        NetworkSpec::Parallel(parts.into_iter().collect())
    }

    /// The IR network `name`: each value exact (the f64's own binary value), every element at
    /// an empty span. Fails on a value that is not finite and positive, or an empty group.
    pub fn to_network(&self, name: &str) -> Result<Network, Diagnostic> {
        let mut graph = UnGraph::<Node, Element>::new_undirected();
        let (top, bottom) = (graph.add_node(Node { name: None }), graph.add_node(Node { name: None }));
        // Iteratively: (spec, from, to).
        let mut work: Vec<(&NetworkSpec, NodeIndex, NodeIndex)> = vec![(self, top, bottom)];
        while let Some((spec, from, to)) = work.pop() {
            match spec {
                NetworkSpec::Spring(v) | NetworkSpec::Damper(v) | NetworkSpec::Inerter(v) => {
                    let kind = match spec {
                        NetworkSpec::Spring(_) => ElementKind::Spring,
                        NetworkSpec::Damper(_) => ElementKind::Damper,
                        _ => ElementKind::Inerter,
                    };
                    let exact = (v.is_finite() && *v > 0.0).then(|| BigRational::from_float(*v)).flatten().ok_or_else(
                        || {
                            Diagnostic::unlocated(
                                Code::BadValue,
                                format!(
                                    "network `{name}`: a {} of {v} (values must be finite and positive)",
                                    kind.keyword()
                                ),
                            )
                            .with_help("give each element a positive value in SI units")
                        },
                    )?;
                    graph.add_edge(
                        from,
                        to,
                        Element { kind, value: ElementValue::Literal(exact), span: Span::default() },
                    );
                }
                NetworkSpec::Parallel(parts) | NetworkSpec::Series(parts) if parts.is_empty() => {
                    return Err(Diagnostic::unlocated(
                        Code::BadValue,
                        format!("network `{name}`: an empty series or parallel group"),
                    )
                    .with_help("give every group at least one part"));
                }
                NetworkSpec::Parallel(parts) => work.extend(parts.iter().map(|p| (p, from, to))),
                NetworkSpec::Series(parts) => {
                    let mut at = from;
                    for (i, p) in parts.iter().enumerate() {
                        let next = if i + 1 == parts.len() { to } else { graph.add_node(Node { name: None }) };
                        work.push((p, at, next));
                        at = next;
                    }
                }
            }
        }
        Ok(Network { name: name.to_owned(), span: Span::default(), form: Form::Expression, graph, top, bottom })
    }

    /// The network reduced: its exact and symbolic admittance (the symbolic one in no
    /// parameters: its values are numbers).
    pub fn compile(&self, name: &str) -> Result<CompiledNetwork, Diagnostic> {
        self.reduced(name, ReduceOptions::default())
    }

    /// Its exact admittance alone (no symbolic form: what a search's exact model reads).
    pub fn exact_admittance(&self, name: &str) -> Result<mechnet_algebra::RationalFn, Diagnostic> {
        let options = ReduceOptions { symbolic: false, ..ReduceOptions::default() };
        Ok(self.reduced(name, options)?.reduction.admittance.exact)
    }

    fn reduced(&self, name: &str, options: ReduceOptions) -> Result<CompiledNetwork, Diagnostic> {
        let network = self.to_network(name)?;
        let reduction = mechnet_network::reduce(&network, &[], options, Subnetworks::NONE)?;
        Ok(CompiledNetwork { network, reduction })
    }
}

impl Module {
    /// Adds network `name`, built in code; fails when the module has one of that name.
    pub fn add_network(&mut self, name: &str, spec: &NetworkSpec) -> Result<&CompiledNetwork, Diagnostic> {
        if self.network(name).is_some() {
            return Err(Diagnostic::unlocated(Code::DuplicateName, format!("the module has a network `{name}`"))
                .with_help("choose another name"));
        }
        let compiled = spec.compile(name)?;
        std::sync::Arc::make_mut(&mut self.arena).push(compiled.network.clone());
        self.network_places.push(Some(self.networks.len()));
        self.networks.push(compiled);
        Ok(self.networks.last().expect("pushed"))
    }

    /// Adds vehicle `name`: vehicle `base` with every strut replaced by network `strut` (as
    /// `vehicle name = base { strut = … }` declares it), its model built.
    pub fn add_vehicle_with_strut(
        &mut self,
        name: &str,
        base: &str,
        strut: &str,
    ) -> Result<&CompiledVehicle, Diagnostic> {
        let missing = |kind: &str, n: &str| {
            Diagnostic::unlocated(Code::BadRequest, format!("no {kind} named `{n}`"))
                .with_help("name one of the module's")
        };
        if self.vehicle(name).is_some() {
            return Err(Diagnostic::unlocated(Code::DuplicateName, format!("the module has a vehicle `{name}`"))
                .with_help("choose another name"));
        }
        let base = self.vehicle(base).ok_or_else(|| missing("vehicle", base))?;
        let id = self.network_id(strut).ok_or_else(|| missing("network", strut))?;
        let network = self.compiled(id).expect("found by name among the reduced");
        let admittance = network.reduction.admittance.exact.clone();
        let strut = Strut { network: id, name: strut.to_owned(), admittance };
        let compiled = Module::with_strut(base, name, strut).map_err(|e| e.diagnostic(base.vehicle.span))?;
        self.vehicles.push(compiled);
        Ok(self.vehicles.last().expect("pushed"))
    }

    /// Vehicle `base` named `name` with every strut the network `strut` (its devices, such as
    /// anti-roll bars, as the base has them), its model built. `strut` need not be one of the
    /// module's: a search's candidate has a handle of its own.
    pub(crate) fn with_strut(
        base: &CompiledVehicle,
        name: &str,
        strut: Strut,
    ) -> Result<CompiledVehicle, mechnet_vehicle::CodegenError> {
        let mut vehicle = base.vehicle.clone();
        vehicle.name = name.to_owned();
        vehicle.struts.iter_mut().for_each(|s| *s = strut.network);
        let devices =
            base.struts.iter().filter(|s| vehicle.devices.values().any(|&d| d == s.network && d != strut.network));
        let struts: Vec<Strut> = std::iter::once(strut.clone()).chain(devices.cloned()).collect();
        let model = mechnet_vehicle::build(&vehicle, struts.as_slice())?;
        Ok(CompiledVehicle { vehicle, model, struts, certificate: std::sync::OnceLock::new() })
    }
}
