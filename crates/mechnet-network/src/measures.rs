//! Every measure of a vehicle described once, as data, as [`crate::models`] describes the
//! models: its keyword, the arguments it takes, an example, what it means and which settings
//! it reads. Lowering parses studies, searches, sweeps and checks with this table (and builds
//! its suggestions and help from it); [`MeasureKind`] says its dimension, unit and name; the
//! facade evaluates each kind in one place (`mechnet::measure`).
//!
//! Adding a measure is one [`MeasureDescription`] here, its [`Family`] and [`MeasureKind`]
//! variant, its arguments in lowering (`lower/study.rs`, `measure`) and its evaluation in the
//! facade (see docs/ARCHITECTURE.md, "Adding a measure").

use crate::ir::{MeasureKind, Statistic};

/// A measure's description.
#[derive(Debug)]
pub struct MeasureDescription {
    /// The keyword that names it, e.g. `white_rms`.
    pub keyword: &'static str,
    /// Which measure, and so which arguments it takes.
    pub family: Family,
    /// Its arguments as a study writes them, e.g. `(OUTPUT, ROAD)`; empty for none.
    pub arguments: &'static str,
    /// An example, as a study writes it.
    pub example: &'static str,
    /// What it measures, in a few words.
    pub summary: &'static str,
    /// The settings it reads (of [`crate::MeasureSettings::FIELDS`]).
    pub settings: &'static [&'static str],
}

/// The families of measures: each takes one form of arguments.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Family {
    /// A statistic of an output's time response over a road: `(OUTPUT, ROAD)`.
    Time(Statistic),
    /// Ride comfort: RMS body acceleration under a white road velocity; no arguments.
    J1,
    /// Tyre grip: RMS dynamic tyre load under a white road velocity; no arguments.
    J3,
    /// RMS of an output under a white road velocity: `(OUTPUT)`.
    WhiteRms,
    /// The largest gain over a band: `(INPUT:OUTPUT, LO Hz .. HI Hz)`.
    BandPeak,
}

const TIME: &[&str] = &["until", "dt"];
const WHITE_ROAD: &[&str] = &["roughness", "speed"];

const fn time(
    keyword: &'static str,
    statistic: Statistic,
    example: &'static str,
    summary: &'static str,
) -> MeasureDescription {
    MeasureDescription {
        keyword,
        family: Family::Time(statistic),
        arguments: "(OUTPUT, ROAD)",
        example,
        summary,
        settings: TIME,
    }
}

/// Every measure, in the order help lists them.
pub const MEASURES: [MeasureDescription; 8] = [
    time("peak", Statistic::Peak, "peak(zs, hump)", "the largest |y| of an output over a road"),
    time("max", Statistic::Max, "max(zs, hump)", "the largest value of an output over a road"),
    time("min", Statistic::Min, "min(zs, hump)", "the smallest value of an output over a road"),
    time("rms", Statistic::Rms, "rms(zs, hump)", "the RMS of an output over a road"),
    MeasureDescription {
        keyword: "J1",
        family: Family::J1,
        arguments: "",
        example: "J1",
        summary: "ride comfort: the RMS body acceleration under a white road velocity",
        settings: WHITE_ROAD,
    },
    MeasureDescription {
        keyword: "J3",
        family: Family::J3,
        arguments: "",
        example: "J3",
        summary: "tyre grip: the RMS dynamic tyre load under a white road velocity",
        settings: WHITE_ROAD,
    },
    MeasureDescription {
        keyword: "white_rms",
        family: Family::WhiteRms,
        arguments: "(OUTPUT)",
        example: "white_rms(travel)",
        summary: "the RMS of any output under a white road velocity",
        settings: WHITE_ROAD,
    },
    MeasureDescription {
        keyword: "band_peak",
        family: Family::BandPeak,
        arguments: "(INPUT:OUTPUT, LO Hz .. HI Hz)",
        example: "band_peak(zr:zs_acc, 1 Hz .. 20 Hz)",
        summary: "the largest gain |T(j2πf)| of a transfer path over a band",
        settings: &[],
    },
];

impl MeasureDescription {
    /// The measure named `keyword`.
    pub fn find(keyword: &str) -> Option<&'static MeasureDescription> {
        MEASURES.iter().find(|m| m.keyword == keyword)
    }

    /// The keywords of every measure.
    pub fn keywords() -> impl Iterator<Item = &'static str> {
        MEASURES.iter().map(|m| m.keyword)
    }

    /// Every measure with its arguments, for help: `peak(OUTPUT, ROAD), …, J1, …`.
    pub fn listing() -> String {
        MEASURES.iter().map(|m| format!("{}{}", m.keyword, m.arguments)).collect::<Vec<_>>().join(", ")
    }
}

impl Family {
    /// Its description.
    pub fn description(self) -> &'static MeasureDescription {
        MEASURES.iter().find(|m| m.family == self).expect("every family is described")
    }
}

impl MeasureKind {
    /// Its family.
    pub fn family(&self) -> Family {
        match self {
            MeasureKind::Time { statistic, .. } => Family::Time(*statistic),
            MeasureKind::J1 => Family::J1,
            MeasureKind::J3 => Family::J3,
            MeasureKind::WhiteRms { .. } => Family::WhiteRms,
            MeasureKind::BandPeak { .. } => Family::BandPeak,
        }
    }

    /// Its description.
    pub fn description(&self) -> &'static MeasureDescription {
        self.family().description()
    }
}

impl Statistic {
    /// The word used in the language.
    pub fn keyword(self) -> &'static str {
        Family::Time(self).description().keyword
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ir::MeasureSettings;

    #[test]
    fn each_family_is_described_once_with_known_settings() {
        for m in &MEASURES {
            assert_eq!(MEASURES.iter().filter(|n| n.family == m.family).count(), 1, "{}", m.keyword);
            assert_eq!(MeasureDescription::find(m.keyword).map(|d| d.family), Some(m.family));
            assert!(m.example.starts_with(m.keyword), "{}", m.example);
            for s in m.settings {
                assert!(MeasureSettings::FIELDS.iter().any(|f| f.0 == *s), "{s}");
            }
        }
        for s in [Statistic::Peak, Statistic::Max, Statistic::Min, Statistic::Rms] {
            assert_eq!(MeasureDescription::find(s.keyword()).map(|d| d.family), Some(Family::Time(s)));
        }
    }
}
