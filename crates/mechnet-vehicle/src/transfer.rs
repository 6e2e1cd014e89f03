//! A vehicle's transfer functions when its struts are one candidate network, as polynomials
//! in s and in the candidate's dynamic stiffness per unit of motion ratio², ζ(s) = s·Q(s):
//! found once, exactly, so that a loop over the candidate's values composes them with each
//! point's Q(s) instead of assembling and solving a model.
//!
//! The model reads the candidate only through each strut's Z(s) = MR²·ζ(s), a rank-one term
//! of its second-order equations. So det(sI − A) and T(s)·det(sI − A) are polynomials in s
//! and ζ, of degree in ζ at most the number of candidate struts and devices (a strut's own
//! force too: lᵀ·adj(K + ζ l lᵀ) = lᵀ·adj(K)); one probe more than that is taken. They are
//! found by probing: the exact model with the candidate a
//! spring of stiffness t (so ζ = t) for as many values of t as the degree needs, each one's
//! characteristic polynomials exact, then interpolated in t, exactly.

use mechnet_algebra::{BigRational, QMat, RationalFn};
use mechnet_network::{NetworkId, Vehicle};
use num_traits::{One, Zero};

use crate::{CodegenError, Matrices, Struts, matrices_in};

/// What a transfer function is taken of: an output, driven by the sum of some inputs at once
/// (the wheels of one side of a road).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Channel {
    /// The output's index.
    pub output: usize,
    /// The inputs', each with weight 1.
    pub inputs: Vec<usize>,
}

/// `Σₖ ζᵏ·pₖ(s)`: `[k][i]` is the coefficient of ζᵏsⁱ, each the f64 nearest its exact value
/// (so an exact zero is 0).
pub type Bivariate = Vec<Vec<f64>>;

/// Each channel's transfer function T(s) = N(s, ζ)/D(s, ζ) with ζ = s·Q(s) the candidate's.
#[derive(Clone, Debug)]
pub struct CandidateTransfer {
    /// D(s, ζ) = det(sI − A).
    denominator: Bivariate,
    /// Per channel, N(s, ζ) = T(s)·det(sI − A).
    numerators: Vec<Bivariate>,
}

impl CandidateTransfer {
    /// The characteristic polynomial det(sI − A), in s and ζ.
    pub fn denominator(&self) -> &Bivariate {
        &self.denominator
    }

    /// Channel `channel`'s T(s)·det(sI − A), in s and ζ.
    pub fn numerator(&self, channel: usize) -> &Bivariate {
        &self.numerators[channel]
    }

    /// How many channels.
    pub fn channels(&self) -> usize {
        self.numerators.len()
    }
}

/// `vehicle`'s transfer functions on `channels` with every strut that is `candidate` a free
/// ζ(s); its other networks (devices) are `others`'.
pub fn candidate_transfer(
    vehicle: &Vehicle,
    others: &(impl Struts + ?Sized),
    candidate: NetworkId,
    channels: &[Channel],
) -> Result<CandidateTransfer, CodegenError> {
    // Every strut or device that is the candidate is a rank-one term in ζ.
    let struts = vehicle.struts.iter().chain(vehicle.devices.values()).filter(|&&s| s == candidate).count();
    // Degree ≤ struts in ζ: that many and two more probes.
    let probes: Vec<BigRational> = (1..=struts as i64 + 2).map(|t| BigRational::from_integer(t.into())).collect();
    let mut denominators = Vec::with_capacity(probes.len());
    let mut numerators: Vec<Vec<Vec<BigRational>>> = vec![Vec::with_capacity(probes.len()); channels.len()];
    for t in &probes {
        let probe = Probe { others, candidate, spring: RationalFn::monomial(t, -1) };
        let m = matrices_in::<BigRational>(vehicle, &probe)?;
        let det = monic_characteristic(&m.a);
        for (channel, numerator) in channels.iter().zip(&mut numerators) {
            numerator.push(channel_numerator(&m, &det, &channel.inputs, channel.output));
        }
        denominators.push(det);
    }
    Ok(CandidateTransfer {
        denominator: interpolate(&probes, &denominators),
        numerators: numerators.iter().map(|n| interpolate(&probes, n)).collect(),
    })
}

/// The channel from the sum of `inputs` to `output` of `m` as (N, D), ascending, exactly and
/// not reduced: D = det(sI − A), monic, and N = c·adj(sI − A)·b + (d + s·d₁)·D, the
/// determinant of Rosenbrock's system matrix [[sI − A, −b], [c, d + s·d₁]], whose roots are
/// the channel's invariant zeros (those a pole cancels among them).
pub fn channel_transfer(
    m: &Matrices<BigRational>,
    inputs: &[usize],
    output: usize,
) -> (Vec<BigRational>, Vec<BigRational>) {
    let det = monic_characteristic(&m.a);
    (channel_numerator(m, &det, inputs, output), det)
}

/// [`channel_transfer`]'s N, given D = `det`.
fn channel_numerator(m: &Matrices<BigRational>, det: &[BigRational], inputs: &[usize], y: usize) -> Vec<BigRational> {
    let sum = |row: &dyn Fn(usize) -> BigRational| inputs.iter().map(|&u| row(u)).sum::<BigRational>();
    // c·adj(sI − A)·b = det(sI − A + b c) − det(sI − A), then the feedthrough D + s·D₁.
    let mut shifted = m.a.clone();
    for i in 0..shifted.rows {
        let b_i = sum(&|u| m.b.get(i, u).clone());
        for j in 0..shifted.cols {
            let entry = shifted.get(i, j) - &b_i * m.c.get(y, j);
            shifted.set(i, j, entry);
        }
    }
    let mut n = monic_characteristic(&shifted);
    let (d, d_dot) = (sum(&|u| m.d.get(y, u).clone()), sum(&|u| m.d_dot.get(y, u).clone()));
    n.resize(det.len() + 1, BigRational::zero());
    for (i, c) in det.iter().enumerate() {
        n[i] += c * &d - c;
        n[i + 1] += c * &d_dot;
    }
    n
}

/// det(sI − a), ascending, exactly.
fn monic_characteristic(a: &QMat) -> Vec<BigRational> {
    let p = a.characteristic_polynomial();
    let lead = BigRational::from_integer(p.leading());
    p.coeffs().iter().map(|c| BigRational::from_integer(c.clone()) / &lead).collect()
}

/// The polynomial in ζ through `(probes[j], values[j])`, coefficient by coefficient of s
/// (Lagrange's form, exact), as f64 without the zero top powers of either variable.
fn interpolate(probes: &[BigRational], values: &[Vec<BigRational>]) -> Bivariate {
    let len = values.iter().map(Vec::len).max().unwrap_or(0);
    let mut out = vec![vec![BigRational::zero(); len]; probes.len()];
    for (j, (tj, yj)) in probes.iter().zip(values).enumerate() {
        // Lagrange's basis polynomial of probe j, ascending in ζ.
        let mut basis = vec![BigRational::one()];
        for (l, tl) in probes.iter().enumerate() {
            if l == j {
                continue;
            }
            let inv = (tj - tl).recip();
            let mut next = vec![BigRational::zero(); basis.len() + 1];
            for (k, b) in basis.iter().enumerate() {
                next[k + 1] += b * &inv;
                next[k] -= b * tl * &inv;
            }
            basis = next;
        }
        for (k, bk) in basis.iter().enumerate() {
            for (i, y) in yj.iter().enumerate() {
                out[k][i] += bk * y;
            }
        }
    }
    let mut out: Bivariate = out.iter().map(|p| p.iter().map(mechnet_algebra::Scalar::to_f64).collect()).collect();
    for p in &mut out {
        while p.last() == Some(&0.0) {
            p.pop();
        }
    }
    while out.last().is_some_and(Vec::is_empty) {
        out.pop();
    }
    out
}

/// The vehicle's networks with the candidate a spring: `others`' exact admittances, and
/// `spring` for the candidate.
struct Probe<'a, S: ?Sized> {
    others: &'a S,
    candidate: NetworkId,
    spring: RationalFn,
}

impl<S: Struts + ?Sized> Struts for Probe<'_, S> {
    fn admittance(&self, id: NetworkId) -> &RationalFn {
        if id == self.candidate { &self.spring } else { self.others.admittance(id) }
    }

    fn name(&self, id: NetworkId) -> &str {
        if id == self.candidate { "candidate" } else { self.others.name(id) }
    }
}
