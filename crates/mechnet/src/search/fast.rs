//! The search's fast route, for searches whose every measure is a white-road one (J1, J3,
//! `white_rms`) on a road whose wheels are undelayed (quarter and roll-plane half cars): the
//! vehicle's transfer functions as polynomials in s and the candidate's dynamic stiffness,
//! found once exactly (`mechnet_vehicle::candidate_transfer`); then at each point the
//! candidate's Q(s) from its shape in dual numbers, composed with them, and each variance
//! with its gradient by Åström's table (`mechnet_eval::candidate_variances`) — no model
//! assembled, no big integers, no allocation, no exact verdict in the loop. The optimum found is measured again on the
//! exact model before it is reported (docs/search.md, "Optimising each candidate").

use mechnet_algebra::Dual;
use mechnet_network::{MAX_SEARCH_ELEMENTS, Measure, NetworkId, Search};
use mechnet_vehicle::{CandidateTransfer, Channel};
use num_traits::Zero;

use crate::CompiledVehicle;

/// The most directions a candidate's gradient has: one per element value.
pub(crate) const MAX_DIRECTIONS: usize = MAX_SEARCH_ELEMENTS;

/// The most measures a search takes on this route (objective and constraints; more take the
/// direct route): each evaluation's workspace is on the stack.
pub(crate) const MAX_MEASURES: usize = 16;

/// The most channels (a measure's output driven by one side of the road).
const MAX_CHANNELS: usize = 32;

/// What the candidates of one search share on the fast route.
pub(crate) struct FastRoute {
    /// The vehicle's transfer functions in s and the candidate's ζ = s·Q(s): measure m's on
    /// road side j is channel m·sides + j.
    transfer: CandidateTransfer,
    /// The road's sides.
    sides: usize,
    /// Each measure's RMS per √variance: its own factor times 2π√(κV).
    factors: Vec<f64>,
}

impl FastRoute {
    /// The route for `search`'s `measures` on `base` with the candidate as `candidate`, or
    /// `None` when a measure is not a white-road one, a wheel is delayed behind another, or
    /// the measures are more than [`MAX_MEASURES`] (then the search takes the direct route,
    /// derivative-free).
    pub(crate) fn new(
        base: &CompiledVehicle,
        search: &Search,
        measures: &[&Measure],
        candidate: NetworkId,
    ) -> Option<FastRoute> {
        let white: Option<Vec<(usize, f64)>> = measures.iter().map(|m| crate::measure::white_output(m, base)).collect();
        let sides = crate::analysis::road_sides(base, search.settings.speed);
        if sides.is_empty() || sides.iter().flatten().any(|w| w.delay != 0.0) || measures.len() > MAX_MEASURES {
            return None;
        }
        let scale = mechnet_eval::white_road_scale(search.settings.roughness, search.settings.speed);
        let (outputs, factors): (Vec<usize>, Vec<f64>) =
            white?.into_iter().map(|(output, factor)| (output, factor * scale)).unzip();
        let channels: Vec<Channel> = outputs
            .iter()
            .flat_map(|&output| {
                sides.iter().map(move |side| Channel { output, inputs: side.iter().map(|w| w.input).collect() })
            })
            .collect();
        if channels.len() > MAX_CHANNELS {
            return None;
        }
        let mut vehicle = base.vehicle.clone();
        vehicle.struts.iter_mut().for_each(|s| *s = candidate);
        // Found exactly, once per search; a vehicle it cannot be found for takes the direct
        // route, which reports why.
        let transfer =
            mechnet_vehicle::candidate_transfer(&vehicle, base.struts.as_slice(), candidate, &channels).ok()?;
        Some(FastRoute { transfer, sides: sides.len(), factors })
    }

    /// How many measures.
    pub(crate) fn len(&self) -> usize {
        self.factors.len()
    }

    /// Each measure, with its derivatives in `D` directions, of the vehicle whose struts
    /// have admittance `q` = (N, D), written to `out` (one per measure; `D` as small as the
    /// candidate allows: every direction costs in every operation). Allocates nothing.
    pub(crate) fn measures<const D: usize>(
        &self,
        q: (&[Dual<D>], &[Dual<D>]),
        out: &mut [Dual<D>],
    ) -> Result<(), mechnet_eval::RmsError> {
        let mut variances = [Dual::<D>::zero(); MAX_CHANNELS];
        let variances = &mut variances[..self.transfer.channels()];
        mechnet_eval::candidate_variances(&self.transfer, q, variances)?;
        for ((slot, &factor), sides) in out.iter_mut().zip(&self.factors).zip(variances.chunks(self.sides)) {
            let variance = sides.iter().fold(Dual::zero(), |sum, &v| sum + v);
            *slot = sqrt(variance) * Dual::constant(factor);
        }
        Ok(())
    }
}

/// √v with its derivatives.
fn sqrt<const D: usize>(v: Dual<D>) -> Dual<D> {
    let root = v.value.max(0.0).sqrt();
    Dual { value: root, derivatives: v.derivatives.map(|d| 0.5 * d / root) }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::search::{candidate_handle, candidates};

    /// From a candidate's values to its measures with their gradients — Q(s) from its shape,
    /// the composition and Åström's table — nothing is allocated, for every candidate of the
    /// bundled search, on its quarter car (counted on this thread by the allocator
    /// `allocation_counter` installs in this crate's tests).
    #[test]
    fn an_evaluation_allocates_nothing() {
        let source = include_str!("../../../../networks/search.mnet");
        let module = crate::compile(source, &Default::default()).unwrap();
        let search = &module.searches[0];
        let measures: Vec<&Measure> = std::iter::once(&search.objective)
            .chain(search.constraints.iter().map(|c| &c.constraint.measure))
            .collect();
        let route = FastRoute::new(&module[search.vehicle], search, &measures, candidate_handle(&module)).unwrap();
        let mechnet_network::SearchSpace::Layouts { limits, .. } = search.space else { panic!("a layout search") };
        let (_, shapes) = candidates(limits);
        let mut out = vec![Dual::<MAX_DIRECTIONS>::zero(); route.len()];
        let mut evaluated = 0;
        for shape in &shapes {
            let values: Vec<Dual<MAX_DIRECTIONS>> =
                (0..shape.leaves().len()).map(|i| Dual::variable(1e3 * (i + 1) as f64, i, 1.0)).collect();
            let mut measured = Ok(());
            let info = allocation_counter::measure(|| {
                let (n, d) = shape.admittance(&values).unwrap();
                measured = route.measures((n.coeffs(), d.coeffs()), &mut out);
            });
            // A failure builds its message; a success allocates nothing.
            if measured.is_ok() {
                assert_eq!(info.count_total, 0, "{}", shape.mnet(None));
                evaluated += 1;
            }
        }
        // Every candidate with a damper has its measures (the others are lossless).
        let damped = shapes.iter().filter(|s| s.counts()[crate::search::topology::Kind::Damper as usize] > 0).count();
        assert_eq!(evaluated, damped);
    }
}
