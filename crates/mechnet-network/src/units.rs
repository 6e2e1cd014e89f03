//! Units and physical dimensions. Everything is converted to SI exactly at the boundary.

use std::fmt;

use mechnet_algebra::{BigRational, parse_decimal};
use mechnet_syntax::ast::{Quantity, Unit};
use mechnet_syntax::{Code, Diagnostic};
use num_traits::One;

/// A physical dimension as powers of mass, length and time.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug, Default)]
pub struct Dimension {
    /// Power of kilograms.
    pub mass: i8,
    /// Power of metres.
    pub length: i8,
    /// Power of seconds.
    pub time: i8,
}

impl Dimension {
    /// kg^mass · m^length · s^time.
    pub const fn new(mass: i8, length: i8, time: i8) -> Dimension {
        Dimension { mass, length, time }
    }
    /// A pure number.
    pub const NONE: Dimension = Dimension::new(0, 0, 0);
    /// Force, N.
    pub const FORCE: Dimension = Dimension::new(1, 1, -2);
    /// Spring stiffness, N/m.
    pub const STIFFNESS: Dimension = Dimension::new(1, 0, -2);
    /// Damping, N·s/m.
    pub const DAMPING: Dimension = Dimension::new(1, 0, -1);
    /// Inertance or mass, kg.
    pub const MASS: Dimension = Dimension::new(1, 0, 0);
    /// Length, m.
    pub const LENGTH: Dimension = Dimension::new(0, 1, 0);
    /// Time, s.
    pub const TIME: Dimension = Dimension::new(0, 0, 1);
    /// Velocity, m/s.
    pub const VELOCITY: Dimension = Dimension::new(0, 1, -1);
    /// Moment of inertia, kg·m².
    pub const MOMENT_OF_INERTIA: Dimension = Dimension::new(1, 2, 0);

    fn pow(self, p: i32) -> Option<Dimension> {
        let f = |x: i8| i8::try_from(x as i32 * p).ok();
        Some(Dimension::new(f(self.mass)?, f(self.length)?, f(self.time)?))
    }

    fn mul(self, o: Dimension) -> Option<Dimension> {
        Some(Dimension::new(
            self.mass.checked_add(o.mass)?,
            self.length.checked_add(o.length)?,
            self.time.checked_add(o.time)?,
        ))
    }

    /// What the dimension is called, with its SI unit, e.g. `a stiffness (N/m)`.
    pub fn describe(self) -> String {
        let named = [
            (Dimension::NONE, "a pure number"),
            (Dimension::FORCE, "a force (N)"),
            (Dimension::STIFFNESS, "a stiffness (N/m)"),
            (Dimension::DAMPING, "a damping (N*s/m)"),
            (Dimension::MASS, "a mass or inertance (kg)"),
            (Dimension::LENGTH, "a length (m)"),
            (Dimension::TIME, "a time (s)"),
            (Dimension::VELOCITY, "a speed (m/s)"),
            (Dimension::MOMENT_OF_INERTIA, "a moment of inertia (kg*m^2)"),
        ];
        match named.iter().find(|(d, _)| *d == self) {
            Some((_, name)) => (*name).to_owned(),
            None => format!("a quantity in {self}"),
        }
    }
}

impl fmt::Display for Dimension {
    /// In SI base units, e.g. `kg*m/s^2`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut num = Vec::new();
        let mut den = Vec::new();
        for (sym, p) in [("kg", self.mass), ("m", self.length), ("s", self.time)] {
            let part = |q: i8| {
                if q == 1 { sym.to_owned() } else { format!("{sym}^{q}") }
            };
            match p {
                0 => {}
                p if p > 0 => num.push(part(p)),
                p => den.push(part(-p)),
            }
        }
        let num = if num.is_empty() { "1".to_owned() } else { num.join("*") };
        if den.is_empty() { write!(f, "{num}") } else { write!(f, "{num}/{}", den.join("/")) }
    }
}

/// A unit symbol: its scale to SI and dimension, and whether it takes an SI prefix.
struct UnitDef {
    symbol: &'static str,
    scale: (&'static str, Dimension),
    prefixable: bool,
}

const UNITS: &[UnitDef] = &[
    UnitDef { symbol: "m", scale: ("1", Dimension::LENGTH), prefixable: true },
    UnitDef { symbol: "g", scale: ("0.001", Dimension::MASS), prefixable: true },
    UnitDef { symbol: "s", scale: ("1", Dimension::TIME), prefixable: true },
    UnitDef { symbol: "N", scale: ("1", Dimension::FORCE), prefixable: true },
    // N*s written as one symbol, as in `Ns/m`.
    UnitDef { symbol: "Ns", scale: ("1", Dimension::new(1, 1, -1)), prefixable: true },
    // The international pound-force and inch, exactly.
    UnitDef { symbol: "lbf", scale: ("4.4482216152605", Dimension::FORCE), prefixable: false },
    UnitDef { symbol: "lb", scale: ("0.45359237", Dimension::MASS), prefixable: false },
    UnitDef { symbol: "in", scale: ("0.0254", Dimension::LENGTH), prefixable: false },
    UnitDef { symbol: "ft", scale: ("0.3048", Dimension::LENGTH), prefixable: false },
    UnitDef { symbol: "mi", scale: ("1609.344", Dimension::LENGTH), prefixable: false },
    // The kilogram-force (standard gravity), as in `kgf/mm` spring rates.
    UnitDef { symbol: "kgf", scale: ("9.80665", Dimension::FORCE), prefixable: false },
    // Hours and minutes, for speeds: `km/h`. A unit symbol is looked up before prefixes,
    // so `h` alone is the hour (hecto- applies to a symbol that follows it, as in `hm`).
    UnitDef { symbol: "h", scale: ("3600", Dimension::TIME), prefixable: false },
    UnitDef { symbol: "min", scale: ("60", Dimension::TIME), prefixable: false },
    // Miles per hour as one symbol: 1609.344 m / 3600 s, exactly.
    UnitDef { symbol: "mph", scale: ("0.44704", Dimension::VELOCITY), prefixable: false },
    UnitDef { symbol: "rad", scale: ("1", Dimension::NONE), prefixable: true },
    UnitDef { symbol: "Hz", scale: ("1", Dimension::new(0, 0, -1)), prefixable: true },
];

const PREFIXES: &[(&str, &str)] = &[
    ("T", "1e12"),
    ("G", "1e9"),
    ("M", "1e6"),
    ("k", "1e3"),
    ("h", "1e2"),
    ("d", "1e-1"),
    ("c", "1e-2"),
    ("m", "1e-3"),
    ("u", "1e-6"),
    ("µ", "1e-6"),
    ("n", "1e-9"),
    ("p", "1e-12"),
];

/// The units a user may write, for help messages.
pub const KNOWN_UNITS: &str = "N, N/m, N/mm, kN/m, N*s/m (or Ns/m), lbf/in, lbf*s/in, kgf/mm, kg, g, lb, m, mm, in, ft, mi, s, ms, min, h, m/s, km/h, mph, Hz, rad; SI prefixes T G M k h d c m u n p go before m, g, s, N, Ns, rad and Hz";

fn decimal(text: &str) -> BigRational {
    parse_decimal(text).expect("unit table entries are valid decimals")
}

/// The SI scale and dimension of one symbol such as `kN` or `lbf`.
fn lookup(symbol: &str) -> Option<(BigRational, Dimension)> {
    if let Some(u) = UNITS.iter().find(|u| u.symbol == symbol) {
        return Some((decimal(u.scale.0), u.scale.1));
    }
    PREFIXES.iter().find_map(|(prefix, factor)| {
        let base = symbol.strip_prefix(prefix)?;
        let u = UNITS.iter().find(|u| u.symbol == base && u.prefixable)?;
        Some((decimal(factor) * decimal(u.scale.0), u.scale.1))
    })
}

/// Resolves a unit expression to its SI scale and dimension.
pub fn resolve_unit(unit: &Unit) -> Result<(BigRational, Dimension), Diagnostic> {
    let mut scale = BigRational::one();
    let mut dim = Dimension::NONE;
    for f in &unit.factors {
        let Some((s, d)) = lookup(&f.symbol) else {
            return Err(Diagnostic::new(
                Code::UnknownUnit,
                format!("unknown unit `{}`", f.symbol),
                f.span,
                "not a unit mechnet knows",
            )
            .with_help(format!("known units: {KNOWN_UNITS}")));
        };
        let too_big = || Diagnostic::new(Code::BadValue, "the unit's powers are too large", unit.span, "here");
        dim = d.pow(f.power).and_then(|p| dim.mul(p)).ok_or_else(too_big)?;
        scale *= num_traits::pow::pow(if f.power < 0 { s.recip() } else { s }, f.power.unsigned_abs() as usize);
    }
    Ok((scale, dim))
}

/// A quantity's exact SI value and its dimension (`None` when written without a unit).
pub fn resolve_quantity(q: &Quantity) -> Result<(BigRational, Option<Dimension>), Diagnostic> {
    let number = parse_decimal(&q.number).map_err(|e| {
        Diagnostic::new(Code::BadValue, e.to_string(), q.number_span, "here")
            .with_help("write numbers like `24`, `0.5` or `1.2e4`, of a size from 1e-300 to 1e300")
    })?;
    match &q.unit {
        None => Ok((number, None)),
        Some(u) => {
            let (scale, dim) = resolve_unit(u)?;
            let value = number * scale;
            if !mechnet_algebra::in_range(&value) {
                return Err(Diagnostic::new(
                    Code::BadValue,
                    format!("`{}` is out of range in SI units: numbers lie within 1e-300 ..= 1e300 in size", q.number),
                    q.span,
                    "here",
                )
                .with_help("write the value in a unit that keeps it within 1e-300 ..= 1e300 in SI"));
            }
            Ok((value, Some(dim)))
        }
    }
}

impl Dimension {
    /// The SI unit engineers write for it: `N/m`, `N*s/m`, `N`, else the base units
    /// (`kg*m^2`); empty for a pure number.
    pub fn si_unit(self) -> String {
        match self {
            Dimension::NONE => String::new(),
            Dimension::STIFFNESS => "N/m".into(),
            Dimension::DAMPING => "N*s/m".into(),
            Dimension::FORCE => "N".into(),
            d => d.to_string(),
        }
    }
}

/// The dimension an element's value has: a stiffness, a damping or a mass (inertance).
pub fn element_dimension(kind: mechnet_syntax::ast::ElementKind) -> Dimension {
    use mechnet_syntax::ast::ElementKind;
    match kind {
        ElementKind::Spring => Dimension::STIFFNESS,
        ElementKind::Damper => Dimension::DAMPING,
        ElementKind::Inerter => Dimension::MASS,
    }
}

/// Formats an SI value in a dimension's SI unit, e.g. `24000 N/m`.
pub fn format_si(value: &BigRational, dim: Option<Dimension>) -> String {
    let v = crate::display_rational(value);
    match dim.map(Dimension::si_unit) {
        Some(unit) if !unit.is_empty() => format!("{v} {unit}"),
        _ => v,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use mechnet_syntax::parse_quantity;

    fn si(text: &str) -> (BigRational, Option<Dimension>) {
        resolve_quantity(&parse_quantity(text).unwrap()).unwrap()
    }

    #[test]
    fn racing_units_convert_exactly() {
        assert_eq!(si("24 kN/m"), (decimal("24000"), Some(Dimension::STIFFNESS)));
        assert_eq!(si("24 N/mm"), (decimal("24000"), Some(Dimension::STIFFNESS)));
        assert_eq!(si("1.2 kN*s/m"), (decimal("1200"), Some(Dimension::DAMPING)));
        assert_eq!(si("1200 Ns/m"), (decimal("1200"), Some(Dimension::DAMPING)));
        assert_eq!(si("20 kg").1, Some(Dimension::MASS));
        assert_eq!(si("20000 g").0, decimal("20"));
        // 1 lbf/in = 4.4482216152605 / 0.0254 N/m exactly.
        assert_eq!(si("1 lbf/in").0, decimal("4.4482216152605") / decimal("0.0254"));
        assert_eq!(si("1 lbf*s/in").1, Some(Dimension::DAMPING));
        assert_eq!(si("15.1 kg*m^2").1, Some(Dimension::MOMENT_OF_INERTIA));
        assert_eq!(si("5 ms").0, decimal("0.005"));
        assert_eq!(si("3").1, None);
    }

    #[test]
    fn speeds_and_gravitational_units() {
        // 90 km/h = 25 m/s; 60 mph = 26.8224 m/s; both exact.
        assert_eq!(si("90 km/h"), (decimal("25"), Some(Dimension::VELOCITY)));
        assert_eq!(si("60 mph"), (decimal("26.8224"), Some(Dimension::VELOCITY)));
        assert_eq!(si("1 mi/h"), si("1 mph"));
        assert_eq!(si("1.5 m/min").0, decimal("0.025"));
        // 2.5 kgf/mm = 2.5 · 9.80665 / 0.001 N/m.
        assert_eq!(si("2.5 kgf/mm"), (decimal("24516.625"), Some(Dimension::STIFFNESS)));
        // `h` alone is the hour; as a prefix it still makes hectometres.
        assert_eq!(si("2 h"), (decimal("7200"), Some(Dimension::TIME)));
        assert_eq!(si("1 hm"), (decimal("100"), Some(Dimension::LENGTH)));
    }

    #[test]
    fn bare_decimals_keep_their_fraction() {
        for (text, want) in [("1.5", "1.5"), ("0.5", "0.5"), (".25", "0.25"), ("23.6688", "23.6688"), ("2e-3", "0.002")]
        {
            assert_eq!(si(text), (decimal(want), None), "{text}");
        }
    }

    #[test]
    fn unknown_units_are_named() {
        let err = resolve_quantity(&parse_quantity("3 kNm/furlong").unwrap()).unwrap_err();
        assert_eq!(err.message, "unknown unit `kNm`");
    }

    #[test]
    fn dimension_display() {
        assert_eq!(Dimension::FORCE.to_string(), "kg*m/s^2");
        assert_eq!(Dimension::new(0, 2, 1).describe(), "a quantity in m^2*s");
    }
}
