//! Lowering of `optimize` studies: variables with their bounds, measures, limits, settings.

use std::collections::HashMap;

use mechnet_algebra::BigRational;
use mechnet_syntax::ast::{self, CallArg, Limit, StudyTerm, TermHead};
use mechnet_syntax::{Code, Diagnostic, Span};
use num_traits::ToPrimitive;

use super::{Entry, Kind, Lowerer};
use crate::handle::{InputId, OutputId, VehicleId};
use crate::ir::{Constraint, Measure, MeasureKind, MeasureSettings, Method, Road, Study, Variable, Vehicle};
use crate::measures::{Family, MeasureDescription};
use crate::suggest::suggest;
use crate::units::Dimension;

/// The fields a study takes.
const FIELDS: [&str; 11] =
    ["vehicle", "vary", "minimize", "subject_to", "method", "until", "dt", "roughness", "speed", "seed", "starts"];

/// Most design variables the L27(3^13) array can take.
pub const MAX_RSM_VARIABLES: usize = 13;

/// Frequency, 1/s (what `Hz` resolves to).
const FREQUENCY: Dimension = Dimension::new(0, 0, -1);

impl Lowerer<'_> {
    /// A study, checked against the vehicles and roads that resolved.
    /// Every error in the study is reported, not only the first.
    pub(super) fn study(&mut self, s: &ast::Study, vehicles: &[Vehicle], roads: &[Road]) -> Option<Study> {
        let (fields, mut ok) = self.block_fields(s, &FIELDS, "a study");
        let vehicle_field = self.required_field(&fields, s, "the study", ("vehicle", "NAME"));
        let vary_field = self.required_field(&fields, s, "the study", ("vary", "k, c"));
        let objective_field = self.required_field(&fields, s, "the study", ("minimize", "peak(zs, hump)"));

        let vehicle = vehicle_field.and_then(|f| self.single_name(f)).and_then(|id| self.known_vehicle(&id));
        let on = vehicle.map(|v| &vehicles[v.index()]);

        let method = match fields.get("method").map(|f| self.single_name(f)) {
            None => Method::Direct,
            Some(None) => {
                ok = false;
                Method::Direct
            }
            Some(Some(id)) => match id.name.as_str() {
                "rsm" => Method::Rsm,
                "direct" => Method::Direct,
                _ => {
                    self.diags.push(
                        Diagnostic::new(Code::UndefinedName, format!("no method `{}`", id.name), id.span, "unknown")
                            .with_help("the methods are `rsm` (the paper's response surfaces) and `direct`"),
                    );
                    ok = false;
                    Method::Direct
                }
            },
        };

        let mut vary = Vec::new();
        for term in vary_field.map_or(&[][..], |f| &f.terms[..]) {
            let Some(v) = self.variable(term) else {
                ok = false;
                continue;
            };
            if vary.iter().any(|w: &Variable| w.parameter == v.parameter) {
                self.diags.push(
                    Diagnostic::new(Code::DuplicateName, "this parameter is varied twice", term.span, "again")
                        .with_help("name each parameter once"),
                );
                ok = false;
                continue;
            }
            vary.push(v);
        }
        if let Some(vary_field) = vary_field
            && method == Method::Rsm
            && vary.len() > MAX_RSM_VARIABLES
        {
            self.diags.push(
                Diagnostic::new(
                    Code::Limit,
                    format!("`rsm` takes at most {MAX_RSM_VARIABLES} variables (the L27 array's columns)"),
                    vary_field.span,
                    "too many",
                )
                .with_help("vary fewer parameters, or use `method = direct`"),
            );
            ok = false;
        }

        let objective = objective_field.and_then(|objective_field| {
            let [objective_term] = &objective_field.terms[..] else {
                self.diags.push(
                    Diagnostic::new(Code::Syntax, "a study minimises one measure", objective_field.span, "several")
                        .with_help("keep one measure in `minimize`; put the others in `subject_to` with limits"),
                );
                return None;
            };
            if objective_term.limit.is_some() {
                self.diags.push(
                    Diagnostic::new(Code::Syntax, "the objective takes no limit", objective_term.span, "limited")
                        .with_help("move the limit to `subject_to = …`"),
                );
                return None;
            }
            self.measure(objective_term, roads, on)
        });

        let mut constraints = Vec::new();
        for term in fields.get("subject_to").map_or(&[][..], |f| &f.terms[..]) {
            if let Some(c) = self.constraint(term, roads, on) {
                constraints.push(c);
            } else {
                ok = false;
            }
        }

        let settings = self.measure_settings(&fields).unwrap_or_else(|| {
            ok = false;
            MeasureSettings::DEFAULT
        });
        let MeasureSettings { until, dt, roughness, speed } = settings;
        let mut setting = |this: &mut Self, key: &str, dim: Dimension, default: f64, example: &str| {
            this.setting(&fields, key, dim, default, example).unwrap_or_else(|| {
                ok = false;
                default
            })
        };
        let seed = setting(self, "seed", Dimension::NONE, 1.0, "1");
        let starts = setting(self, "starts", Dimension::NONE, 8.0, "8");
        let mut bad = |this: &mut Self, span: Span, what: &str| {
            this.diags.push(Diagnostic::new(Code::BadValue, what.to_owned(), span, "here").with_help(
                "a study needs a positive horizon and step (at most 10 000 000 steps), positive roughness and speed, a whole seed and 1 to 1000 starts",
            ));
            ok = false;
        };
        let span_of = |key: &str| fields.get(key).map_or(s.name.span, |f| f.span);
        if !(until > 0.0 && dt > 0.0 && until / dt <= 1e7) {
            bad(self, span_of("dt"), "the horizon and step must be positive, with at most 10 000 000 steps");
        }
        if dt > until {
            bad(self, span_of("dt"), &format!("the step {dt} s is longer than the horizon {until} s"));
        }
        if !(roughness > 0.0 && speed > 0.0) {
            bad(self, span_of("roughness"), "roughness and speed must be positive");
        }
        if !(seed >= 0.0 && seed.fract() == 0.0 && seed < 2f64.powi(63)) {
            bad(self, span_of("seed"), "the seed must be a whole number");
        }
        if !((1.0..=1000.0).contains(&starts) && starts.fract() == 0.0) {
            bad(self, span_of("starts"), "the number of starts must be a whole number from 1 to 1000");
        }
        let (Some(vehicle), Some(objective), true) = (vehicle, objective, ok) else {
            return None;
        };
        Some(Study {
            name: s.name.name.clone(),
            span: s.span,
            vehicle,
            vary,
            objective,
            constraints,
            method,
            settings,
            seed: seed as u64,
            starts: starts as usize,
        })
    }

    /// The fields of a block (`what`: `a study`, `a search`) by key: an unknown or repeated
    /// key is reported (and `false` returned with what was read).
    pub(super) fn block_fields<'f>(
        &mut self,
        s: &'f ast::Study,
        allowed: &[&str],
        what: &str,
    ) -> (HashMap<&'f str, &'f ast::StudyField>, bool) {
        let mut ok = true;
        let mut fields: HashMap<&str, &ast::StudyField> = HashMap::new();
        for f in &s.fields {
            if !allowed.contains(&f.key.name.as_str()) {
                let help = suggest(&f.key.name, allowed.iter().copied(), || {
                    format!("{what}'s fields are {}", allowed.join(", "))
                });
                self.diags.push(
                    Diagnostic::new(
                        Code::UndefinedName,
                        format!("{what} has no field `{}`", f.key.name),
                        f.key.span,
                        "unknown field",
                    )
                    .with_help(help),
                );
                ok = false;
                continue;
            }
            if fields.insert(f.key.name.as_str(), f).is_some() {
                self.diags.push(
                    Diagnostic::new(
                        Code::DuplicateName,
                        format!("field `{}` is given twice", f.key.name),
                        f.key.span,
                        "again",
                    )
                    .with_help("give each field once; list several terms on one line, separated by commas"),
                );
                ok = false;
            }
        }
        (fields, ok)
    }

    /// Field `key` of a block (`what`: `the study`, …), or a `missing-field` diagnostic at its
    /// name with an example.
    pub(super) fn required_field<'f>(
        &mut self,
        fields: &HashMap<&str, &'f ast::StudyField>,
        block: &ast::Study,
        what: &str,
        (key, example): (&str, &str),
    ) -> Option<&'f ast::StudyField> {
        let field = fields.get(key).copied();
        if field.is_none() {
            self.diags.push(
                Diagnostic::new(Code::MissingField, format!("{what} needs `{key}`"), block.name.span, "incomplete")
                    .with_help(format!("add `{key} = {example}`")),
            );
        }
        field
    }

    /// Whether `id` names a vehicle that resolved; a name that is no vehicle is reported (one
    /// that failed to resolve was reported where it is declared).
    pub(super) fn known_vehicle(&mut self, id: &ast::Ident) -> Option<VehicleId> {
        if let Some(vehicle) = self.vehicle_id(id) {
            return Some(vehicle);
        }
        if !matches!(self.lookup(id), Some((Entry::Vehicle(_), _))) {
            let help = "name a vehicle declared in this file";
            self.misnamed(id, Kind::Vehicle, help.into(), |_| help.into());
        }
        None
    }

    /// A constraint: a measure with its limits.
    pub(super) fn constraint(&mut self, term: &StudyTerm, roads: &[Road], on: Option<&Vehicle>) -> Option<Constraint> {
        let measure = self.measure(term, roads, on);
        let Some(limit) = &term.limit else {
            self.diags.push(
                Diagnostic::new(Code::MissingField, "a constraint needs a limit", term.span, "no limit")
                    .with_help("write `… in LO .. HI`, `… <= HI` or `… >= LO`"),
            );
            return None;
        };
        let (lower, upper) = match limit {
            Limit::Within(lo, hi) => (Some(lo), Some(hi)),
            Limit::AtMost(hi) => (None, Some(hi)),
            Limit::AtLeast(lo) => (Some(lo), None),
            Limit::Range(..) | Limit::Equal(..) | Limit::Relative { .. } => {
                self.diags.push(
                    Diagnostic::new(Code::Syntax, "a study's constraint takes `in LO .. HI`, `<= HI` or `>= LO`", term.span, "here")
                        .with_help("write `… in LO .. HI`, `… <= HI` or `… >= LO` (a limit relative to another vehicle, `<= 1.0 * J3(new)`, is for searches)"),
                );
                return None;
            }
        };
        let mut dimension = None;
        let mut value = |this: &mut Self, q: Option<&ast::Quantity>| -> Option<Option<f64>> {
            let Some(q) = q else { return Some(None) };
            let (v, d) = this.resolve(q)?;
            if let (Some(a), Some(b)) = (dimension, d)
                && a != b
            {
                this.diags.push(
                    Diagnostic::new(Code::WrongDimension, "the limits have different dimensions", q.span, "here")
                        .with_help("write both limits in units of the same quantity"),
                );
                return None;
            }
            dimension = dimension.or(d);
            Some(Some(v.to_f64().unwrap_or(f64::NAN)))
        };
        let (lower, upper) = (value(self, lower)?, value(self, upper)?);
        if let (Some(lo), Some(hi)) = (lower, upper)
            && lo > hi
        {
            self.diags.push(
                Diagnostic::new(Code::OutOfBounds, "the lower limit exceeds the upper", term.span, "empty")
                    .with_help("write the smaller limit first"),
            );
            return None;
        }
        let measure = measure?;
        let want = measure.kind.dimension();
        if let Some(got) = dimension
            && want != got
        {
            self.diags.push(
                Diagnostic::new(
                    Code::WrongDimension,
                    format!("`{measure}` is {}, but its limits are {}", want.describe(), got.describe()),
                    measure.span,
                    format!("limits should be {}", want.describe()),
                )
                .with_help("write the limits in units of the measured quantity"),
            );
            return None;
        }
        Some(Constraint { measure, lower, upper, dimension })
    }

    /// A field that must be one bare name.
    pub(super) fn single_name(&mut self, f: &ast::StudyField) -> Option<ast::Ident> {
        match &f.terms[..] {
            [StudyTerm { head: TermHead::Name(id), limit: None, .. }] => Some(id.clone()),
            _ => {
                self.diags.push(
                    Diagnostic::new(
                        Code::Syntax,
                        format!("`{}` takes one name", f.key.name),
                        f.span,
                        "expected a name",
                    )
                    .with_help(format!("write `{} = NAME`", f.key.name)),
                );
                None
            }
        }
    }

    /// `NAME` or `NAME in LO .. HI`: a parameter with bounds (its declared ones by default).
    fn variable(&mut self, term: &StudyTerm) -> Option<Variable> {
        let TermHead::Name(id) = &term.head else {
            self.diags.push(
                Diagnostic::new(Code::Syntax, "expected a parameter to vary", term.span, "not a parameter")
                    .with_help("write `vary = k, c` or `vary = k in 20 kN/m .. 28 kN/m`"),
            );
            return None;
        };
        let index = match self.lookup(id) {
            Some((Entry::Param(i), _)) => i,
            _ => {
                let help = "vary parameters declared with `param`";
                self.misnamed(id, Kind::Parameter, help.into(), |_| help.into());
                return None;
            }
        };
        let declared = self.params[index].bounds.clone();
        let dimension = self.params[index].dimension;
        let (lower, upper) = match &term.limit {
            None => match declared {
                Some((lo, hi)) if lo == hi => {
                    self.diags.push(
                        Diagnostic::new(
                            Code::OutOfBounds,
                            format!("`{}` cannot vary: its bounds are one value", id.name),
                            term.span,
                            "nothing to vary",
                        )
                        .with_label(self.params[index].span, "declared here")
                        .with_help("widen the declared bounds, or stop varying it"),
                    );
                    return None;
                }
                Some(b) => b,
                None => {
                    self.diags.push(
                        Diagnostic::new(
                            Code::MissingField,
                            format!("`{}` has no bounds to vary within", id.name),
                            id.span,
                            "unbounded",
                        )
                        .with_label(self.params[index].span, "declared here")
                        .with_help(format!(
                            "declare bounds (`param {} = … in LO .. HI`) or give them here (`{} in LO .. HI`)",
                            id.name, id.name
                        )),
                    );
                    return None;
                }
            },
            Some(Limit::Within(lo, hi)) => {
                let (lo_v, lo_d) = self.resolve(lo)?;
                let (hi_v, hi_d) = self.resolve(hi)?;
                for (q, d) in [(lo, lo_d), (hi, hi_d)] {
                    if let (Some(d), Some(want)) = (d, dimension)
                        && d != want
                    {
                        self.diags.push(
                            Diagnostic::new(
                                Code::WrongDimension,
                                format!("`{}` is {}, but this bound is {}", id.name, want.describe(), d.describe()),
                                q.span,
                                format!("expected {}", want.describe()),
                            )
                            .with_help("write the bound in the parameter's units"),
                        );
                        return None;
                    }
                }
                let outside = declared.as_ref().is_some_and(|(l, u)| lo_v < *l || hi_v > *u);
                if lo_v >= hi_v || outside {
                    self.diags.push(
                        Diagnostic::new(
                            Code::OutOfBounds,
                            format!("these bounds on `{}` are empty or outside its declared bounds", id.name),
                            term.span,
                            "here",
                        )
                        .with_label(self.params[index].span, "declared here")
                        .with_help("write LO < HI, within the bounds declared on the parameter"),
                    );
                    return None;
                }
                (lo_v, hi_v)
            }
            Some(_) => {
                self.diags.push(
                    Diagnostic::new(Code::Syntax, "a variable needs both bounds", term.span, "one-sided")
                        .with_help(format!("write `{} in LO .. HI`", id.name)),
                );
                return None;
            }
        };
        Some(Variable { parameter: index, lower, upper, span: term.span })
    }

    /// A measure: `peak|max|min|rms(OUTPUT, ROAD)`, `J1`, `J3`, `white_rms(OUTPUT)` or
    /// `band_peak(INPUT:OUTPUT, LO Hz .. HI Hz)`, its outputs and input resolved on vehicle
    /// `on`'s model (`None`: the vehicle did not resolve; the measure is only checked).
    pub(super) fn measure(&mut self, term: &StudyTerm, roads: &[Road], on: Option<&Vehicle>) -> Option<Measure> {
        let unknown = |this: &mut Self, id: &ast::Ident| {
            let help = suggest(&id.name, MeasureDescription::keywords(), || {
                format!("the measures are {}", MeasureDescription::listing())
            });
            this.diags.push(
                Diagnostic::new(Code::UndefinedName, format!("no measure `{}`", id.name), id.span, "unknown")
                    .with_help(help),
            );
            None
        };
        let misuse = |this: &mut Self, example: &str| {
            this.diags.push(
                Diagnostic::new(Code::Syntax, "these are not the measure's arguments", term.span, "here")
                    .with_help(format!("write e.g. `{example}`")),
            );
            None
        };
        let (id, args): (&ast::Ident, &[CallArg]) = match &term.head {
            TermHead::Name(id) => (id, &[]),
            TermHead::Call(id, args) => (id, args),
            TermHead::Quantity(q) => {
                self.diags.push(
                    Diagnostic::new(Code::WrongKind, "expected a measure, found a value", q.span, "a value")
                        .with_help("write a measure such as `peak(zs, hump)` or `J1`"),
                );
                return None;
            }
        };
        let Some(described) = MeasureDescription::find(&id.name) else {
            return unknown(self, id);
        };
        let bare = matches!(term.head, TermHead::Name(_));
        let kind = match described.family {
            Family::J1 | Family::J3 if !bare => return misuse(self, described.example),
            Family::J1 => MeasureKind::J1,
            Family::J3 => MeasureKind::J3,
            Family::Time(statistic) => {
                let [CallArg::Name(output), CallArg::Name(road)] = args else {
                    return misuse(self, described.example);
                };
                let Some(r) = self.road_id(road) else {
                    if !matches!(self.lookup(road), Some((Entry::Road(_), _))) {
                        let help = "name a road declared in this file";
                        self.misnamed(road, Kind::Road, help.into(), |_| help.into());
                    }
                    return None;
                };
                let output = self.output(output, on, term.span)?;
                MeasureKind::Time { statistic, output, road: r }
            }
            Family::WhiteRms => {
                let [CallArg::Name(output)] = args else {
                    return misuse(self, described.example);
                };
                MeasureKind::WhiteRms { output: self.output(output, on, term.span)? }
            }
            Family::BandPeak => {
                let [CallArg::Path(input, output), CallArg::Range(lo, hi)] = args else {
                    return misuse(self, described.example);
                };
                let mut ends = [0.0; 2];
                for (end, q) in ends.iter_mut().zip([lo, hi]) {
                    let (v, d) = self.resolve(q)?;
                    if d.is_some_and(|d| d != FREQUENCY) {
                        self.diags.push(
                            Diagnostic::new(
                                Code::WrongDimension,
                                "a band is in frequencies",
                                q.span,
                                "not a frequency",
                            )
                            .with_help("write the band in Hz, e.g. `1 Hz .. 20 Hz`"),
                        );
                        return None;
                    }
                    *end = v.to_f64().unwrap_or(f64::NAN);
                }
                if !(ends[0] > 0.0 && ends[0] < ends[1] && ends[1].is_finite()) {
                    self.diags.push(
                        Diagnostic::new(
                            Code::BadValue,
                            "the band must run from a positive frequency upwards",
                            term.span,
                            "here",
                        )
                        .with_help("write e.g. `1 Hz .. 20 Hz`"),
                    );
                    return None;
                }
                let (output, input) = (self.output(output, on, term.span), self.input(input, on, term.span));
                MeasureKind::BandPeak { input: input?, output: output?, from_hz: ends[0], to_hz: ends[1] }
            }
        };
        Some(Measure::new(kind, term.span, roads))
    }

    /// The output `id` of vehicle `on`'s model, reported at `span` when it has none.
    fn output(&mut self, id: &ast::Ident, on: Option<&Vehicle>, span: Span) -> Option<OutputId> {
        let vehicle = on?;
        let found = OutputId::of(vehicle.model, &id.name);
        if found.is_none() {
            let outputs: Vec<&str> = vehicle.model.description().outputs.iter().map(|o| o.name).collect();
            self.diags.push(
                Diagnostic::new(
                    Code::UndefinedName,
                    format!("vehicle `{}` ({}) has no output `{}`", vehicle.name, vehicle.model.keyword(), id.name),
                    span,
                    "unknown output",
                )
                .with_help(format!("its outputs are {}", outputs.join(", "))),
            );
        }
        found
    }

    /// The input `id` of vehicle `on`'s model, reported at `span` when it has none.
    fn input(&mut self, id: &ast::Ident, on: Option<&Vehicle>, span: Span) -> Option<InputId> {
        let vehicle = on?;
        let found = InputId::of(vehicle.model, &id.name);
        if found.is_none() {
            let inputs: Vec<&str> = vehicle.model.description().inputs.iter().map(|i| i.name).collect();
            self.diags.push(
                Diagnostic::new(
                    Code::UndefinedName,
                    format!("vehicle `{}` has no input `{}`", vehicle.name, id.name),
                    span,
                    "unknown input",
                )
                .with_help(format!("its inputs are {}", inputs.join(", "))),
            );
        }
        found
    }

    /// The measure settings of a block's fields ([`MeasureSettings::FIELDS`]), each not given
    /// at its default; `None` when one is written wrongly (reported).
    pub(super) fn measure_settings(&mut self, fields: &HashMap<&str, &ast::StudyField>) -> Option<MeasureSettings> {
        let mut settings = MeasureSettings::DEFAULT;
        let mut ok = true;
        for (key, need, example) in MeasureSettings::FIELDS {
            let slot = settings.slot(key).expect("a listed setting");
            match self.setting(fields, key, need, *slot, example) {
                Some(v) => *settings.slot(key).expect("a listed setting") = v,
                None => ok = false,
            }
        }
        ok.then_some(settings)
    }

    /// A setting given as one quantity of dimension `need` (or a plain number), else `default`.
    pub(super) fn setting(
        &mut self,
        fields: &HashMap<&str, &ast::StudyField>,
        key: &str,
        need: Dimension,
        default: f64,
        example: &str,
    ) -> Option<f64> {
        let Some(f) = fields.get(key) else { return Some(default) };
        let [StudyTerm { head: TermHead::Quantity(q), limit: None, .. }] = &f.terms[..] else {
            self.diags.push(
                Diagnostic::new(Code::Syntax, format!("`{key}` takes one value"), f.span, "expected a value")
                    .with_help(format!("write `{key} = {example}`")),
            );
            return None;
        };
        let (v, d): (BigRational, _) = self.resolve(q)?;
        if let Some(d) = d
            && d != need
        {
            self.diags.push(
                Diagnostic::new(
                    Code::WrongDimension,
                    format!("`{key}` needs {}, but the value is {}", need.describe(), d.describe()),
                    q.span,
                    format!("expected {}", need.describe()),
                )
                .with_help(format!("write `{key} = {example}`")),
            );
            return None;
        }
        Some(v.to_f64().unwrap_or(f64::NAN))
    }
}
