//! `mechnet synthesize`: a network's admittance realised as springs, dampers and inerters,
//! each realisation proven by compiling its `.mnet` text again and comparing Q(s) exactly (or,
//! for one whose values are irrational, measuring how close the recompiled Q(s) is).

use mechnet_eval::Witness;
use mechnet_syntax::{Code, Diagnostic};
pub use mechnet_synth::Topology;
use mechnet_synth::{SynthError, Synthesis};
use serde::{Deserialize, Serialize};

use crate::Module;

/// `{"schema", "syntheses": [...]}`, the output of `mechnet synthesize --json`.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct SynthesisReport {
    /// [`crate::JSON_SCHEMA`].
    pub schema: &'static str,
    /// One entry per network asked for.
    pub syntheses: Vec<SynthesisEntry>,
}

/// One network's synthesis.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct SynthesisEntry {
    /// The network whose admittance was realised.
    pub network: String,
    /// Whether its admittance is positive-real (decided exactly); no network realises one that
    /// is not.
    pub positive_real: bool,
    /// Why not, when not.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub witness: Option<Witness>,
    /// The McMillan degree of Q(s).
    pub degree: usize,
    /// The network found, when Q(s) is positive-real.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub realisation: Option<Realisation>,
    /// The fewest elements any realisation has, as far as is known.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub lower_bound: Option<LowerBound>,
}

/// A realisation, proven: its `.mnet` text compiles to the admittance asked for, exactly, or
/// (`exact` false) within `relative_error` of it.
#[derive(Clone, Debug, Serialize, Deserialize, schemars::JsonSchema, PartialEq)]
pub struct Realisation {
    /// The name of the network in `mnet`.
    pub name: String,
    /// Complete `.mnet` text defining the network `name`.
    pub mnet: String,
    /// Its elements in all.
    pub elements: usize,
    /// Springs.
    pub springs: usize,
    /// Dampers.
    pub dampers: usize,
    /// Inerters.
    pub inerters: usize,
    /// Whether it is series-parallel (no bridge).
    pub series_parallel: bool,
    /// Whether every value is exact (rational, written as a terminating decimal or a fraction)
    /// and the admittance Q exactly. Where a step needed an irrational point (a minimum
    /// function's ω₀² or k, an interior minimum, a pole pair's ω²), the values are written
    /// to 17 significant digits and this is false.
    pub exact: bool,
    /// When not `exact`: the largest |Q_realised(jω) − Q(jω)| / |Q(jω)| of the recompiled
    /// network over 400 frequencies from a decade below Q's smallest pole or zero to a decade
    /// above its largest, each computed exactly at a rational ω.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub relative_error: Option<f64>,
    /// How it was found: `foster-cauer` (the preamble alone), `bott-duffin` (with Bott and
    /// Duffin's step), `bott-duffin-bridge` (with a biquadratic minimum function realised by
    /// Pantell's and Reza, Fialkow and Gerst's bridge) or `search` (a small network found by
    /// search, smaller than those).
    pub method: String,
}

/// A lower bound on the elements of every network realising Q(s).
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct LowerBound {
    /// The fewest elements in all.
    pub elements: usize,
    /// The fewest springs and inerters together: the McMillan degree.
    pub reactive: usize,
    /// The fewest dampers: none when Q(s) is lossless, else one.
    pub dampers: usize,
    /// Whether the realisation reaches the bound, so that it is proven minimal.
    pub reached: bool,
    /// The fewest elements of any series-parallel realisation: for a biquadratic minimum
    /// function 6 springs and inerters and 2 dampers (Hughes & Smith 2014), else `elements`.
    pub series_parallel: usize,
    /// Whether the realisation is series-parallel and reaches that, so that no series-parallel
    /// network has fewer elements.
    pub series_parallel_reached: bool,
}

impl Module {
    /// Realises network `name`'s admittance as a network of `topology`. A network that is not
    /// positive-real gets an entry with its witness and no realisation; one that mechnet does
    /// not realise (docs/synthesis.md) is a `bad-request` diagnostic saying what is left.
    pub fn synthesize(&self, name: &str, topology: Topology) -> Result<SynthesisEntry, Diagnostic> {
        let n = self.network(name).ok_or_else(|| {
            crate::not_declared(("network", "networks"), name, self.networks.iter().map(|n| n.network.name.as_str()))
        })?;
        let q = &n.reduction.admittance.exact;
        let degree = mechnet_synth::mcmillan_degree(q);
        let entry = |positive_real, witness| SynthesisEntry {
            network: name.to_owned(),
            positive_real,
            witness,
            degree,
            realisation: None,
            lower_bound: None,
        };
        let synthesis = match mechnet_synth::synthesize(q, topology) {
            Ok(s) => s,
            Err(SynthError::NotPositiveReal(w)) => return Ok(entry(false, Some(w))),
            Err(e) => {
                return Err(Diagnostic::new(
                    Code::BadRequest,
                    format!("cannot synthesise `{name}`: {e}"),
                    n.network.span,
                    "this network",
                )
                .with_help("docs/synthesis.md says which admittances are realised today"));
            }
        };
        let (realisation, _) = realisation(&synthesis, &format!("{name}_realised"), q)?;
        Ok(SynthesisEntry {
            realisation: Some(realisation),
            lower_bound: Some(lower_bound(&synthesis)),
            ..entry(true, None)
        })
    }
}

/// `synthesis`'s network as `.mnet` text defining `name`, proven to have admittance `q`, with
/// the admittance its text compiles to (`q` itself, or its 17-digit values').
pub(crate) fn realisation(
    synthesis: &Synthesis,
    name: &str,
    q: &mechnet_algebra::RationalFn,
) -> Result<(Realisation, mechnet_algebra::RationalFn), Diagnostic> {
    let mnet = synthesis.net.mnet(name);
    let (admittance, relative_error) = prove(&mnet, name, q, synthesis.relative_error.is_some())?;
    let counts = synthesis.net.counts();
    Ok((
        Realisation {
            name: name.to_owned(),
            mnet,
            elements: counts.elements(),
            springs: counts.springs,
            dampers: counts.dampers,
            inerters: counts.inerters,
            series_parallel: synthesis.net.is_series_parallel(),
            exact: relative_error.is_none(),
            relative_error,
            method: synthesis.method.keyword().to_owned(),
        },
        admittance,
    ))
}

/// The bounds on Q's realisations, and whether the realisation reaches them.
fn lower_bound(s: &Synthesis) -> LowerBound {
    let (elements, series_parallel) = (s.net.counts().elements(), s.series_parallel_lower_bound());
    LowerBound {
        elements: s.lower_bound(),
        reactive: s.degree,
        dampers: usize::from(!s.lossless),
        reached: s.lower_bound() == elements,
        series_parallel,
        series_parallel_reached: s.net.is_series_parallel() && series_parallel == elements,
    }
}

/// Compiles `mnet` on its own and checks that network `name` has admittance `q` exactly — or,
/// for an `approximate` realisation, measures how close it is (and checks it is within
/// [`mechnet_synth::MAX_RELATIVE_ERROR`]). A realisation that is not is a bug, and is never
/// reported as one. Returns the admittance the text compiles to, with the relative error.
fn prove(
    mnet: &str,
    name: &str,
    q: &mechnet_algebra::RationalFn,
    approximate: bool,
) -> Result<(mechnet_algebra::RationalFn, Option<f64>), Diagnostic> {
    let bug = |why: String| {
        Diagnostic::unlocated(Code::BadRequest, format!("the realisation found is wrong ({why}): a bug in mechnet"))
            .with_help("please report it with the network file")
    };
    let options = crate::CompileOptions { numeric_only: true, ..Default::default() };
    let module = crate::compile(mnet, &options).map_err(|d| {
        let first = d.iter().find(|d| d.is_error()).map_or_else(String::new, ToString::to_string);
        Diagnostic::unlocated(
            Code::Limit,
            format!("the realisation found cannot be written as a file mechnet reads: {first}"),
        )
        .with_help("its values need more digits than a number may have (docs/diagnostics.md#limits)")
    })?;
    let again = module.network(name).ok_or_else(|| bug("it lost its name".into()))?.reduction.admittance.exact.clone();
    if approximate && again != *q {
        let error = mechnet_synth::relative_error(&again, q);
        return if error <= mechnet_synth::MAX_RELATIVE_ERROR {
            Ok((again, Some(error)))
        } else {
            Err(bug(format!("its admittance is {error:.1e} off")))
        };
    }
    if again != *q { Err(bug("its admittance differs".into())) } else { Ok((again, None)) }
}
