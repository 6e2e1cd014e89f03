//! Lowering of element values: a spring's, damper's or inerter's value checked for dimension
//! and sign, an `admittance(N / D)`'s polynomial terms resolved.

use mechnet_syntax::ast::{self, ElementKind as AstKind, Value};
use mechnet_syntax::{Code, Diagnostic};
use num_traits::Signed;

use super::{Entry, Kind, Lowerer};
use crate::ir::{Element, ElementValue, PolyTerm};
use crate::units::format_si;

impl Lowerer<'_> {
    pub(super) fn element(&mut self, kind: AstKind, value: &Value) -> Option<Element> {
        let need = crate::units::element_dimension(kind);
        let (element_value, si, dim, declared) = match value {
            Value::Literal(q) => {
                let (v, d) = self.resolve(q)?;
                (ElementValue::Literal(v.clone()), v, d, None)
            }
            Value::Name(id) => match self.lookup(id) {
                Some((Entry::Param(i), _)) => {
                    let dim = self.dimension_of_use(i, need, id.span);
                    let p = &self.params[i];
                    (ElementValue::Param(i), p.value.clone(), dim, Some((p.span, p.name.clone())))
                }
                _ => {
                    self.misnamed(
                        id,
                        Kind::Parameter,
                        format!("declare it with `param {} = …`, or write a value such as `24 kN/m`", id.name),
                        |kind| match kind {
                            Kind::Network => format!(
                                "an element takes a parameter or a value; to use the network, write `{}` alone",
                                id.name
                            ),
                            _ => "an element takes a parameter or a value such as `24 kN/m`".into(),
                        },
                    );
                    return None;
                }
            },
        };
        if let Some(d) = dim
            && d != need
        {
            let what = match value {
                Value::Name(id) => format!("`{}` is {}", id.name, d.describe()),
                Value::Literal(_) => format!("this value is {}", d.describe()),
            };
            let mut diag = Diagnostic::new(
                Code::WrongDimension,
                format!("`{}` needs {}, but {what}", kind.keyword(), need.describe()),
                value.span(),
                format!("expected {}", need.describe()),
            );
            if let Some((span, name)) = &declared {
                diag = diag.with_label(*span, format!("`{name}` declared here"));
            }
            // The element that takes this dimension, if one does.
            let meant = AstKind::ALL.into_iter().find(|k| crate::units::element_dimension(*k) == d).map_or(
                String::new(),
                |k| {
                    let shown = match value {
                        Value::Name(id) => id.name.clone(),
                        Value::Literal(q) => q.number.clone() + q.unit.as_ref().map_or("", |_| " …"),
                    };
                    format!("; did you mean `{}({shown})`?", k.keyword())
                },
            );
            self.diags.push(diag.with_help(format!(
                "a spring takes a stiffness (N/m), a damper a damping (N*s/m), an inerter an inertance (kg){meant}"
            )));
            return None;
        }
        if si.is_negative() {
            // A negative parameter (often a `--set` value) is reported once, at its first use.
            if let Some((span, _)) = &declared
                && !self.negative.insert(*span)
            {
                return None;
            }
            let mut diag = Diagnostic::new(
                Code::BadValue,
                format!("a {}'s {} must not be negative", kind.keyword(), quantity_name(kind)),
                value.span(),
                format!("{} here", format_si(&si, Some(need))),
            )
            .with_help("passive elements have positive values (zero leaves the element open); to test a non-passive admittance, write it out");
            if let (Some((span, _)), ElementValue::Param(i)) = (declared, &element_value) {
                let from_set = self.set_from.get(i).map_or(String::new(), |w| format!("; its value is `{w}`'s"));
                diag = diag.with_label(span, format!("declared here{from_set}"));
            }
            self.diags.push(diag);
            return None;
        }
        self.plausibility(&si, need, value.span(), declared.map(|(span, _)| span));
        Some(Element { kind: kind.into(), value: element_value, span: value.span() })
    }

    pub(super) fn admittance(&mut self, r: &ast::Rational) -> Option<ElementValue> {
        let num = self.poly_terms(&r.num)?;
        let den = match &r.den {
            Some(d) => self.poly_terms(d)?,
            None => vec![PolyTerm {
                coefficient: mechnet_algebra::parse_decimal("1").expect("one"),
                params: vec![],
                s_power: 0,
            }],
        };
        let value = ElementValue::Rational(num, den);
        if crate::reduce::rational_element(&value, &self.params).is_none() {
            let span = r.den.as_ref().and_then(|d| Some(d.first()?.span.to(d.last()?.span))).unwrap_or_default();
            self.diags.push(
                Diagnostic::new(
                    Code::BadValue,
                    "the denominator of this admittance is zero",
                    span,
                    "zero for these values",
                )
                .with_help("give the admittance a nonzero denominator"),
            );
            return None;
        }
        Some(value)
    }

    fn poly_terms(&mut self, terms: &[ast::Term]) -> Option<Vec<PolyTerm>> {
        let mut out = Vec::new();
        for t in terms {
            let mut coefficient = mechnet_algebra::parse_decimal(if t.negative { "-1" } else { "1" }).expect("one");
            let mut params = Vec::new();
            let mut s_power = 0u32;
            for f in &t.factors {
                match f {
                    ast::Factor::Number(text, span) => match mechnet_algebra::parse_decimal(text) {
                        Ok(v) => coefficient *= v,
                        Err(e) => {
                            self.diags.push(
                                Diagnostic::new(Code::BadValue, e.to_string(), *span, "here")
                                    .with_help("write numbers like `24`, `0.5` or `1.2e4`"),
                            );
                            return None;
                        }
                    },
                    ast::Factor::S(p, _) => s_power += p,
                    ast::Factor::Param(id) => match self.lookup(id) {
                        Some((Entry::Param(i), _)) => params.push(i),
                        _ => {
                            let help = "the coefficients of an admittance are numbers and parameters";
                            self.misnamed(id, Kind::Parameter, help.into(), |_| help.into());
                            return None;
                        }
                    },
                }
            }
            if s_power > 64 {
                self.diags.push(
                    Diagnostic::new(Code::Limit, "powers of s in an admittance go up to 64", t.span, "too high")
                        .with_help("write a lower-order admittance"),
                );
                return None;
            }
            out.push(PolyTerm { coefficient, params, s_power });
        }
        Some(out)
    }
}

fn quantity_name(kind: AstKind) -> &'static str {
    match kind {
        AstKind::Spring => "stiffness",
        AstKind::Damper => "damping",
        AstKind::Inerter => "inertance",
    }
}
