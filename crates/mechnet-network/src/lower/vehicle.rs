//! Lowering of vehicles: a derived vehicle's fields gathered from its bases, every field of
//! the model resolved, the networks at its strut positions and devices named.

use std::collections::{HashMap, HashSet};

use mechnet_algebra::BigRational;
use mechnet_syntax::ast::{self, Item, Value};
use mechnet_syntax::{Code, Diagnostic, Span};
use num_traits::Signed;

use super::{Entry, Kind, Lowerer};
use crate::handle::NetworkId;
use crate::ir::{FieldSource, Vehicle, VehicleModel};
use crate::models::{Field, FieldDefault, FieldKind, StrutPosition};
use crate::suggest::suggest;
use crate::units::{Dimension, resolve_quantity};

/// A roll stiffness, N·m/rad (a moment per unit angle).
const ROLL_STIFFNESS: Dimension = Dimension::new(1, 2, -2);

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

impl Lowerer<'_> {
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
            let Some((Entry::Vehicle(j), _)) = self.lookup(&current.model) else {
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

    pub(super) fn vehicle(&mut self, declared: &ast::Vehicle) -> Option<Vehicle> {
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
        let mut struts: HashMap<&str, NetworkId> = HashMap::new();
        let mut seen: HashMap<&str, Span> = HashMap::new();
        let mut roll_rates: Vec<(&str, &str, BigRational, Option<usize>)> = Vec::new();
        let mut sources: std::collections::BTreeMap<&'static str, FieldSource> = std::collections::BTreeMap::new();
        // The parameter a field's value names, if it names one.
        let parameter_of = |this: &Self, f: &ast::Field| match &f.value {
            Value::Name(id) => match this.lookup(id) {
                Some((Entry::Param(i), _)) => Some(i),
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
                    Value::Name(id) => match self.lookup(id) {
                        Some((Entry::Network(i), _)) => {
                            if let Some(&network) = self.network_ids.get(&i) {
                                struts.insert(name, network);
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
                            if matches!(self.lookup(id), Some((Entry::Network(_), _)))) =>
                {
                    let Value::Name(id) = &f.value else { unreachable!("matched above") };
                    match self.lookup(id) {
                        Some((Entry::Network(i), _)) if self.network_ids.contains_key(&i) => {
                            devices.insert(name, self.network_ids[&i]);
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
                FieldKind::Quantity(need) => match self.field_quantity(f, need, default.allows_zero()) {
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
                (FieldKind::Quantity(_), FieldDefault::Unset) => {} // only a fallback for others
                (FieldKind::Quantity(_), FieldDefault::Value(d)) => {
                    quantities.insert(name, mechnet_algebra::parse_decimal(d).expect("default"));
                }
                (_, FieldDefault::Required) => {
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
                (FieldKind::Strut, _) => {}
            }
        }
        // Each position's network: its own field, else its fallback.
        let at = |p: &StrutPosition| struts.get(p.field).or_else(|| p.fallback.and_then(|f| struts.get(f))).cloned();
        let positions: Option<Vec<NetworkId>> = description.struts.iter().map(at).collect();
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
            Value::Name(id) => match self.lookup(id) {
                Some((Entry::Param(i), _)) => self.params[i].dimension,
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
            Value::Name(id) => match self.lookup(id) {
                Some((Entry::Param(i), _)) => {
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
}
