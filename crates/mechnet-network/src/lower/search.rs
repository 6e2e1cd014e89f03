//! Lowering of `search` blocks: element limits and value ranges, the static stiffness, the
//! objective and constraints (absolute, or relative to another vehicle's measure).

use mechnet_syntax::ast::{self, Limit, StudyTerm, TermHead};
use std::collections::HashMap;

use mechnet_syntax::{Code, Diagnostic, Span};
use num_traits::ToPrimitive;

use super::Lowerer;
use crate::ir::{
    Constraint, ElementLimits, Measure, MeasureSettings, Road, Search, SearchConstraint, SearchSpace, Vehicle,
};
use crate::measures::Family;
use crate::models::Delay;
use crate::suggest::suggest;
use crate::units::Dimension;

/// The fields a search takes.
const FIELDS: [&str; 14] = [
    "vehicle",
    "elements",
    "admittance",
    "values",
    "require",
    "minimize",
    "subject_to",
    "keep",
    "until",
    "dt",
    "roughness",
    "speed",
    "seed",
    "starts",
];

/// The element kinds a search builds networks of, in the order of [`Search::ranges`].
const KINDS: [ast::ElementKind; 3] = ast::ElementKind::ALL;

/// Most elements a search may enumerate networks of (the count grows about 4× per element).
pub const MAX_SEARCH_ELEMENTS: usize = 8;

/// Most McMillan degree a positive-real search takes (its parameters grow as the degree's
/// square; docs/search.md says where the time goes).
pub const MAX_POSITIVE_REAL_DEGREE: usize = 4;

/// `admittance = positive_real(degree <= N)`: the call and its bound's name.
const POSITIVE_REAL: &str = "positive_real";
const DEGREE: &str = "degree";
/// The example the messages give.
const POSITIVE_REAL_EXAMPLE: &str = "positive_real(degree <= 3)";

impl Lowerer<'_> {
    /// A search, checked against the vehicles and roads that resolved; every error is reported.
    pub(super) fn search(&mut self, s: &ast::Study, vehicles: &[Vehicle], roads: &[Road]) -> Option<Search> {
        let (fields, mut ok) = self.block_fields(s, &FIELDS, "a search");
        let vehicle_field = self.required_field(&fields, s, "the search", ("vehicle", "NAME"));
        let objective_field = self.required_field(&fields, s, "the search", ("minimize", "J1"));
        ok &= vehicle_field.is_some() && objective_field.is_some();

        let vehicle = vehicle_field.and_then(|f| self.single_name(f)).and_then(|id| self.known_vehicle(&id));
        let on = vehicle.map(|v| &vehicles[v.index()]);

        let space = match (fields.get("elements").copied(), fields.get("admittance").copied()) {
            (Some(_), Some(admittance)) => {
                self.diags.push(
                    Diagnostic::new(
                        Code::BadValue,
                        "a search takes `elements` or `admittance`, not both",
                        admittance.span,
                        "second space",
                    )
                    .with_help("search layouts with `elements` in one block and every positive-real admittance with `admittance` in another"),
                );
                None
            }
            (Some(elements), None) => self.layouts(s, elements, fields.get("values").copied()),
            (None, Some(admittance)) => self.positive_real(admittance, &fields),
            (None, None) => {
                self.diags.push(
                    Diagnostic::new(Code::MissingField, "the search needs `elements` or `admittance`", s.name.span, "incomplete")
                        .with_help(format!("add `elements = spring <= 2, damper <= 2, inerter <= 1, total <= 5` (with `values`) to search layouts, or `admittance = {POSITIVE_REAL_EXAMPLE}` to search every passive strut")),
                );
                None
            }
        };
        ok &= space.is_some();

        // `require = static_stiffness == 24 kN/m ± 0.5 %`
        let mut static_stiffness = None;
        for term in fields.get("require").map_or(&[][..], |f| &f.terms[..]) {
            let (TermHead::Name(id), Some(Limit::Equal(q, tolerance))) = (&term.head, &term.limit) else {
                self.bad_term(term, "a requirement", "static_stiffness == 24 kN/m ± 0.5 %");
                ok = false;
                continue;
            };
            if id.name != "static_stiffness" {
                self.unknown_kind(id, &["static_stiffness"]);
                ok = false;
                continue;
            }
            let Some(value) = self.value_in(q, Dimension::STIFFNESS) else {
                ok = false;
                continue;
            };
            let allowance = match tolerance {
                None => 0.0,
                Some(ast::Tolerance::Percent(p, _)) => p.parse::<f64>().map_or(f64::NAN, |p| p / 100.0 * value),
                Some(ast::Tolerance::Absolute(t)) => self.value_in(t, Dimension::STIFFNESS).unwrap_or(f64::NAN),
            };
            if !(value > 0.0 && allowance >= 0.0) {
                self.diags.push(
                    Diagnostic::new(
                        Code::BadValue,
                        "the static stiffness must be positive, its tolerance not negative",
                        term.span,
                        "here",
                    )
                    .with_help("write e.g. `static_stiffness == 24 kN/m ± 0.5 %`"),
                );
                ok = false;
                continue;
            }
            static_stiffness = Some((value, allowance));
        }

        let objective = objective_field.and_then(|f| match &f.terms[..] {
            [term] if term.limit.is_none() => self.measure(term, roads, on),
            _ => {
                self.diags.push(
                    Diagnostic::new(Code::Syntax, "a search minimises one measure, without a limit", f.span, "here")
                        .with_help("keep one measure in `minimize`; put limits in `subject_to`"),
                );
                None
            }
        });

        let mut constraints = Vec::new();
        for term in fields.get("subject_to").map_or(&[][..], |f| &f.terms[..]) {
            match self.search_constraint(term, vehicles, roads, on) {
                Some(c) => constraints.push(c),
                None => ok = false,
            }
        }

        let settings = self.measure_settings(&fields).unwrap_or_else(|| {
            ok = false;
            MeasureSettings::DEFAULT
        });
        let mut setting = |this: &mut Self, key: &str, dim: Dimension, default: f64, example: &str| {
            this.setting(&fields, key, dim, default, example).unwrap_or_else(|| {
                ok = false;
                default
            })
        };
        let keep = setting(self, "keep", Dimension::NONE, 20.0, "20");
        let seed = setting(self, "seed", Dimension::NONE, 1.0, "1");
        let starts = setting(self, "starts", Dimension::NONE, 4.0, "4");
        let whole = |x: f64, max: f64| x >= 1.0 && x <= max && x.fract() == 0.0;
        let counts_ok = whole(keep, 1e6) && whole(seed + 1.0, 2f64.powi(53)) && whole(starts, 100.0);
        let horizon_ok = settings.until > 0.0 && settings.dt > 0.0 && settings.until / settings.dt <= 1e7;
        if !(counts_ok && horizon_ok && settings.roughness > 0.0 && settings.speed > 0.0) {
            self.diags.push(
                Diagnostic::new(Code::BadValue, "a setting of the search is out of range", s.name.span, "here").with_help(
                    "`keep` is a whole number from 1, `seed` a whole number, `starts` 1 to 100; the horizon, step, roughness and speed are positive",
                ),
            );
            ok = false;
        }
        if matches!(space, Some(SearchSpace::PositiveReal { .. })) && static_stiffness.is_none() {
            self.diags.push(
                Diagnostic::new(
                    Code::MissingField,
                    "a positive-real search needs a required static stiffness",
                    s.name.span,
                    "incomplete",
                )
                .with_help(
                    "add `require = static_stiffness == 24 kN/m ± 0.5 %`: it fixes the admittance's residue at s = 0",
                ),
            );
            ok = false;
        }
        if let (Some(SearchSpace::PositiveReal { .. }), Some(v), Some(field), Some(objective)) =
            (space, on, vehicle_field, &objective)
        {
            let mut measures = vec![objective];
            measures.extend(constraints.iter().map(|c: &SearchConstraint| &c.constraint.measure));
            ok &= self.positive_real_needs((v, field.span), &measures);
        }
        let (Some(vehicle), Some(objective), Some(space), true) = (vehicle, objective, space, ok) else {
            return None;
        };
        Some(Search {
            name: s.name.name.clone(),
            span: s.span,
            vehicle,
            space,
            static_stiffness,
            objective,
            constraints,
            keep: keep as usize,
            settings,
            seed: seed as u64,
            starts: starts as usize,
        })
    }

    /// `elements = spring <= 2, …` and `values = spring 5 kN/m .. 100 kN/m, …`.
    fn layouts(
        &mut self,
        s: &ast::Study,
        elements_field: &ast::StudyField,
        values_field: Option<&ast::StudyField>,
    ) -> Option<SearchSpace> {
        let mut ok = true;
        if values_field.is_none() {
            self.diags.push(
                Diagnostic::new(Code::MissingField, "the search needs `values`", s.name.span, "incomplete").with_help(
                    "add `values = spring 5 kN/m .. 100 kN/m, damper 200 N*s/m .. 5000 N*s/m, inerter 1 kg .. 60 kg`",
                ),
            );
            ok = false;
        }
        let elements_field = Some(elements_field);
        // `elements = spring <= 2, damper <= 2, inerter <= 1, total <= 5`
        let mut limits = ElementLimits { spring: 0, damper: 0, inerter: 0, total: 0 };
        let mut total = None;
        for term in elements_field.map_or(&[][..], |f| &f.terms[..]) {
            let (TermHead::Name(id), Some(Limit::AtMost(q))) = (&term.head, &term.limit) else {
                self.bad_term(term, "an element limit", "spring <= 2");
                ok = false;
                continue;
            };
            let Some(n) = self.count(q, MAX_SEARCH_ELEMENTS) else {
                ok = false;
                continue;
            };
            match id.name.as_str() {
                "spring" => limits.spring = n,
                "damper" => limits.damper = n,
                "inerter" => limits.inerter = n,
                "total" => total = Some(n),
                _ => {
                    self.unknown_kind(id, &["spring", "damper", "inerter", "total"]);
                    ok = false;
                }
            }
        }
        let sum = limits.spring + limits.damper + limits.inerter;
        limits.total = total.unwrap_or(sum).min(sum);
        if let Some(field) = elements_field
            && limits.total == 0
            && ok
        {
            self.diags.push(
                Diagnostic::new(Code::BadValue, "the search allows no elements", field.span, "none")
                    .with_help("allow at least one spring: `elements = spring <= 2, damper <= 1`"),
            );
            ok = false;
        }
        if limits.total > MAX_SEARCH_ELEMENTS {
            self.diags.push(
                Diagnostic::new(
                    Code::Limit,
                    format!("a search takes networks of at most {MAX_SEARCH_ELEMENTS} elements"),
                    elements_field.map_or(s.name.span, |f| f.span),
                    "too many",
                )
                .with_help(
                    "lower `total`; docs/search.md says how the count grows with it, and how to shard a large search",
                ),
            );
            ok = false;
        }

        // `values = spring 5 kN/m .. 100 kN/m, …`: a range for each kind allowed.
        let mut ranges: [Option<(f64, f64)>; 3] = [None; 3];
        for term in values_field.map_or(&[][..], |f| &f.terms[..]) {
            let (TermHead::Name(id), Some(Limit::Range(lo, hi, None) | Limit::Within(lo, hi))) =
                (&term.head, &term.limit)
            else {
                self.bad_term(term, "a range of values", "spring 5 kN/m .. 100 kN/m");
                ok = false;
                continue;
            };
            let Some(k) = KINDS.iter().position(|k| k.keyword() == id.name) else {
                self.unknown_kind(id, &["spring", "damper", "inerter"]);
                ok = false;
                continue;
            };
            let need = crate::units::element_dimension(KINDS[k]);
            match (self.value_in(lo, need), self.value_in(hi, need)) {
                (Some(lo), Some(hi)) if 0.0 < lo && lo < hi && hi.is_finite() => ranges[k] = Some((lo, hi)),
                (Some(_), Some(_)) => {
                    self.diags.push(
                        Diagnostic::new(Code::OutOfBounds, "the range is empty or not positive", term.span, "here")
                            .with_help("write 0 < LO < HI: element values are positive"),
                    );
                    ok = false;
                }
                _ => ok = false,
            }
        }
        let allowed = [limits.spring, limits.damper, limits.inerter];
        for (k, kind) in KINDS.iter().enumerate() {
            if let Some(field) = values_field
                && allowed[k] > 0
                && ranges[k].is_none()
            {
                self.diags.push(
                    Diagnostic::new(
                        Code::MissingField,
                        format!("the search allows {}s but gives no range of their values", kind.keyword()),
                        field.span,
                        "no range",
                    )
                    .with_help(format!("add `{} LO .. HI` to `values`", kind.keyword())),
                );
                ok = false;
            }
        }

        let ranges = ranges.map(|r| r.unwrap_or((1.0, 1.0)));
        ok.then_some(SearchSpace::Layouts { limits, ranges })
    }

    /// `admittance = positive_real(degree <= N)`, in a search without `values` or `keep`.
    fn positive_real(
        &mut self,
        field: &ast::StudyField,
        fields: &HashMap<&str, &ast::StudyField>,
    ) -> Option<SearchSpace> {
        for (key, why) in [
            ("values", "the admittance's coefficients are free, and `require` fixes its static stiffness"),
            ("keep", "it reports the best strut of each degree"),
        ] {
            if let Some(f) = fields.get(key) {
                self.diags.push(
                    Diagnostic::new(
                        Code::BadValue,
                        format!("a positive-real search takes no `{key}`"),
                        f.span,
                        "not read",
                    )
                    .with_help(format!("remove `{key}`: {why}")),
                );
                return None;
            }
        }
        let expected = |this: &mut Self, span, what: &str| {
            this.diags.push(
                Diagnostic::new(Code::BadValue, format!("expected `{POSITIVE_REAL_EXAMPLE}`, {what}"), span, "here")
                    .with_help(format!(
                        "write e.g. `admittance = {POSITIVE_REAL_EXAMPLE}`: every positive-real admittance of McMillan degree 1 to N"
                    )),
            );
        };
        let [term] = &field.terms[..] else {
            expected(self, field.span, "one term");
            return None;
        };
        let (TermHead::Call(id, args), None) = (&term.head, &term.limit) else {
            expected(self, term.span, "a call without a limit");
            return None;
        };
        if id.name != POSITIVE_REAL {
            self.unknown_kind(id, &[POSITIVE_REAL]);
            return None;
        }
        let q = match &args[..] {
            [ast::CallArg::AtMost(key, q)] if key.name == DEGREE => q,
            [ast::CallArg::AtMost(key, _)] => {
                self.unknown_kind(key, &[DEGREE]);
                return None;
            }
            [] => {
                expected(self, term.span, "with its bound");
                return None;
            }
            [_] => {
                expected(self, term.span, "its bound written `degree <= N`");
                return None;
            }
            [_, ..] => {
                expected(self, term.span, "with one bound");
                return None;
            }
        };
        let n = self.value_in(q, Dimension::NONE)?;
        if !(n >= 1.0 && n <= MAX_POSITIVE_REAL_DEGREE as f64 && n.fract() == 0.0) {
            self.diags.push(
                Diagnostic::new(
                    Code::BadValue,
                    format!("a positive-real search takes a degree from 1 to {MAX_POSITIVE_REAL_DEGREE}"),
                    q.span,
                    "here",
                )
                .with_help(format!(
                    "write `degree <= N` with N a whole number from 1 to {MAX_POSITIVE_REAL_DEGREE} (docs/search.md says why the limit)"
                )),
            );
            return None;
        }
        Some(SearchSpace::PositiveReal { max_degree: n as usize })
    }

    /// What a positive-real search needs of its vehicle and measures: wheels that meet the
    /// road at once (no wheelbase delay) and white-road measures only, which its gradients
    /// are of; every breach is reported, at the vehicle field or at the measure.
    fn positive_real_needs(&mut self, vehicle: (&Vehicle, Span), measures: &[&Measure]) -> bool {
        let mut ok = true;
        let (v, span) = vehicle;
        if v.model.description().inputs.iter().any(|i| matches!(i.delay, Delay::Wheelbase(..))) {
            self.diags.push(
                Diagnostic::new(
                    Code::BadValue,
                    format!(
                        "a positive-real search needs wheels that meet the road at once, but vehicle `{}` is a {}, whose rear wheels follow the front by the wheelbase",
                        v.name,
                        v.model.keyword()
                    ),
                    span,
                    "delayed wheels",
                )
                .with_help("search every passive strut of a quarter_car or a half_car, or search layouts (`elements`) of this one"),
            );
            ok = false;
        }
        for m in measures {
            if !matches!(m.kind.family(), Family::J1 | Family::J3 | Family::WhiteRms) {
                self.diags.push(
                    Diagnostic::new(
                        Code::BadValue,
                        format!("a positive-real search optimises white-road measures by their gradients, and `{m}` is not one"),
                        m.span,
                        "not a white-road measure",
                    )
                    .with_help("use J1, J3 or white_rms(OUTPUT) here, or search layouts (`elements`), which take every measure"),
                );
                ok = false;
            }
        }
        ok
    }

    /// `MEASURE <= HI`, `MEASURE in LO .. HI`, or `MEASURE <= F * MEASURE(VEHICLE)`.
    fn search_constraint(
        &mut self,
        term: &StudyTerm,
        vehicles: &[Vehicle],
        roads: &[Road],
        on: Option<&Vehicle>,
    ) -> Option<SearchConstraint> {
        let Some(Limit::Relative { at_most, factor, reference }) = &term.limit else {
            let constraint = self.constraint(term, roads, on)?;
            return Some(SearchConstraint { constraint, relative_to: None });
        };
        let unlimited = StudyTerm { limit: None, ..term.clone() };
        let measure: Measure = self.measure(&unlimited, roads, on)?;
        // The reference is the same measure with the vehicle as its first argument.
        let vehicle = match (reference, &term.head) {
            (TermHead::Call(name, args), head) if head_name(head) == Some(&name.name) => match &args[..] {
                [ast::CallArg::Name(v), ..] => Some(v.clone()),
                _ => None,
            },
            _ => None,
        };
        let Some(vehicle) = vehicle else {
            let name = head_name(&term.head).map_or("J3", String::as_str);
            self.diags.push(
                Diagnostic::new(
                    Code::Syntax,
                    "a relative limit names the same measure of another vehicle",
                    term.span,
                    "here",
                )
                .with_help(format!("write e.g. `{name} <= 1.0 * {name}(VEHICLE)`")),
            );
            return None;
        };
        let other = self.known_vehicle(&vehicle)?;
        let other_measure = self.measure(&unlimited, roads, Some(&vehicles[other.index()]))?;
        let f = self.value_in(factor, Dimension::NONE)?;
        if !(f > 0.0 && f.is_finite()) {
            self.diags.push(
                Diagnostic::new(Code::BadValue, "the factor must be positive", factor.span, "here")
                    .with_help("write e.g. `J3 <= 1.0 * J3(new)`"),
            );
            return None;
        }
        let (lower, upper) = if *at_most { (None, Some(f)) } else { (Some(f), None) };
        Some(SearchConstraint {
            constraint: Constraint { measure, lower, upper, dimension: None },
            relative_to: Some((other, other_measure)),
        })
    }

    /// A quantity in SI, checked to be of dimension `need` (a bare number is taken as SI).
    fn value_in(&mut self, q: &ast::Quantity, need: Dimension) -> Option<f64> {
        let (v, d) = self.resolve(q)?;
        if let Some(d) = d
            && d != need
        {
            self.diags.push(
                Diagnostic::new(
                    Code::WrongDimension,
                    format!("expected {}, but the value is {}", need.describe(), d.describe()),
                    q.span,
                    format!("expected {}", need.describe()),
                )
                .with_help(format!("write the value in a unit of {}", need.describe())),
            );
            return None;
        }
        v.to_f64()
    }

    /// A whole number from 0 to `max`.
    fn count(&mut self, q: &ast::Quantity, max: usize) -> Option<usize> {
        let v = self.value_in(q, Dimension::NONE)?;
        if v >= 0.0 && v.fract() == 0.0 && v <= max as f64 {
            return Some(v as usize);
        }
        self.diags.push(
            Diagnostic::new(Code::BadValue, format!("expected a whole number from 0 to {max}"), q.span, "here")
                .with_help("write e.g. `spring <= 2`"),
        );
        None
    }

    fn bad_term(&mut self, term: &StudyTerm, what: &str, example: &str) {
        self.diags.push(
            Diagnostic::new(Code::Syntax, format!("expected {what}"), term.span, "here")
                .with_help(format!("write e.g. `{example}`")),
        );
    }

    fn unknown_kind(&mut self, id: &ast::Ident, known: &[&str]) {
        let help = suggest(&id.name, known.iter().copied(), || format!("write one of {}", known.join(", ")));
        self.diags.push(
            Diagnostic::new(
                Code::UndefinedName,
                format!("`{}` is not one of {}", id.name, known.join(", ")),
                id.span,
                "unknown",
            )
            .with_help(help),
        );
    }
}

fn head_name(head: &TermHead) -> Option<&String> {
    match head {
        TermHead::Name(id) | TermHead::Call(id, _) => Some(&id.name),
        TermHead::Quantity(_) => None,
    }
}
