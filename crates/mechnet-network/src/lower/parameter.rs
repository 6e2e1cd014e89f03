//! Lowering of parameters: values and bounds resolved, `--set` overrides applied, the
//! dimension of a parameter declared without a unit settled by its uses, implausible values
//! warned about.

use std::collections::HashMap;

use mechnet_algebra::BigRational;
use mechnet_syntax::ast;
use mechnet_syntax::{Code, Diagnostic, Span, parse_quantity};

use super::{Entry, Lowerer, Override};
use crate::ir::Parameter;
use crate::suggest::suggest;
use crate::units::{Dimension, format_si, resolve_quantity};

impl Lowerer<'_> {
    pub(super) fn parameter(&mut self, p: &ast::Param) -> Option<Parameter> {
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

    pub(super) fn resolve(&mut self, q: &ast::Quantity) -> Option<(BigRational, Option<Dimension>)> {
        resolve_quantity(q).map_err(|d| self.diags.push(d)).ok()
    }

    pub(super) fn apply_overrides(&mut self, overrides: &[Override]) {
        for o in overrides {
            let what = o.written();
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
                            .with_help("only a file's parameters (`param`) can be set"),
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
                    self.diags.push(
                        fail(d.message)
                            .with_help(format!("write a number with an optional unit, e.g. {}", o.example())),
                    );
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
            self.set_from.insert(index, what.clone());
        }
    }

    /// The dimension of parameter `i` at a use that needs `need`: its declared one, or, for
    /// a parameter declared without a unit, `need` (the use is recorded, and
    /// [`Lowerer::settle_dimensions`] checks that every use agrees with the first).
    pub(super) fn dimension_of_use(&mut self, i: usize, need: Dimension, at: Span) -> Option<Dimension> {
        if let Some(d) = self.params[i].dimension {
            return Some(d);
        }
        self.uses.push((i, need, at));
        Some(need)
    }

    /// Fixes the dimension of each parameter declared without a unit by its first use in
    /// the file; a later use or a `--set` value of another dimension is an error.
    pub(super) fn settle_dimensions(&mut self) {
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

    /// Warns about a value that is legal but implausible for a vehicle — most often a number
    /// written without its unit (`spring(24)` is 24 N/m) — once per declared parameter.
    pub(super) fn plausibility(&mut self, si: &BigRational, need: Dimension, at: Span, declared: Option<Span>) {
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

/// Values plausible for a vehicle, by dimension, in SI: outside, a value is legal but is
/// warned about (`implausible`).
const PLAUSIBLE: &[(Dimension, f64, f64, &str)] =
    &[(Dimension::STIFFNESS, 1e3, 1e9, "stiffness"), (Dimension::MASS, 1e-3, 1e5, "mass or inertance")];

fn display_si(v: f64, unit: &str) -> String {
    format!("{} {unit}", mechnet_algebra::display::f64_number(v))
}
