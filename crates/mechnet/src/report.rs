//! Serialisable reports: the JSON the command line prints, available to library users.

use serde::{Deserialize, Serialize};

use crate::{CompiledNetwork, Module};

/// `{"networks": [...]}`, the output of `mechnet compile --json`.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct CompileReport {
    /// [`crate::JSON_SCHEMA`]: the version of this document's form.
    pub schema: &'static str,
    /// One entry a network.
    pub networks: Vec<NetworkReport>,
}

/// One network's structure and admittance.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct NetworkReport {
    /// Its name.
    pub name: String,
    /// `series-parallel` or `graph`: how it reduced.
    pub kind: &'static str,
    /// `expression` or `netlist`: how it was written.
    pub form: &'static str,
    /// Number of springs, dampers and inerters.
    pub elements: usize,
    /// Q(s).
    pub admittance: AdmittanceReport,
}

/// Q(s) = N(s)/D(s).
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct AdmittanceReport {
    /// The coefficients, as numbers and exactly.
    #[serde(flatten)]
    pub coefficients: Coefficients,
    /// N in the parameters, e.g. `b*c*s^3 + b*k1*s^2 + c*k2*s + k1*k2`; null when not computed.
    pub num_symbolic: Option<String>,
    /// D in the parameters.
    pub den_symbolic: Option<String>,
    /// Why the symbolic form was given up, when it was.
    pub symbolic_limit: Option<String>,
}

/// An exact admittance's coefficients, ascending powers of s.
#[derive(Clone, Debug, Serialize, Deserialize, schemars::JsonSchema, PartialEq)]
pub struct Coefficients {
    /// N's coefficients, ascending powers of s, scaled so that D's highest coefficient is 1;
    /// each is the exact lowest-terms coefficient rounded to the nearest f64.
    pub num: Vec<f64>,
    /// D's coefficients, likewise; the last is 1.
    pub den: Vec<f64>,
    /// N's coefficients in lowest terms as exact integers (decimal strings), ascending.
    pub num_exact: Vec<String>,
    /// D's coefficients, likewise.
    pub den_exact: Vec<String>,
}

impl Coefficients {
    /// Q's coefficients.
    pub fn new(q: &mechnet_algebra::RationalFn) -> Coefficients {
        let (num, den) = q.coefficients_f64();
        let exact = |p: &mechnet_algebra::ZPoly| p.coeffs().iter().map(ToString::to_string).collect();
        Coefficients { num, den, num_exact: exact(q.num()), den_exact: exact(q.den()) }
    }
}

impl NetworkReport {
    /// The report for one compiled network.
    pub fn new(n: &CompiledNetwork) -> NetworkReport {
        let a = &n.reduction.admittance;
        let (num_symbolic, den_symbolic, symbolic_limit) = match &a.symbolic {
            Some(Ok(s)) => (Some(s.num_display()), Some(s.den_display()), None),
            Some(Err(limit)) => (None, None, Some(format!("symbolic form given up: {limit}"))),
            None => (None, None, None),
        };
        NetworkReport {
            name: n.network.name.clone(),
            kind: n.reduction.structure.as_str(),
            form: n.network.form.keyword(),
            elements: n.network.element_count(),
            admittance: AdmittanceReport {
                coefficients: Coefficients::new(&a.exact),
                num_symbolic,
                den_symbolic,
                symbolic_limit,
            },
        }
    }
}

impl CompileReport {
    /// The report for the chosen networks of a module (all when `only` is empty).
    pub fn new(module: &Module, only: &[String]) -> CompileReport {
        let networks = module
            .networks
            .iter()
            .filter(|n| only.is_empty() || only.contains(&n.network.name))
            .map(NetworkReport::new)
            .collect();
        CompileReport { schema: crate::JSON_SCHEMA, networks }
    }
}

/// How [`admittance_text`] wrote Q(s).
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Written {
    /// Monic, every coefficient an exact terminating decimal.
    Monic,
    /// Exact integer coefficients, not monic: the monic form's decimals do not terminate.
    Integers,
    /// Monic, coefficients rounded to f64: the exact ones are too long to read.
    Rounded,
    /// Exact integer coefficients: the monic form exceeds the range of f64.
    BeyondF64,
}

/// Digits up to which exact coefficients are written as they are; longer ones are rounded.
const EXACT_DIGITS: usize = 24;

/// `N(s) / D(s)` exactly when that reads well: D monic with terminating decimals, else the
/// integer coefficients (not monic); when those are too long, f64 coefficients with D monic
/// (or the exact integers, when f64 cannot hold the monic form at all). Says which.
pub fn admittance_text(q: &mechnet_algebra::RationalFn) -> (String, Written) {
    use mechnet_algebra::{BigRational, ZPoly, display};
    let (n, d) = (q.num(), q.den());
    let lead = d.leading();
    let monic = |p: &ZPoly| -> Option<Vec<String>> {
        p.coeffs()
            .iter()
            .map(|c| {
                let q = BigRational::new(c.clone(), lead.clone());
                let text = crate::display_rational(&q);
                // Exact only when the decimal terminates (display_rational falls back to f64).
                let digits = text.chars().filter(char::is_ascii_digit).count();
                let exact = !text.contains('e')
                    && digits <= EXACT_DIGITS
                    && mechnet_algebra::parse_decimal(&text).is_ok_and(|back| back == q);
                exact.then_some(text)
            })
            .collect()
    };
    let poly = |coeffs: &[String]| {
        display::signed_sum(coeffs.iter().enumerate().rev().filter(|(_, c)| c.as_str() != "0").map(|(p, c)| {
            let negative = c.starts_with('-');
            (negative, display::term(c.trim_start_matches('-'), p))
        }))
    };
    if let (Some(num), Some(den)) = (monic(n), monic(d)) {
        return (display::ratio(poly(&num), poly(&den)), Written::Monic);
    }
    let short = |p: &ZPoly| p.coeffs().iter().all(|c| c.to_string().trim_start_matches('-').len() <= EXACT_DIGITS);
    if short(n) && short(d) {
        return (display::ratio(n.display(), d.display()), Written::Integers);
    }
    let (num, den) = q.coefficients_f64();
    if num.iter().chain(&den).all(|c| c.is_finite() && (*c == 0.0 || c.abs() >= f64::MIN_POSITIVE)) {
        (display::ratio(display::f64_poly(&num), display::f64_poly(&den)), Written::Rounded)
    } else {
        (display::ratio(n.display(), d.display()), Written::BeyondF64)
    }
}
