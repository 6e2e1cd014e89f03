//! A compiled module re-evaluated at new parameter values, without parsing or lowering it
//! again: networks keep their parameter references and vehicles their fields' sources, so
//! only what depends on a changed parameter is reduced or built again.

use mechnet_algebra::BigRational;
use mechnet_network::{FieldValueError, NetworkId, Override, Parameter, ReduceOptions, Reduction, VehicleId};
use mechnet_syntax::{Diagnostic, ast};
use num_traits::ToPrimitive;

use crate::{CompileOptions, CompiledNetwork, CompiledVehicle, Files, Module, Program, Strut};

/// Why a module cannot be evaluated at the values asked for.
#[derive(Clone, Debug, thiserror::Error)]
pub enum ValueError {
    /// No parameter has the name.
    #[error("no parameter named `{0}`; name a `param` of the file")]
    UnknownParameter(String),
    /// The value is NaN or infinite.
    #[error("parameter `{name}` = {value} is not a finite number")]
    NotFinite {
        /// The parameter.
        name: String,
        /// The value given.
        value: f64,
    },
    /// The value is outside the parameter's declared bounds.
    #[error("parameter `{name}` = {value} is outside its bounds {lower} .. {upper} (SI); give a value within them")]
    OutOfBounds {
        /// The parameter.
        name: String,
        /// The value given, SI.
        value: f64,
        /// The lower bound, SI.
        lower: f64,
        /// The upper bound, SI.
        upper: f64,
    },
    /// A vehicle field would take a value it may not have (a negative mass).
    #[error(transparent)]
    Field(#[from] FieldValueError),
    /// A passive element would take a negative value.
    #[error("a {element} of network `{network}` would take `{parameter}` = {value}, but must not be negative")]
    NegativeElement {
        /// The network.
        network: String,
        /// The element's keyword (`spring`, `damper`, `inerter`).
        element: &'static str,
        /// The parameter.
        parameter: String,
        /// Its value, SI.
        value: f64,
    },
    /// A network does not reduce at these values.
    #[error("network `{network}` at these values: {diagnostic}")]
    Network {
        /// The network.
        network: String,
        /// Why.
        diagnostic: Diagnostic,
    },
    /// A vehicle's model cannot be built at these values.
    #[error("vehicle `{vehicle}` at these values: {source}")]
    Model {
        /// The vehicle.
        vehicle: String,
        /// Why.
        source: mechnet_vehicle::CodegenError,
    },
    /// A road is not valid at these values (a bump of negative length).
    #[error("the roads at these values: {diagnostic}")]
    Road {
        /// Why.
        diagnostic: Diagnostic,
    },
    /// A value's text is not a number with an optional unit.
    #[error("parameter `{name}` = {text:?}: {why}; write a number in SI, or a string with a unit such as \"25 kN/m\"")]
    Unreadable {
        /// The parameter.
        name: String,
        /// The text given.
        text: String,
        /// Why it does not read.
        why: String,
    },
    /// A value's unit is of another dimension than the parameter's.
    #[error(
        "parameter `{name}` is {expected}, but {text:?} is {found}; give it in a unit of {expected}, or as a number in SI"
    )]
    WrongDimension {
        /// The parameter.
        name: String,
        /// The text given.
        text: String,
        /// The parameter's dimension, described.
        expected: String,
        /// The value's, described.
        found: String,
    },
}

/// What re-evaluation needs beyond a module's public fields.
#[derive(Debug)]
pub(crate) struct Context {
    /// The networks reduced, each after those it names.
    order: Vec<NetworkId>,
    /// The reductions of the networks reduced but not in the module (named by those in it).
    named: Vec<Option<Reduction>>,
    /// The parameters and roads of the program (bounds left out: values are checked against
    /// them before), lowered again when a road uses a changed parameter; the parameters roads use.
    roads: ast::File,
    road_parameters: Vec<usize>,
    tables: Files,
    overrides: Vec<Override>,
}

impl Context {
    pub(crate) fn new(
        program: &Program,
        options: &CompileOptions,
        parameters: &[Parameter],
        order: Vec<NetworkId>,
        named: Vec<Option<Reduction>>,
    ) -> Context {
        let items: Vec<ast::Item> = program
            .tree
            .items
            .iter()
            .filter(|i| matches!(i, ast::Item::Param(_) | ast::Item::Road(_)))
            .cloned()
            .map(|mut item| {
                if let ast::Item::Param(p) = &mut item {
                    p.bounds = None;
                }
                item
            })
            .collect();
        let road_parameters = items
            .iter()
            .filter_map(|i| match i {
                ast::Item::Road(r) => Some(r),
                _ => None,
            })
            .flat_map(|r| &r.args)
            .filter_map(|(_, v)| match v {
                ast::Value::Name(id) => parameters.iter().position(|p| p.name == id.name),
                ast::Value::Literal(_) => None,
            })
            .collect();
        Context {
            order,
            named,
            roads: ast::File { items, broken: Vec::new(), imports: Vec::new() },
            road_parameters,
            tables: program.tables.clone(),
            overrides: options.overrides.clone(),
        }
    }
}

impl Module {
    /// The module at new parameter values (name, SI value), without parsing or lowering again:
    /// the networks that use a changed parameter are reduced again (their symbolic Q(s) does
    /// not change), the vehicles they or their fields touch are built again, the roads are
    /// redone when one uses a changed parameter; everything else is shared.
    ///
    /// ```
    /// let src = "param k = 24 kN/m in 10 kN/m .. 40 kN/m\nnetwork s = spring(k) | damper(1 kN*s/m)\n";
    /// let module = mechnet::compile(src, &Default::default()).unwrap();
    /// let stiffer = module.with_values(&[("k", 30e3)]).unwrap();
    /// let (num, _) = stiffer.network("s").unwrap().reduction.admittance.exact.coefficients_f64();
    /// assert_eq!(num, vec![30e3, 1e3]);
    /// assert!(module.with_values(&[("k", 50e3)]).is_err()); // outside its bounds
    /// ```
    pub fn with_values(&self, values: &[(&str, f64)]) -> Result<Module, ValueError> {
        self.at_values(values, None)
    }

    /// Parameter `name`'s value written as `text`, in SI: a number (taken as SI) or a number
    /// with a unit of the parameter's dimension, as `--set` takes it.
    ///
    /// ```
    /// let module = mechnet::compile("param k = 24 kN/m\n", &Default::default()).unwrap();
    /// assert_eq!(module.value_of("k", "25 kN/m").unwrap(), 25e3);
    /// assert!(module.value_of("k", "25 kg").is_err());
    /// ```
    pub fn value_of(&self, name: &str, text: &str) -> Result<f64, ValueError> {
        let parameter = self
            .parameters
            .iter()
            .find(|p| p.name == name)
            .ok_or_else(|| ValueError::UnknownParameter(name.to_owned()))?;
        let unreadable = |why: String| ValueError::Unreadable { name: name.to_owned(), text: text.to_owned(), why };
        let quantity = mechnet_syntax::parse_quantity(text).map_err(|d| unreadable(d.message))?;
        let (value, dimension) =
            mechnet_network::units::resolve_quantity(&quantity).map_err(|d| unreadable(d.message))?;
        if let (Some(expected), Some(found)) = (parameter.dimension, dimension)
            && expected != found
        {
            return Err(ValueError::WrongDimension {
                name: name.to_owned(),
                text: text.to_owned(),
                expected: expected.describe(),
                found: found.describe(),
            });
        }
        value.to_f64().filter(|v| v.is_finite()).ok_or_else(|| unreadable("it is beyond the range of f64".into()))
    }

    /// [`Module::with_values`] for vehicle `only` (when given): in the module returned, that
    /// vehicle and the networks it uses are at the new values; the other vehicles are kept as
    /// they were, so handles still index them, and the networks it does not use are left out.
    pub(crate) fn at_values(&self, values: &[(&str, f64)], only: Option<VehicleId>) -> Result<Module, ValueError> {
        let mut parameters = self.parameters.clone();
        let mut changed = vec![false; parameters.len()];
        for &(name, value) in values {
            let i = parameters
                .iter()
                .position(|p| p.name == name)
                .ok_or_else(|| ValueError::UnknownParameter(name.to_owned()))?;
            let exact =
                BigRational::from_float(value).ok_or_else(|| ValueError::NotFinite { name: name.to_owned(), value })?;
            if let Some((lower, upper)) = &parameters[i].bounds {
                let (lower, upper) = (lower.to_f64().unwrap_or(f64::NAN), upper.to_f64().unwrap_or(f64::NAN));
                if !(lower <= value && value <= upper) {
                    return Err(ValueError::OutOfBounds { name: name.to_owned(), value, lower, upper });
                }
            }
            if exact != parameters[i].value {
                changed[i] = true;
                parameters[i].value = exact;
                parameters[i].overridden = true;
            }
        }
        let context = &*self.context;
        let rebuilt_here = |i: usize| only.is_none_or(|id| id.index() == i);
        // Each network the module holds, by where it is in `networks`.
        let mut held: Vec<NetworkId> = vec![NetworkId::new(0); self.networks.len()];
        for (i, place) in self.network_places.iter().enumerate() {
            if let Some(p) = *place {
                held[p] = NetworkId::new(i);
            }
        }
        let needed: Vec<NetworkId> = match only {
            Some(id) => self[id].vehicle.networks(),
            None => held.clone(),
        };

        // Networks, each after those it names: reduced again when one of its parameters, or
        // a network it names, changed.
        let mut redone: Vec<Option<Reduction>> = vec![None; self.arena.len()];
        let numeric = ReduceOptions { symbolic: false, ..ReduceOptions::default() };
        let before = |id: NetworkId| match self.network_places[id.index()] {
            Some(p) => Some(&self.networks[p].reduction),
            None => context.named[id.index()].as_ref(),
        };
        for &id in &context.order {
            let network = &self.arena[id.index()];
            let dirty = network.parameters().iter().any(|&p| changed[p])
                || network.subnetworks().iter().any(|n| redone[n.index()].is_some());
            if !dirty {
                continue;
            }
            // What lowering checks of each element's value: passive elements are not negative.
            for e in network.graph.edge_weights() {
                if let mechnet_network::ElementValue::Param(p) = e.value
                    && changed[p]
                    && num_traits::Signed::is_negative(&parameters[p].value)
                {
                    return Err(ValueError::NegativeElement {
                        network: network.name.clone(),
                        element: e.kind.keyword(),
                        parameter: parameters[p].name.clone(),
                        value: parameters[p].value.to_f64().unwrap_or(f64::NAN),
                    });
                }
            }
            let reductions = |n: NetworkId| redone[n.index()].as_ref().or_else(|| before(n));
            let subnetworks = mechnet_network::Subnetworks { networks: &self.arena, reductions: &reductions };
            let mut reduction = mechnet_network::reduce(network, &parameters, numeric, subnetworks)
                .map_err(|diagnostic| ValueError::Network { network: network.name.clone(), diagnostic })?;
            if let Some(old) = before(id) {
                reduction.admittance.symbolic = old.admittance.symbolic.clone();
            }
            redone[id.index()] = Some(reduction);
        }
        let kept_places: Vec<usize> = (0..self.networks.len()).filter(|&p| needed.contains(&held[p])).collect();
        let mut moved = vec![None; self.networks.len()];
        for (new, &old) in kept_places.iter().enumerate() {
            moved[old] = Some(new);
        }
        let network_places: Vec<Option<usize>> =
            self.network_places.iter().map(|place| place.and_then(|p| moved[p])).collect();
        let networks: Vec<CompiledNetwork> = kept_places
            .iter()
            .map(|&p| match &redone[held[p].index()] {
                Some(r) => CompiledNetwork { network: self.networks[p].network.clone(), reduction: r.clone() },
                None => self.networks[p].clone(),
            })
            .collect();

        // Vehicles: built again when a field or a strut changed.
        let mut rebuilt = Vec::with_capacity(self.vehicles.len());
        for (i, compiled) in self.vehicles.iter().enumerate() {
            if !rebuilt_here(i) {
                rebuilt.push(compiled.clone()); // kept as it was: not asked for
                continue;
            }
            let vehicle = compiled.vehicle.rebind(&parameters)?;
            let struts_changed = vehicle.networks().iter().any(|n| redone[n.index()].is_some());
            if !struts_changed && vehicle.quantities == compiled.vehicle.quantities {
                rebuilt.push(compiled.clone());
                continue;
            }
            let struts: Vec<Strut> = compiled
                .struts
                .iter()
                .map(|s| match &redone[s.network.index()] {
                    Some(r) => Strut { admittance: r.admittance.exact.clone(), ..s.clone() },
                    None => s.clone(),
                })
                .collect();
            let model = mechnet_vehicle::build(&vehicle, struts.as_slice())
                .map_err(|source| ValueError::Model { vehicle: vehicle.name.clone(), source })?;
            rebuilt.push(CompiledVehicle { vehicle, model, struts, certificate: std::sync::OnceLock::new() });
        }

        // Roads: lowered again from their declarations when one uses a changed parameter.
        let roads_change = context.road_parameters.iter().any(|&p| changed[p]);
        let roads = if roads_change {
            let mut overrides = context.overrides.clone();
            overrides.extend(values.iter().map(|&(name, value)| Override::flag(name, format!("{value}"))));
            let (lowered, diagnostics) = mechnet_network::lower(&context.roads, &overrides, &context.tables);
            if let Some(d) = diagnostics.into_iter().find(Diagnostic::is_error) {
                return Err(ValueError::Road { diagnostic: d });
            }
            lowered.roads
        } else {
            self.roads.clone()
        };

        Ok(Module {
            parameters,
            networks,
            vehicles: rebuilt,
            roads,
            studies: self.studies.clone(),
            // Not every network is kept for one vehicle: such a module runs no checks.
            checks: if only.is_some() { Vec::new() } else { self.checks.clone() },
            searches: self.searches.clone(),
            sweeps: self.sweeps.clone(),
            warnings: self.warnings.clone(),
            sources: self.sources.clone(),
            arena: self.arena.clone(),
            network_places,
            context: self.context.clone(),
        })
    }
}
