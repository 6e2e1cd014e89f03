//! Lowering of `sweep` blocks: the varied parameters with their grids (or a sample size), and
//! the measures.

use mechnet_syntax::ast::{self, Limit, Step, TermHead};
use mechnet_syntax::{Code, Diagnostic};
use num_traits::ToPrimitive;

use super::{Entry, Kind, Lowerer};
use crate::ir::{MeasureSettings, Road, Sweep, SweepAxis, Vehicle};
use crate::units::Dimension;

/// The fields a sweep takes.
const FIELDS: [&str; 9] = ["vehicle", "vary", "samples", "seed", "measure", "until", "dt", "roughness", "speed"];

/// Most points a sweep evaluates.
pub const MAX_SWEEP_POINTS: usize = 1_000_000;

impl Lowerer<'_> {
    /// A sweep, checked against the vehicles and roads that resolved; every error is reported.
    pub(super) fn sweep(&mut self, s: &ast::Study, vehicles: &[Vehicle], roads: &[Road]) -> Option<Sweep> {
        let (fields, mut ok) = self.block_fields(s, &FIELDS, "a sweep");
        let vehicle_field = self.required_field(&fields, s, "the sweep", ("vehicle", "NAME"));
        let vary_field = self.required_field(&fields, s, "the sweep", ("vary", "k 20 kN/m .. 28 kN/m by 0.5 kN/m"));
        let measure_field = self.required_field(&fields, s, "the sweep", ("measure", "J1, J3"));
        ok &= [vehicle_field, vary_field, measure_field].iter().all(Option::is_some);
        let vehicle = vehicle_field.and_then(|f| self.single_name(f)).and_then(|id| self.known_vehicle(&id));
        let on = vehicle.map(|v| &vehicles[v.index()]);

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
        let samples = fields.contains_key("samples").then(|| setting(self, "samples", Dimension::NONE, 100.0, "2000"));
        let seed = setting(self, "seed", Dimension::NONE, 1.0, "1");

        let mut axes: Vec<SweepAxis> = Vec::new();
        for term in vary_field.map_or(&[][..], |f| &f.terms[..]) {
            let (TermHead::Name(id), Some(Limit::Range(lo, hi, step))) = (&term.head, &term.limit) else {
                self.diags.push(
                    Diagnostic::new(Code::Syntax, "expected a parameter and its range", term.span, "here").with_help(
                        "write `k 20 kN/m .. 28 kN/m by 0.5 kN/m` or `b 0 kg .. 40 kg in 41` (with `samples = N`, the step may be left out)",
                    ),
                );
                ok = false;
                continue;
            };
            let index = match self.lookup(id) {
                Some((Entry::Param(i), _)) => i,
                _ => {
                    let help = "vary parameters declared with `param`";
                    self.misnamed(id, Kind::Parameter, help.into(), |_| help.into());
                    ok = false;
                    continue;
                }
            };
            if axes.iter().any(|a| a.parameter == index) {
                self.diags.push(
                    Diagnostic::new(Code::DuplicateName, "this parameter is varied twice", term.span, "again")
                        .with_help("name each parameter once"),
                );
                ok = false;
                continue;
            }
            let dimension = self.params[index].dimension;
            let value = |this: &mut Self, q: &ast::Quantity| -> Option<f64> {
                let (v, d) = this.resolve(q)?;
                if let (Some(d), Some(want)) = (d, dimension)
                    && d != want
                {
                    this.diags.push(
                        Diagnostic::new(
                            Code::WrongDimension,
                            format!("`{}` is {}, but this value is {}", id.name, want.describe(), d.describe()),
                            q.span,
                            format!("expected {}", want.describe()),
                        )
                        .with_help("write the range in the parameter's units"),
                    );
                    return None;
                }
                v.to_f64()
            };
            let (Some(lower), Some(upper)) = (value(self, lo), value(self, hi)) else {
                ok = false;
                continue;
            };
            let declared = self.params[index].bounds.as_ref().map(|(l, u)| (l.to_f64(), u.to_f64()));
            let outside = declared.is_some_and(|(l, u)| l.is_some_and(|l| lower < l) || u.is_some_and(|u| upper > u));
            if !(lower < upper && lower.is_finite() && upper.is_finite()) || outside {
                self.diags.push(
                    Diagnostic::new(
                        Code::OutOfBounds,
                        format!("this range of `{}` is empty or outside its declared bounds", id.name),
                        term.span,
                        "here",
                    )
                    .with_label(self.params[index].span, "declared here")
                    .with_help("write LO < HI, within the bounds declared on the parameter"),
                );
                ok = false;
                continue;
            }
            let values = match step {
                Some(Step::By(q)) => match value(self, q) {
                    Some(h) if h > 0.0 && (upper - lower) / h <= MAX_SWEEP_POINTS as f64 => {
                        // LO + i·STEP up to HI, the last within rounding of HI taken as HI.
                        let n = ((upper - lower) / h * (1.0 + 1e-12)).floor() as usize;
                        (0..=n).map(|i| (lower + i as f64 * h).min(upper)).collect()
                    }
                    Some(_) => {
                        self.bad_count(q.span, "the step must be positive, with at most 1 000 000 points");
                        ok = false;
                        continue;
                    }
                    None => {
                        ok = false;
                        continue;
                    }
                },
                Some(Step::Count(q)) => match value(self, q) {
                    Some(n) if n >= 2.0 && n.fract() == 0.0 && n <= MAX_SWEEP_POINTS as f64 => {
                        let n = n as usize;
                        (0..n).map(|i| lower + (upper - lower) * i as f64 / (n - 1) as f64).collect()
                    }
                    _ => {
                        self.bad_count(q.span, "the number of points must be a whole number from 2");
                        ok = false;
                        continue;
                    }
                },
                None if samples.is_some() => Vec::new(),
                None => {
                    self.diags.push(
                        Diagnostic::new(Code::MissingField, "the range has no step", term.span, "no step")
                            .with_help("write `… by STEP` or `… in COUNT`, or sample the ranges with `samples = N`"),
                    );
                    ok = false;
                    continue;
                }
            };
            axes.push(SweepAxis { parameter: index, lower, upper, values });
        }
        let points: f64 = match samples {
            Some(n) => n,
            None => axes.iter().map(|a| a.values.len() as f64).product(),
        };
        if let Some(n) = samples
            && !(n >= 1.0 && n.fract() == 0.0)
        {
            self.bad_count(fields["samples"].span, "`samples` must be a whole number from 1");
            ok = false;
        }
        if points > MAX_SWEEP_POINTS as f64 {
            self.diags.push(
                Diagnostic::new(
                    Code::Limit,
                    format!("the sweep has {points} points; at most {MAX_SWEEP_POINTS} are evaluated"),
                    vary_field.map_or(s.name.span, |f| f.span),
                    "too many",
                )
                .with_help("take larger steps, fewer parameters, or `samples = N`"),
            );
            ok = false;
        }
        if !(seed >= 0.0 && seed.fract() == 0.0 && seed < 2f64.powi(53)) {
            self.bad_count(fields.get("seed").map_or(s.name.span, |f| f.span), "the seed must be a whole number");
            ok = false;
        }
        let mut measures = Vec::new();
        for term in measure_field.map_or(&[][..], |f| &f.terms[..]) {
            if term.limit.is_some() {
                self.diags.push(
                    Diagnostic::new(Code::Syntax, "a sweep's measure takes no limit", term.span, "limited")
                        .with_help("a sweep reports values; put limits in a `check` or a study"),
                );
                ok = false;
                continue;
            }
            match self.measure(term, roads, on) {
                Some(m) => measures.push(m),
                None => ok = false,
            }
        }
        let (Some(vehicle), true) = (vehicle, ok) else {
            return None;
        };
        Some(Sweep {
            name: s.name.name.clone(),
            span: s.span,
            vehicle,
            axes,
            samples: samples.map(|n| n as usize),
            seed: seed as u64,
            measures,
            settings,
        })
    }

    fn bad_count(&mut self, span: mechnet_syntax::Span, message: &str) {
        self.diags
            .push(Diagnostic::new(Code::BadValue, message.to_owned(), span, "here").with_help(
                "e.g. `vary = k 20 kN/m .. 28 kN/m by 0.5 kN/m, b 0 kg .. 40 kg in 41` or `samples = 2000`",
            ));
    }
}
