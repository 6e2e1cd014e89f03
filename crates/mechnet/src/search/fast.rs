//! The search's fast route, for searches whose every measure is a white-road one (J1, J3,
//! `white_rms`) on a road whose wheels are undelayed (quarter and roll-plane half cars): a
//! candidate's Q(s) from its shape in dual numbers, the vehicle's model assembled in them
//! (`mechnet_vehicle::matrices_in`), and the variances with their gradients by one adjoint
//! Lyapunov solve per measure (`mechnet_eval::white_road_variances`) — no big integers, no
//! exact reduction, no exact verdict in the loop. The optimum found is measured again on the
//! exact model before it is reported (docs/search.md, "Optimising each candidate").

use mechnet_algebra::Dual;
use mechnet_network::{MAX_SEARCH_ELEMENTS, Measure, NetworkId, Search, Vehicle};
use mechnet_vehicle::Admittances;

use crate::CompiledVehicle;

/// Q(s) = N/D, ascending coefficients, in dual numbers of `D` directions.
type Polynomials<const D: usize> = (Vec<Dual<D>>, Vec<Dual<D>>);

/// The most directions a candidate's gradient has: one per element value.
pub(crate) const MAX_DIRECTIONS: usize = MAX_SEARCH_ELEMENTS;

/// A device's handle, name and Q(s) = N/D (ascending f64 coefficients).
struct Device {
    network: NetworkId,
    name: String,
    q: (Vec<f64>, Vec<f64>),
}

/// What the candidates of one search share on the fast route.
pub(crate) struct FastRoute {
    /// The search's vehicle, every strut the candidate.
    vehicle: Vehicle,
    /// The candidate's handle (one past the module's networks).
    candidate: NetworkId,
    /// The vehicle's devices (anti-roll bars that are networks).
    devices: Vec<Device>,
    /// Each measure's output, in the search's order (objective first).
    outputs: Vec<usize>,
    /// Each measure's RMS per √variance: its own factor times 2π√(κV).
    factors: Vec<f64>,
    /// The road's sides, their wheels undelayed.
    sides: Vec<Vec<mechnet_eval::Wheel>>,
}

impl FastRoute {
    /// The route for `search`'s `measures` on `base` with the candidate as `candidate`, or
    /// `None` when a measure is not a white-road one or a wheel is delayed behind another
    /// (then the search takes the direct route, derivative-free).
    pub(crate) fn new(
        base: &CompiledVehicle,
        search: &Search,
        measures: &[&Measure],
        candidate: NetworkId,
    ) -> Option<FastRoute> {
        let white: Option<Vec<(usize, f64)>> = measures.iter().map(|m| crate::measure::white_output(m, base)).collect();
        let sides = crate::analysis::road_sides(base, search.settings.speed);
        if sides.iter().flatten().any(|w| w.delay != 0.0) {
            return None;
        }
        let scale = mechnet_eval::white_road_scale(search.settings.roughness, search.settings.speed);
        let (outputs, factors) = white?.into_iter().map(|(output, factor)| (output, factor * scale)).unzip();
        let mut vehicle = base.vehicle.clone();
        vehicle.struts.iter_mut().for_each(|s| *s = candidate);
        let devices = base
            .struts
            .iter()
            .filter(|s| vehicle.devices.values().any(|&d| d == s.network))
            .map(|s| Device {
                network: s.network,
                name: s.name.clone(),
                q: Admittances::<f64>::admittance_in(base.struts.as_slice(), s.network),
            })
            .collect();
        Some(FastRoute { vehicle, candidate, devices, outputs, factors, sides })
    }

    /// Each measure, with its derivatives in `D` directions, of the vehicle whose struts
    /// have admittance `q` (`D` as small as the candidate allows: every direction costs in
    /// every operation).
    pub(crate) fn measures<const D: usize>(&self, q: Polynomials<D>) -> Result<Vec<Dual<D>>, super::CandidateError> {
        let struts = CandidateStruts { route: self, strut: q };
        let model = mechnet_vehicle::matrices_in(&self.vehicle, &struts)?;
        let variances = mechnet_eval::white_road_variances(&model, &self.outputs, &self.sides)?;
        Ok(variances.into_iter().zip(&self.factors).map(|(v, &factor)| sqrt(v) * Dual::constant(factor)).collect())
    }
}

/// √v with its derivatives.
fn sqrt<const D: usize>(v: Dual<D>) -> Dual<D> {
    let root = v.value.max(0.0).sqrt();
    Dual { value: root, derivatives: v.derivatives.map(|d| 0.5 * d / root) }
}

/// The candidate's Q(s) and the devices', by handle, for the generic assembly.
struct CandidateStruts<'a, const D: usize> {
    route: &'a FastRoute,
    strut: Polynomials<D>,
}

impl<const D: usize> Admittances<Dual<D>> for CandidateStruts<'_, D> {
    fn admittance_in(&self, id: NetworkId) -> Polynomials<D> {
        if id == self.route.candidate {
            return self.strut.clone();
        }
        let device = self.route.devices.iter().find(|d| d.network == id).expect("a device of the vehicle");
        let constants = |c: &[f64]| c.iter().map(|&x| Dual::constant(x)).collect();
        (constants(&device.q.0), constants(&device.q.1))
    }

    fn name(&self, id: NetworkId) -> &str {
        match self.route.devices.iter().find(|d| d.network == id) {
            Some(device) => &device.name,
            None => "candidate",
        }
    }
}
