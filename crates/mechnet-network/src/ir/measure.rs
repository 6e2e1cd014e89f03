//! Measures of a vehicle model (time statistics, white-road indices, band peaks) and their
//! settings.

use mechnet_syntax::Span;

use super::Road;
use crate::handle::{InputId, OutputId, RoadId};
use crate::units::Dimension;

/// Something measured on a vehicle model, its outputs, inputs and road resolved.
#[derive(Clone, PartialEq, Debug)]
pub struct Measure {
    /// What.
    pub kind: MeasureKind,
    /// Where it is written.
    pub span: Span,
    /// How reports name it, e.g. `peak(zs_acc, hump)`.
    pub text: String,
}

/// The kinds of [`Measure`].
#[derive(Clone, PartialEq, Debug)]
pub enum MeasureKind {
    /// A statistic of an output's time response over a road.
    Time {
        /// Which statistic.
        statistic: Statistic,
        /// The output.
        output: OutputId,
        /// The road.
        road: RoadId,
    },
    /// Ride comfort: RMS body acceleration under a white road velocity.
    J1,
    /// Tyre grip: RMS dynamic tyre load under a white road velocity.
    J3,
    /// RMS of any output under a white road velocity.
    WhiteRms {
        /// The output.
        output: OutputId,
    },
    /// The largest gain |T(j2πf)| of a transfer path over a band of frequencies.
    BandPeak {
        /// The input.
        input: InputId,
        /// The output.
        output: OutputId,
        /// Lower end, Hz.
        from_hz: f64,
        /// Upper end, Hz.
        to_hz: f64,
    },
}

/// A statistic of a time history (as `mechnet simulate` reports it).
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Statistic {
    /// Largest |y|.
    Peak,
    /// Largest y.
    Max,
    /// Smallest y.
    Min,
    /// Root mean square over the samples.
    Rms,
}

impl Measure {
    /// The measure `kind` written at `span`, named with the names of `roads`.
    pub fn new(kind: MeasureKind, span: Span, roads: &[Road]) -> Measure {
        let text = match &kind {
            MeasureKind::Time { statistic, output, road } => {
                format!("{}({}, {})", statistic.keyword(), output.name(), roads[road.index()].name)
            }
            MeasureKind::J1 | MeasureKind::J3 => kind.description().keyword.to_owned(),
            MeasureKind::WhiteRms { output } => format!("{}({})", kind.description().keyword, output.name()),
            MeasureKind::BandPeak { input, output, from_hz, to_hz } => {
                let keyword = kind.description().keyword;
                format!("{keyword}({}:{}, {from_hz} Hz .. {to_hz} Hz)", input.name(), output.name())
            }
        };
        Measure { kind, span, text }
    }
}

impl std::fmt::Display for Measure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.text)
    }
}

/// The settings of time and white-road measures: a study's fields, or a check measure's named
/// arguments, with the same defaults.
#[derive(Clone, Copy, PartialEq, Debug)]
pub struct MeasureSettings {
    /// Simulation horizon for time-domain measures, s.
    pub until: f64,
    /// Simulation step, s.
    pub dt: f64,
    /// Road roughness κ for `J1`, `J3` and `white_rms`, m³/cycle (two-sided, Smith & Wang).
    pub roughness: f64,
    /// Speed for the white-road measures, m/s.
    pub speed: f64,
}

impl MeasureSettings {
    /// 5 s at 1 ms; κ = 5e-7 m³ at 25 m/s.
    pub const DEFAULT: MeasureSettings = MeasureSettings { until: 5.0, dt: 1e-3, roughness: 5e-7, speed: 25.0 };

    /// Each setting: its name, dimension, and an example value as written.
    pub const FIELDS: [(&'static str, Dimension, &'static str); 4] = [
        ("until", Dimension::TIME, "5 s"),
        ("dt", Dimension::TIME, "1 ms"),
        ("roughness", Dimension::new(0, 3, 0), "5e-7 m^3"),
        ("speed", Dimension::VELOCITY, "25 m/s"),
    ];

    /// The setting named `key`, to be set.
    pub fn slot(&mut self, key: &str) -> Option<&mut f64> {
        match key {
            "until" => Some(&mut self.until),
            "dt" => Some(&mut self.dt),
            "roughness" => Some(&mut self.roughness),
            "speed" => Some(&mut self.speed),
            _ => None,
        }
    }
}

impl MeasureKind {
    /// The SI unit its values are printed in: its output's own (`m/s^2`), a gain's as output
    /// over input (`(m/s^2)/m`).
    pub fn unit(&self) -> String {
        match self {
            MeasureKind::Time { output, .. } | MeasureKind::WhiteRms { output } => output.description().unit.to_owned(),
            MeasureKind::BandPeak { input, output, .. } => {
                crate::models::gain_unit(output.description().unit, input.description().unit())
            }
            MeasureKind::J1 | MeasureKind::J3 => self.dimension().si_unit(),
        }
    }

    /// The dimension of its value, where one is defined (a gain's is the output's over the
    /// input's).
    pub fn dimension(&self) -> Dimension {
        match self {
            MeasureKind::Time { output, .. } | MeasureKind::WhiteRms { output } => output.description().dimension,
            MeasureKind::J1 => Dimension::new(0, 1, -2),
            MeasureKind::J3 => Dimension::FORCE,
            MeasureKind::BandPeak { input, output, .. } => {
                let (i, o) = (input.description().feed.dimension(), output.description().dimension);
                Dimension::new(o.mass - i.mass, o.length - i.length, o.time - i.time)
            }
        }
    }
}
