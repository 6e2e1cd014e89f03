//! A compiled module re-evaluated at new parameter values, without parsing or lowering it
//! again: networks keep their parameter references and vehicles their fields' sources, so
//! only what depends on a changed parameter is reduced or built again.

use std::collections::HashMap;

use mechnet_algebra::BigRational;
use mechnet_network::{FieldValueError, Network, Override, ReduceOptions, Reduction, VehicleId};
use mechnet_syntax::{Diagnostic, ast};
use num_traits::ToPrimitive;

use crate::{CompileOptions, CompiledNetwork, CompiledVehicle, Files, Module, Program};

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
}

/// What re-evaluation needs beyond a module's public fields.
#[derive(Debug)]
pub(crate) struct Context {
    /// Every network lowered, and the indices of those reduced, each after those it names.
    networks: Vec<Network>,
    order: Vec<usize>,
    /// The reductions of the networks reduced but not in the module (named by those in it).
    named: HashMap<String, Reduction>,
    /// The parameters and roads of the program (bounds left out: values are checked against
    /// them before), lowered again when a road uses a changed parameter; the parameters roads use.
    roads: ast::File,
    road_parameters: Vec<String>,
    tables: Files,
    overrides: Vec<Override>,
}

impl Context {
    pub(crate) fn new(
        program: &Program,
        options: &CompileOptions,
        networks: Vec<Network>,
        order: Vec<usize>,
        named: HashMap<String, Reduction>,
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
                ast::Value::Name(id) => Some(id.name.clone()),
                ast::Value::Literal(_) => None,
            })
            .collect();
        Context {
            networks,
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
        let needed: Vec<&str> = match only {
            Some(id) => self[id].vehicle.networks(),
            None => self.networks.iter().map(|n| n.network.name.as_str()).collect(),
        };

        // Networks, each after those it names: reduced again when one of its parameters, or
        // a network it names, changed.
        let kept: HashMap<&str, &CompiledNetwork> =
            self.networks.iter().map(|n| (n.network.name.as_str(), n)).collect();
        let mut redone: HashMap<&str, Reduction> = HashMap::new();
        let numeric = ReduceOptions { symbolic: false, ..ReduceOptions::default() };
        for &i in &context.order {
            let network = &context.networks[i];
            let dirty = network.parameters().iter().any(|&p| changed[p])
                || network.subnetworks().iter().any(|n| redone.contains_key(n));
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
            let lookup = |name: &str| {
                redone.get(name).or_else(|| kept.get(name).map(|n| &n.reduction)).or_else(|| context.named.get(name))
            };
            let mut reduction = mechnet_network::reduce(network, &parameters, numeric, &lookup)
                .map_err(|diagnostic| ValueError::Network { network: network.name.clone(), diagnostic })?;
            if let Some(old) =
                kept.get(network.name.as_str()).map(|n| &n.reduction).or_else(|| context.named.get(&network.name))
            {
                reduction.admittance.symbolic = old.admittance.symbolic.clone();
            }
            redone.insert(&network.name, reduction);
        }
        let kept_places: Vec<usize> =
            (0..self.networks.len()).filter(|&i| needed.contains(&self.networks[i].network.name.as_str())).collect();
        let mut moved = vec![None; self.networks.len()];
        for (new, &old) in kept_places.iter().enumerate() {
            moved[old] = Some(new);
        }
        let network_places = self.network_places.iter().map(|place| place.and_then(|p| moved[p])).collect();
        let networks: Vec<CompiledNetwork> = kept_places
            .iter()
            .map(|&i| &self.networks[i])
            .map(|n| match redone.get(n.network.name.as_str()) {
                Some(r) => CompiledNetwork { network: n.network.clone(), reduction: r.clone() },
                None => n.clone(),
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
            let struts_changed = vehicle.networks().iter().any(|n| redone.contains_key(n));
            if !struts_changed && vehicle.quantities == compiled.vehicle.quantities {
                rebuilt.push(compiled.clone());
                continue;
            }
            let struts: Vec<(String, mechnet_algebra::RationalFn)> = vehicle
                .networks()
                .into_iter()
                .map(|n| {
                    let q = networks.iter().find(|c| c.network.name == n).expect("a strut of the module");
                    (n.to_owned(), q.reduction.admittance.exact.clone())
                })
                .collect();
            let q = |name: &str| struts.iter().find(|(n, _)| n == name).expect("listed").1.clone();
            let model = mechnet_vehicle::build(&vehicle, &q)
                .map_err(|source| ValueError::Model { vehicle: vehicle.name.clone(), source })?;
            rebuilt.push(CompiledVehicle { vehicle, model, struts, certificate: std::sync::OnceLock::new() });
        }

        // Roads: lowered again from their declarations when one uses a changed parameter.
        let roads_change =
            parameters.iter().zip(&changed).any(|(p, &c)| c && context.road_parameters.contains(&p.name));
        let roads = if roads_change {
            let mut overrides = context.overrides.clone();
            overrides.extend(
                values.iter().map(|&(name, value)| Override { name: name.to_owned(), value: format!("{value}") }),
            );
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
            network_places,
            context: self.context.clone(),
        })
    }
}
