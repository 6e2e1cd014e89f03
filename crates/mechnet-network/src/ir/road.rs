//! Roads: each wheel's displacement in time, given as a step, a bump, a table or an ISO 8608
//! random profile.

use mechnet_syntax::Span;
use rand_core::{Rng, SeedableRng};
use rand_pcg::Pcg64Mcg;

/// The shape of a bump.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum BumpShape {
    /// (1 − cos)/2 over its length: smooth at both ends.
    Cosine,
    /// sin over its length: a kink at each end.
    HalfSine,
    /// Ramps over the first and last quarter, flat in between.
    Trapezoid,
}

/// One wheel's road displacement as a function of time, SI.
#[derive(Clone, PartialEq, Debug)]
pub enum RoadProfile {
    /// Zero.
    Flat,
    /// Rises to `height` at time `at` and stays (the paper's hump).
    Step {
        /// m.
        height: f64,
        /// s.
        at: f64,
    },
    /// A bump of `height` and `length` passed at `speed`, starting at `at`.
    Bump {
        /// m.
        height: f64,
        /// m.
        length: f64,
        /// m/s.
        speed: f64,
        /// s.
        at: f64,
        /// Its shape.
        shape: BumpShape,
    },
    /// A logged profile: (time s, displacement m) samples in increasing time, linear between
    /// them, held at the first value before the first sample and at the last after the last.
    Table {
        /// The samples.
        samples: Vec<(f64, f64)>,
    },
    /// A random road (ISO 8608) at constant speed: Σ aᵢ cos(2π nᵢ V t + φᵢ) − Σ aᵢ cos φᵢ, so
    /// that a simulation from rest starts on the road's level rather than with a step.
    Random {
        /// (spatial frequency nᵢ in cycles/m, amplitude aᵢ in m, phase φᵢ).
        harmonics: Vec<(f64, f64, f64)>,
        /// m/s.
        speed: f64,
        /// Σ aᵢ cos φᵢ, the sum's value at t = 0, taken off.
        start: f64,
    },
}

impl RoadProfile {
    /// What kind of profile: `flat`, `step`, `bump`, `table` or `random`.
    pub fn keyword(&self) -> &'static str {
        match self {
            RoadProfile::Flat => "flat",
            RoadProfile::Step { .. } => "step",
            RoadProfile::Bump { .. } => "bump",
            RoadProfile::Table { .. } => "table",
            RoadProfile::Random { .. } => "random",
        }
    }

    /// The displacement at time `t`; at a step's time, the value just after it.
    pub fn height_at(&self, t: f64) -> f64 {
        match *self {
            RoadProfile::Random { ref harmonics, speed, start } => {
                let x = speed * t;
                let sum: f64 =
                    harmonics.iter().map(|&(n, a, phase)| a * (2.0 * std::f64::consts::PI * n * x + phase).cos()).sum();
                sum - start
            }
            RoadProfile::Flat => 0.0,
            RoadProfile::Table { ref samples } => {
                let after = samples.partition_point(|&(ts, _)| ts <= t);
                match (after.checked_sub(1).map(|i| samples[i]), samples.get(after)) {
                    (None, Some(&(_, z))) | (Some((_, z)), None) => z,
                    (Some((t0, z0)), Some(&(t1, z1))) => z0 + (z1 - z0) * (t - t0) / (t1 - t0),
                    (None, None) => 0.0,
                }
            }
            RoadProfile::Step { height, at } => {
                if t >= at {
                    height
                } else {
                    0.0
                }
            }
            RoadProfile::Bump { height, length, speed, at, shape } => {
                let duration = length / speed;
                let x = (t - at) / duration;
                if !(0.0..=1.0).contains(&x) {
                    return 0.0;
                }
                let pi = std::f64::consts::PI;
                height
                    * match shape {
                        BumpShape::Cosine => 0.5 * (1.0 - (2.0 * pi * x).cos()),
                        BumpShape::HalfSine => (pi * x).sin(),
                        BumpShape::Trapezoid => (4.0 * x).min(1.0).min(4.0 * (1.0 - x)),
                    }
            }
        }
    }

    /// The displacement just before time `t` (differs from [`RoadProfile::height_at`] only at a step).
    pub fn height_before(&self, t: f64) -> f64 {
        match *self {
            RoadProfile::Step { height, at } => {
                if t > at {
                    height
                } else {
                    0.0
                }
            }
            _ => self.height_at(t),
        }
    }

    /// Times where the profile jumps (a step) or changes slope (a table's samples), in
    /// order: between them it is linear or smooth, so splitting the simulation there is exact.
    pub fn breaks(&self) -> Vec<f64> {
        match self {
            RoadProfile::Step { at, .. } => vec![*at],
            RoadProfile::Table { samples } => samples.iter().map(|&(t, _)| t).collect(),
            _ => Vec::new(),
        }
    }

    /// The speed the road is driven at, for profiles laid out along the road (a bump, a
    /// random road); `None` for profiles given in time (a step, a table).
    pub fn speed(&self) -> Option<f64> {
        match *self {
            RoadProfile::Bump { speed, .. } | RoadProfile::Random { speed, .. } => Some(speed),
            RoadProfile::Flat | RoadProfile::Step { .. } | RoadProfile::Table { .. } => None,
        }
    }

    /// `(from, height)`: the time from which the profile keeps one height, and that height;
    /// `None` for a profile that never stops changing (a random road).
    pub fn settles(&self) -> Option<(f64, f64)> {
        match *self {
            RoadProfile::Flat => Some((0.0, 0.0)),
            RoadProfile::Step { height, at } => Some((at, height)),
            RoadProfile::Bump { length, speed, at, .. } => Some((at + length / speed, 0.0)),
            RoadProfile::Table { ref samples } => samples.last().map(|&(t, z)| (t, z)).or(Some((0.0, 0.0))),
            RoadProfile::Random { .. } => None,
        }
    }
}

/// The ISO 8608 classes A–H: the degree of roughness Gd(n₀) at n₀ = 0.1 cycles/m, in m³
/// (geometric mean of each class; ISO 8608:2016, Table 1).
pub const ISO_8608_GD: [(char, f64); 8] = [
    ('A', 16e-6),
    ('B', 64e-6),
    ('C', 256e-6),
    ('D', 1024e-6),
    ('E', 4096e-6),
    ('F', 16384e-6),
    ('G', 65536e-6),
    ('H', 262144e-6),
];

impl RoadProfile {
    /// An ISO 8608 road of class `gd` (Gd(n₀) in m³) driven at `speed` for `duration`, by
    /// harmonic superposition: Gd(n) = Gd(n₀)·(n/n₀)⁻² at the multiples of Δn = 1/(V·duration)
    /// in 0.011 … 2.83 cycles/m (so the road repeats after `duration`), aᵢ = √(2·Gd(nᵢ)·Δn),
    /// phases uniform from a PCG generator (`Pcg64Mcg`) seeded with `seed`, so that the
    /// profile's variance is Σ aᵢ²/2 ≈ ∫ Gd(n) dn.
    pub fn iso8608(gd: f64, speed: f64, duration: f64, seed: u64) -> RoadProfile {
        let dn = 1.0 / (speed * duration);
        let (n_min, n_max) = (0.011f64.max(dn), 2.83);
        let mut rng = Pcg64Mcg::seed_from_u64(seed);
        // The top 53 bits of a random word, uniform in [0, 1).
        let mut uniform = move || (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        // Whole multiples of Δn, so the profile repeats exactly over the duration.
        let (first, last) = ((n_min / dn).ceil() as usize, (n_max / dn).floor() as usize);
        let harmonics = (first..=last.max(first))
            .map(|k| {
                let n = k as f64 * dn;
                let g = gd * (n / 0.1).powi(-2);
                (n, (2.0 * g * dn).sqrt(), 2.0 * std::f64::consts::PI * uniform())
            })
            .collect::<Vec<_>>();
        let start = harmonics.iter().map(|&(_, a, phase)| a * f64::cos(phase)).sum();
        RoadProfile::Random { harmonics, speed, start }
    }
}

/// A road: the profile under each side (a single profile drives both).
#[derive(Clone, PartialEq, Debug)]
pub struct Road {
    /// Its name.
    pub name: String,
    /// The declaration.
    pub span: Span,
    /// Under the left (or only) wheel.
    pub left: RoadProfile,
    /// Under the right wheel.
    pub right: RoadProfile,
    /// How long after the front wheels a rear wheel meets a road given in time (no speed),
    /// s; `None`: at the same time. Roads with a speed delay the rear by the wheelbase over it.
    pub rear_delay: Option<f64>,
}

/// A kind of road declaration, described once: its keyword, the arguments it takes, and how
/// help writes it. Lowering checks, dispatches and suggests with [`ROAD_KINDS`].
#[derive(Debug)]
pub struct RoadKind {
    /// The keyword, e.g. `bump`.
    pub keyword: &'static str,
    /// Which kind.
    pub family: RoadFamily,
    /// The named arguments it takes.
    pub arguments: &'static [&'static str],
    /// How help writes it, e.g. `step(height, at)`.
    pub written: &'static str,
}

/// The kinds of road declaration.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum RoadFamily {
    /// A level road.
    Flat,
    /// A step of a height at a time.
    Step,
    /// A bump of a height and length crossed at a speed.
    Bump,
    /// An ISO 8608 random road.
    Iso8608,
    /// A logged profile read from a file.
    Table,
    /// Two earlier roads, one under each side.
    Sides,
}

/// Every kind of road declaration, in the order help lists them.
pub const ROAD_KINDS: [RoadKind; 6] = [
    RoadKind { keyword: "flat", family: RoadFamily::Flat, arguments: &[], written: "flat" },
    RoadKind {
        keyword: "step",
        family: RoadFamily::Step,
        arguments: &["height", "at", "wheelbase_delay"],
        written: "step(height, at)",
    },
    RoadKind {
        keyword: "bump",
        family: RoadFamily::Bump,
        arguments: &["height", "length", "speed", "at", "shape"],
        written: "bump(height, length, speed, at, shape)",
    },
    RoadKind {
        keyword: "iso8608",
        family: RoadFamily::Iso8608,
        arguments: &["class", "speed", "duration", "seed"],
        written: "iso8608(class, speed, duration, seed)",
    },
    RoadKind { keyword: "table", family: RoadFamily::Table, arguments: &[], written: "table(\"FILE.csv\")" },
    RoadKind {
        keyword: "sides",
        family: RoadFamily::Sides,
        arguments: &["left", "right", "wheelbase_delay"],
        written: "sides(left, right)",
    },
];

impl RoadKind {
    /// The kind named `keyword`.
    pub fn find(keyword: &str) -> Option<&'static RoadKind> {
        ROAD_KINDS.iter().find(|k| k.keyword == keyword)
    }

    /// Every kind as help writes it: `` `flat`, `step(height, at)`, …``.
    pub fn listing() -> String {
        ROAD_KINDS.iter().map(|k| format!("`{}`", k.written)).collect::<Vec<_>>().join(", ")
    }
}

#[cfg(test)]
mod kind_tests {
    use super::*;

    #[test]
    fn each_road_kind_is_described_once_and_help_lists_them_all() {
        for k in &ROAD_KINDS {
            assert_eq!(ROAD_KINDS.iter().filter(|o| o.family == k.family).count(), 1, "{}", k.keyword);
            assert_eq!(RoadKind::find(k.keyword).map(|f| f.family), Some(k.family));
            assert!(k.written.starts_with(k.keyword), "{}", k.written);
        }
        assert_eq!(
            RoadKind::listing(),
            "`flat`, `step(height, at)`, `bump(height, length, speed, at, shape)`, \
             `iso8608(class, speed, duration, seed)`, `table(\"FILE.csv\")`, `sides(left, right)`"
        );
    }
}
