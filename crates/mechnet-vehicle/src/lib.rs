//! Vehicle models as state space, generated for any strut admittance Q(s).
//!
//! Each strut's dynamic stiffness Z(s) = MR²·s·Q(s) (force per relative displacement) is
//! split into a polynomial part b∞s² + c∞s + k∞, which enters the mass, damping and stiffness
//! matrices, and a strictly proper rest R(s)/Dz(s) in lowest terms, realised minimally in
//! controllable canonical form with deg Dz internal strut states. The vehicle is then
//! M ẍ + C ẋ + K x = G ξ + E₀ u + E₁ u̇ (u̇ from tyre damping on the road input), made first
//! order with the state (x, ẋ − M⁻¹E₁u, ξ), so no input derivative enters the state equation.
//! The assembly is written once, generic over the field: [`build`] runs it in f64 for
//! numerics, [`exact_state_matrix`] in exact rationals for exact verdicts. The equations and sign
//! conventions are in `docs/models.md`.

use mechnet_algebra::{BigRational, Mat, QMat, RationalFn, Scalar};
use mechnet_network::{Vehicle, VehicleModel};
use nalgebra::DMatrix;
use num_complex::Complex64;
use num_traits::Zero;

/// The f64 matrix type of the models.
pub type Matrix = DMatrix<f64>;

/// Why a model could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CodegenError {
    /// The strut's admittance grows faster than an inerter's (degree of N > degree of D + 1).
    #[error(
        "the admittance of strut `{0}` grows faster than b·s, so its force would depend on the third derivative of the travel"
    )]
    TooImproper(String),
    /// The mass matrix is singular (possible only with non-passive struts).
    #[error("the mass matrix is singular: strut `{0}` cancels a mass (a negative inertance?)")]
    SingularMass(String),
    /// The mass matrix is regular (decided exactly) but too ill-conditioned to invert in f64.
    #[error(
        "the mass matrix is regular but its condition number ({condition:.1e}) is beyond what f64 inverts faithfully: the masses and inertances differ by too many orders of magnitude"
    )]
    IllConditionedMass {
        /// max|M|·max|M⁻¹| in f64 (infinite when f64 finds M singular).
        condition: f64,
    },
    /// A model's matrices or an output's coefficients do not have the shapes its description
    /// gives: a bug in the model's code, reported rather than computed past.
    #[error("{0} (in the model's assembly: please report it)")]
    Shape(#[from] mechnet_algebra::ShapeError),
}

impl CodegenError {
    /// The diagnostic for a vehicle declared at `at` that got no model: its code, label and
    /// what to do.
    pub fn diagnostic(&self, at: mechnet_syntax::Span) -> mechnet_syntax::Diagnostic {
        use mechnet_syntax::{Code, Diagnostic};
        let (code, label, help) = match self {
            CodegenError::TooImproper(_) | CodegenError::SingularMass(_) => (
                Code::BadValue,
                "no model for this vehicle",
                "a strut must be a passive network or an admittance that grows at most like b·s",
            ),
            CodegenError::IllConditionedMass { .. } => (
                Code::Numeric,
                "no f64 model for this vehicle",
                "check the masses and inertances for a wrong exponent or unit",
            ),
            CodegenError::Shape(_) => (
                Code::Numeric,
                "no model for this vehicle",
                "this is a fault in mechnet, not in the file: please report it with the file",
            ),
        };
        Diagnostic::new(code, self.to_string(), at, label).with_help(help)
    }
}

/// A linear model ẋ = A x + B u, y = C x + D u + D₁ u̇, with named signals.
///
/// `d_dot` (D₁) is nonzero only for outputs that depend on the rate of an input — an
/// acceleration when tyre damping meets an inerter-like strut — and is kept so that frequency
/// responses stay exact: H(s) = C (sI − A)⁻¹ B + D + s·D₁.
#[derive(Clone, Debug)]
pub struct StateSpace {
    /// State matrix, n × n.
    pub a: DMatrix<f64>,
    /// Input matrix, n × m.
    pub b: DMatrix<f64>,
    /// Output matrix, p × n.
    pub c: DMatrix<f64>,
    /// Feedthrough, p × m.
    pub d: DMatrix<f64>,
    /// Feedthrough of input rates, p × m.
    pub d_dot: DMatrix<f64>,
    /// State names.
    pub states: Vec<String>,
    /// Input names.
    pub inputs: Vec<String>,
    /// Output names.
    pub outputs: Vec<String>,
    /// The same model in second-order form, for well-conditioned frequency responses.
    pub dynamics: Dynamics,
}

/// The model as M ẍ + C ẋ + K x + Σ Lᵢᵀ Fᵢ_rest = E₀ u + E₁ u̇ with each strut's strictly
/// proper rest R/Dz kept as polynomials, so that H(s) is a small dense solve per frequency with
/// the struts' dynamic stiffness evaluated directly — no realisation scaling, and no
/// amplification near a pole at 0 that cancels (a strut without static stiffness).
#[derive(Clone, Debug)]
pub struct Dynamics {
    mass: Mat<f64>,
    damping: Mat<f64>,
    stiffness: Mat<f64>,
    e0: Mat<f64>,
    e1: Mat<f64>,
    /// Per strut: travel vector L and dynamic stiffness Z = MR²·s·Q (numerator, denominator).
    struts: Vec<(Vec<f64>, Vec<f64>, Vec<f64>)>,
    /// Per output: coefficients of x, ẋ, ẍ and u, or the strut whose force it is.
    outputs: Vec<([Vec<f64>; 4], Option<usize>)>,
}

impl Dynamics {
    /// The same model with one more input, the combination Σ wᵢ·(input uᵢ).
    fn with_combined_input(&self, weights: &[(usize, f64)]) -> Dynamics {
        let widen = |e: &Mat<f64>| {
            let mut out = Mat::zeros(e.rows, e.cols + 1);
            for i in 0..e.rows {
                for j in 0..e.cols {
                    out.set(i, j, *e.get(i, j));
                }
                out.set(i, e.cols, weights.iter().map(|&(u, w)| w * e.get(i, u)).sum());
            }
            out
        };
        let mut d = self.clone();
        d.e0 = widen(&self.e0);
        d.e1 = widen(&self.e1);
        for (coefficients, _) in &mut d.outputs {
            let u = &coefficients[3];
            let combined = weights.iter().map(|&(i, w)| w * u.get(i).copied().unwrap_or(0.0)).sum();
            coefficients[3].resize(self.e0.cols, 0.0);
            coefficients[3].push(combined);
        }
        d
    }

    /// Output `y`'s response to a unit of input `u` at each of `points` (`None` exactly at a
    /// pole), reusing one workspace for all of them.
    pub fn response(&self, u: usize, y: usize, points: &[Complex64]) -> Vec<Option<Complex64>> {
        let n = self.mass.rows;
        let (m, c, k0) = (self.mass.entries(), self.damping.entries(), self.stiffness.entries());
        // Each strut's Lᵢ·Lⱼ, once.
        let outer: Vec<Vec<f64>> =
            self.struts.iter().map(|(l, _, _)| (0..n * n).map(|ij| l[ij / n] * l[ij % n]).collect()).collect();
        let e0: Vec<f64> = (0..n).map(|i| *self.e0.get(i, u)).collect();
        let e1: Vec<f64> = (0..n).map(|i| *self.e1.get(i, u)).collect();
        let (out, strut) = (&self.outputs[y].0, self.outputs[y].1);
        let direct = out[3].get(u).copied().unwrap_or(0.0);
        let mut k = vec![Complex64::new(0.0, 0.0); n * n];
        let mut x = vec![Complex64::new(0.0, 0.0); n];
        let mut z = vec![Complex64::new(0.0, 0.0); self.struts.len()];
        points
            .iter()
            .map(|&s| {
                let s2 = s * s;
                let horner = |c: &[f64]| c.iter().rev().fold(Complex64::new(0.0, 0.0), |acc, &x| acc * s + x);
                for i in 0..z.len() {
                    // Identical struts (the usual half car) share one evaluation.
                    let (_, num, den) = &self.struts[i];
                    let same = (0..i).find(|&j| self.struts[j].1 == *num && self.struts[j].2 == *den);
                    z[i] = match same {
                        Some(j) => z[j],
                        None => horner(num) / horner(den),
                    };
                }
                for ij in 0..n * n {
                    let mut v = s2 * m[ij] + s * c[ij] + k0[ij];
                    for (zi, o) in z.iter().zip(&outer) {
                        v += zi * o[ij];
                    }
                    k[ij] = v;
                }
                for i in 0..n {
                    x[i] = e0[i] + s * e1[i];
                }
                solve_dense(&mut k, &mut x, n)?;
                let dot = |c: &[f64]| c.iter().zip(&x).map(|(a, b)| b * a).sum::<Complex64>();
                Some(match strut {
                    Some(i) => z[i] * dot(&self.struts[i].0),
                    None => dot(&out[0]) + dot(&out[1]) * s + dot(&out[2]) * s2 + direct,
                })
            })
            .collect()
    }

    /// Every output's response to a unit of input `u` at complex frequency `s`, or `None`
    /// exactly at a pole.
    pub fn transfer(&self, s: Complex64, u: usize) -> Option<Vec<Complex64>> {
        let n = self.mass.rows;
        let at = |m: &Mat<f64>, i: usize, j: usize| *m.get(i, j);
        let horner = |c: &[f64]| c.iter().rev().fold(Complex64::new(0.0, 0.0), |acc, &x| acc * s + x);
        let z: Vec<Complex64> = self.struts.iter().map(|(_, num, den)| horner(num) / horner(den)).collect();
        let mut k = vec![Complex64::new(0.0, 0.0); n * n];
        for i in 0..n {
            for j in 0..n {
                let mut v = s * s * at(&self.mass, i, j) + s * at(&self.damping, i, j) + at(&self.stiffness, i, j);
                for ((l, _, _), zi) in self.struts.iter().zip(&z) {
                    v += zi * l[i] * l[j];
                }
                k[i * n + j] = v;
            }
        }
        let mut x: Vec<Complex64> = (0..n).map(|i| at(&self.e0, i, u) + s * at(&self.e1, i, u)).collect();
        solve_dense(&mut k, &mut x, n)?;
        let dot = |c: &[f64], v: &[Complex64]| c.iter().zip(v).map(|(a, b)| b * a).sum::<Complex64>();
        Some(
            self.outputs
                .iter()
                .map(|([px, pv, pa, pu], strut)| match strut {
                    Some(i) => z[*i] * dot(&self.struts[*i].0, &x),
                    None => {
                        let direct = pu.get(u).copied().unwrap_or(0.0);
                        dot(px, &x) + dot(pv, &x) * s + dot(pa, &x) * s * s + direct
                    }
                })
                .collect(),
        )
    }
}

/// Gaussian elimination with partial pivoting, in place (Cramer's rule for 2 × 2); `None`
/// when singular.
fn solve_dense(a: &mut [Complex64], b: &mut [Complex64], n: usize) -> Option<()> {
    if n == 2 {
        let det = a[0] * a[3] - a[1] * a[2];
        if det.norm_sqr() == 0.0 {
            return None;
        }
        let (b0, b1) = (b[0], b[1]);
        b[0] = (b0 * a[3] - b1 * a[1]) / det;
        b[1] = (a[0] * b1 - a[2] * b0) / det;
        return Some(());
    }
    // One reciprocal per pivot: complex division costs several multiplications.
    let mut inverse_pivots = [Complex64::new(0.0, 0.0); 8];
    let mut inverse_pivots_heap = Vec::new();
    let inv: &mut [Complex64] = if n <= 8 {
        &mut inverse_pivots[..n]
    } else {
        inverse_pivots_heap.resize(n, Complex64::new(0.0, 0.0));
        &mut inverse_pivots_heap
    };
    for k in 0..n {
        let mut p = k;
        for i in k + 1..n {
            if a[i * n + k].norm_sqr() > a[p * n + k].norm_sqr() {
                p = i;
            }
        }
        if a[p * n + k].norm_sqr() == 0.0 {
            return None;
        }
        if p != k {
            for j in k..n {
                a.swap(k * n + j, p * n + j);
            }
            b.swap(k, p);
        }
        inv[k] = a[k * n + k].inv();
        for i in k + 1..n {
            let f = a[i * n + k] * inv[k];
            if f.norm_sqr() == 0.0 {
                continue;
            }
            for j in k + 1..n {
                let t = a[k * n + j];
                a[i * n + j] -= f * t;
            }
            let t = b[k];
            b[i] -= f * t;
        }
    }
    for i in (0..n).rev() {
        let mut acc = b[i];
        for j in i + 1..n {
            acc -= a[i * n + j] * b[j];
        }
        b[i] = acc * inv[i];
    }
    Some(())
}

impl StateSpace {
    /// The index of a named input.
    pub fn input(&self, name: &str) -> Option<usize> {
        self.inputs.iter().position(|n| n == name)
    }

    /// The same model with one more input, `name`: the combination Σ wᵢ·(input uᵢ) of
    /// existing inputs (a modal road input such as heave or warp), appended last.
    pub fn with_combined_input(&self, name: &str, weights: &[(usize, f64)]) -> StateSpace {
        let widen = |m: &DMatrix<f64>| {
            DMatrix::from_fn(m.nrows(), m.ncols() + 1, |i, j| {
                if j < m.ncols() { m[(i, j)] } else { weights.iter().map(|&(u, w)| w * m[(i, u)]).sum() }
            })
        };
        let mut ss = self.clone();
        ss.b = widen(&self.b);
        ss.d = widen(&self.d);
        ss.d_dot = widen(&self.d_dot);
        ss.inputs.push(name.to_owned());
        ss.dynamics = self.dynamics.with_combined_input(weights);
        ss
    }

    /// The index of a named output.
    pub fn output(&self, name: &str) -> Option<usize> {
        self.outputs.iter().position(|n| n == name)
    }
}

/// A strut's dynamic stiffness, split: polynomial part and minimal realisation of the rest.
#[derive(Clone)]
struct StrutModel<T> {
    /// k∞, c∞, b∞ (coefficients of s⁰, s¹, s² of the polynomial part).
    poly: [T; 3],
    /// Companion matrix of the rest, m × m.
    a: Mat<T>,
    /// Output row of the rest, 1 × m (input row is e_m).
    c: Vec<T>,
    /// The whole dynamic stiffness Z(s), as f64 coefficients (numerator, denominator; ascending).
    z: (Vec<f64>, Vec<f64>),
}

impl<T: Scalar> StrutModel<T> {
    /// Z = MR²·s·Q with Q = N/D in lowest terms: since gcd(N, D) = 1, s·N/D is in lowest terms
    /// unless s divides D, and then N/(D/s) is. So no gcd is needed, in any field.
    fn new(name: &str, q: &RationalFn, motion_ratio: &BigRational) -> Result<StrutModel<T>, CodegenError> {
        let mr2 = T::from_rational(&(motion_ratio * motion_ratio));
        let coef = |c: &[mechnet_algebra::BigInt]| -> Vec<T> { c.iter().map(T::from_integer).collect() };
        let (mut n, mut d) = (coef(q.num().coeffs()), coef(q.den().coeffs()));
        if q.den().s_valuation() > 0 {
            d.remove(0);
        } else {
            n.insert(0, T::zero());
        }
        for x in n.iter_mut() {
            *x *= mr2.clone();
        }
        let z = (n.iter().map(T::to_f64).collect(), d.iter().map(T::to_f64).collect());
        let dd = d.len() - 1;
        let lead = d[dd].clone();
        let d: Vec<T> = d.iter().map(|x| x.clone() / lead.clone()).collect();
        for x in n.iter_mut() {
            *x = x.clone() / lead.clone();
        }
        // Long division n = quotient·d + rest.
        let mut quotient = vec![T::zero(); n.len().saturating_sub(dd).max(1)];
        while n.len() > dd && !n.is_empty() {
            let k = n.len() - 1 - dd;
            let t = n.last().cloned().expect("nonempty");
            for (i, dc) in d.iter().enumerate() {
                n[k + i] -= t.clone() * dc.clone();
            }
            quotient[k] = t;
            n.pop();
        }
        if quotient.len() > 3 && quotient[3..].iter().any(|x| !x.is_zero()) {
            return Err(CodegenError::TooImproper(name.to_owned()));
        }
        let get = |i: usize| quotient.get(i).cloned().unwrap_or_else(T::zero);
        let mut a = Mat::zeros(dd, dd);
        for i in 0..dd.saturating_sub(1) {
            a.set(i, i + 1, T::one());
        }
        for (j, dj) in d.iter().take(dd).enumerate() {
            a.set(dd - 1, j, -dj.clone());
        }
        let mut c = n;
        c.resize(dd, T::zero());
        Ok(StrutModel { poly: [get(0), get(1), get(2)], a, c, z })
    }
}

/// A strut between generalized coordinates: relative displacement δ = L·x.
struct Mount<T> {
    l: Vec<T>,
    model: StrutModel<T>,
    label: String,
}

/// An output as a combination of positions, velocities, accelerations, strut states, inputs.
struct OutputDef<T> {
    name: &'static str,
    x: Vec<T>,
    v: Vec<T>,
    acc: Vec<T>,
    xi: Vec<T>,
    u: Vec<T>,
    /// For a strut's force: which strut (evaluated as Z(s)·δ in frequency responses).
    strut: Option<usize>,
}

/// The vehicle's second-order description before it is made first order.
struct Mechanics<T> {
    coords: Vec<&'static str>,
    inputs: Vec<&'static str>,
    mass: Mat<T>,
    damping: Mat<T>,
    stiffness: Mat<T>,
    e0: Mat<T>,
    e1: Mat<T>,
    mounts: Vec<Mount<T>>,
}

fn q<T: Scalar>(x: i64) -> T {
    T::from_i64(x)
}

/// The vehicle's second-order description and its outputs, in field `T`.
fn mechanics<T: Scalar>(
    vehicle: &Vehicle,
    strut: &impl Fn(&str) -> RationalFn,
) -> Result<(Mechanics<T>, Vec<OutputDef<T>>), CodegenError> {
    let field = |name: &str| vehicle.quantity(name);
    let cv = |x: &BigRational| T::from_rational(x);
    // The quantities every wheel of a quarter or roll-plane half car shares.
    let wheel =
        || (field("motion_ratio"), cv(field("tyre_stiffness")), cv(field("tyre_damping")), cv(field("unsprung_mass")));
    // Names come from the model's description; the equations below are in its order.
    let described = vehicle.model.description();
    match vehicle.model {
        VehicleModel::QuarterCar => {
            let body = cv(field("sprung_mass"));
            let (mr, ref kt, ref ct, ref mu) = wheel();
            let only = &vehicle.struts[0];
            // x = (zs, zu); u = (zr, fs).
            let mut mech = Mechanics {
                coords: described.coordinates.to_vec(),
                inputs: described.inputs.iter().map(|i| i.name).collect(),
                mass: diag(&[body.clone(), mu.clone()]),
                damping: diag(&[q(0), ct.clone()]),
                stiffness: diag(&[q(0), kt.clone()]),
                e0: from_rows(&[vec![q(0), q(1)], vec![kt.clone(), q(0)]]),
                e1: from_rows(&[vec![q(0), q(0)], vec![ct.clone(), q(0)]]),
                mounts: Vec::new(),
            };
            mech.mounts.push(Mount {
                l: vec![q(-1), q(1)],
                model: StrutModel::new(only, &strut(only), mr)?,
                label: "strut".into(),
            });
            let zero = || vec![q(0); 2];
            let unit = |i: usize| {
                let mut v = zero();
                v[i] = q(1);
                v
            };
            let outputs = vec![
                OutputDef { name: "zs", x: unit(0), v: zero(), acc: zero(), xi: vec![], u: vec![q(0); 2], strut: None },
                OutputDef {
                    name: "zs_acc",
                    x: zero(),
                    v: zero(),
                    acc: unit(0),
                    xi: vec![],
                    u: vec![q(0); 2],
                    strut: None,
                },
                OutputDef { name: "zu", x: unit(1), v: zero(), acc: zero(), xi: vec![], u: vec![q(0); 2], strut: None },
                OutputDef {
                    name: "travel",
                    x: vec![q(1), q(-1)],
                    v: zero(),
                    acc: zero(),
                    xi: vec![],
                    u: vec![q(0); 2],
                    strut: None,
                },
                OutputDef {
                    name: "tyre",
                    x: unit(1),
                    v: zero(),
                    acc: zero(),
                    xi: vec![],
                    u: vec![q(-1), q(0)],
                    strut: None,
                },
                strut_force(&mech, 0, "strut_force"),
            ];
            Ok((mech, outputs))
        }
        VehicleModel::HalfCar => {
            // x = (z, roll, zu_left, zu_right); body points z ∓ a·roll (roll > 0 lifts the right).
            let (body, inertia, half_track) =
                (cv(field("body_mass")), cv(field("roll_inertia")), cv(field("half_track")));
            let (mr, ref kt, ref ct, ref mu) = wheel();
            let (left, right) = (&vehicle.struts[0], &vehicle.struts[1]);
            let a = &half_track;
            let mut mech = Mechanics {
                coords: described.coordinates.to_vec(),
                inputs: described.inputs.iter().map(|i| i.name).collect(),
                mass: diag(&[body.clone(), inertia.clone(), mu.clone(), mu.clone()]),
                damping: diag(&[q(0), q(0), ct.clone(), ct.clone()]),
                stiffness: diag(&[q(0), q(0), kt.clone(), kt.clone()]),
                e0: from_rows(&[
                    vec![q(0), q(0), q(1), q(0)],
                    vec![q(0), q(0), q(0), q(1)],
                    vec![kt.clone(), q(0), q(0), q(0)],
                    vec![q(0), kt.clone(), q(0), q(0)],
                ]),
                e1: from_rows(&[
                    vec![q(0); 4],
                    vec![q(0); 4],
                    vec![ct.clone(), q(0), q(0), q(0)],
                    vec![q(0), ct.clone(), q(0), q(0)],
                ]),
                mounts: Vec::new(),
            };
            mech.mounts.push(Mount {
                l: vec![q(-1), a.clone(), q(1), q(0)],
                model: StrutModel::new(left, &strut(left), mr)?,
                label: "strut_left".into(),
            });
            mech.mounts.push(Mount {
                l: vec![q(-1), -a.clone(), q(0), q(1)],
                model: if right == left {
                    mech.mounts[0].model.clone()
                } else {
                    StrutModel::new(right, &strut(right), mr)?
                },
                label: "strut_right".into(),
            });
            let zero = || vec![q(0); 4];
            let unit = |i: usize| {
                let mut v = zero();
                v[i] = q(1);
                v
            };
            let none = || vec![q(0); 4];
            let outputs = vec![
                OutputDef { name: "z", x: unit(0), v: zero(), acc: zero(), xi: vec![], u: none(), strut: None },
                OutputDef { name: "z_acc", x: zero(), v: zero(), acc: unit(0), xi: vec![], u: none(), strut: None },
                OutputDef { name: "roll", x: unit(1), v: zero(), acc: zero(), xi: vec![], u: none(), strut: None },
                OutputDef { name: "roll_acc", x: zero(), v: zero(), acc: unit(1), xi: vec![], u: none(), strut: None },
                OutputDef {
                    name: "travel_left",
                    x: vec![q(1), -a.clone(), q(-1), q(0)],
                    v: zero(),
                    acc: zero(),
                    xi: vec![],
                    u: none(),
                    strut: None,
                },
                OutputDef {
                    name: "travel_right",
                    x: vec![q(1), a.clone(), q(0), q(-1)],
                    v: zero(),
                    acc: zero(),
                    xi: vec![],
                    u: none(),
                    strut: None,
                },
                OutputDef {
                    name: "tyre_left",
                    x: unit(2),
                    v: zero(),
                    acc: zero(),
                    xi: vec![],
                    u: vec![q(-1), q(0), q(0), q(0)],
                    strut: None,
                },
                OutputDef {
                    name: "tyre_right",
                    x: unit(3),
                    v: zero(),
                    acc: zero(),
                    xi: vec![],
                    u: vec![q(0), q(-1), q(0), q(0)],
                    strut: None,
                },
                strut_force(&mech, 0, "strut_force_left"),
                strut_force(&mech, 1, "strut_force_right"),
            ];
            Ok((mech, outputs))
        }
        VehicleModel::PitchCar => {
            // x = (z, pitch, zu_front, zu_rear); body points z + a·pitch (front) and
            // z − b·pitch (rear): pitch > 0 lifts the front.
            let (body, inertia) = (cv(field("body_mass")), cv(field("pitch_inertia")));
            let (a, b) = (cv(field("front_axle")), cv(field("rear_axle")));
            let (mf, mr_) = (cv(field("front_unsprung_mass")), cv(field("rear_unsprung_mass")));
            let (ktf, ktr) = (cv(field("front_tyre_stiffness")), cv(field("rear_tyre_stiffness")));
            let (ctf, ctr) = (cv(field("front_tyre_damping")), cv(field("rear_tyre_damping")));
            let (front, rear) = (&vehicle.struts[0], &vehicle.struts[1]);
            let mut mech = Mechanics {
                coords: described.coordinates.to_vec(),
                inputs: described.inputs.iter().map(|i| i.name).collect(),
                mass: diag(&[body, inertia, mf, mr_]),
                damping: diag(&[q(0), q(0), ctf.clone(), ctr.clone()]),
                stiffness: diag(&[q(0), q(0), ktf.clone(), ktr.clone()]),
                // u = (zr_front, zr_rear, fs, mp).
                e0: from_rows(&[
                    vec![q(0), q(0), q(1), q(0)],
                    vec![q(0), q(0), q(0), q(1)],
                    vec![ktf, q(0), q(0), q(0)],
                    vec![q(0), ktr, q(0), q(0)],
                ]),
                e1: from_rows(&[
                    vec![q(0); 4],
                    vec![q(0); 4],
                    vec![ctf, q(0), q(0), q(0)],
                    vec![q(0), ctr, q(0), q(0)],
                ]),
                mounts: Vec::new(),
            };
            mech.mounts.push(Mount {
                l: vec![q(-1), -a.clone(), q(1), q(0)],
                model: StrutModel::new(front, &strut(front), field("front_motion_ratio"))?,
                label: "strut_front".into(),
            });
            mech.mounts.push(Mount {
                l: vec![q(-1), b.clone(), q(0), q(1)],
                model: StrutModel::new(rear, &strut(rear), field("rear_motion_ratio"))?,
                label: "strut_rear".into(),
            });
            let (zero, unit) = (|| vec![q(0); 4], |i: usize| unit_vector(4, i));
            let output = |name, x, acc, u| OutputDef::linear(name, x, acc, u);
            let outputs = vec![
                output("z", unit(0), zero(), zero()),
                output("z_acc", zero(), unit(0), zero()),
                output("pitch", unit(1), zero(), zero()),
                output("pitch_acc", zero(), unit(1), zero()),
                output("zu_front", unit(2), zero(), zero()),
                output("zu_rear", unit(3), zero(), zero()),
                output("travel_front", vec![q(1), a.clone(), q(-1), q(0)], zero(), zero()),
                output("travel_rear", vec![q(1), -b.clone(), q(0), q(-1)], zero(), zero()),
                output("tyre_front", unit(2), zero(), vec![q(-1), q(0), q(0), q(0)]),
                output("tyre_rear", unit(3), zero(), vec![q(0), q(-1), q(0), q(0)]),
                strut_force(&mech, 0, "strut_force_front"),
                strut_force(&mech, 1, "strut_force_rear"),
            ];
            Ok((mech, outputs))
        }
        VehicleModel::FullCar => {
            // x = (z, pitch, roll, zu_fl, zu_fr, zu_rl, zu_rr). Body points: front
            // z + a·pitch, rear z − b·pitch; right + track/2·roll, left − (pitch > 0 lifts the
            // front, roll > 0 the right side).
            let (a, b) = (cv(field("front_axle")), cv(field("rear_axle")));
            let half = |t: &str| cv(&(field(t) / BigRational::from_integer(2.into())));
            let (tf, tr) = (half("front_track"), half("rear_track"));
            let n = 7;
            let point = |front: bool, right: bool| {
                let mut p = vec![q(0); n];
                p[0] = q(1);
                p[1] = if front { a.clone() } else { -b.clone() };
                let t = if front { tf.clone() } else { tr.clone() };
                p[2] = if right { t } else { -t };
                p
            };
            // The corners in the description's order, with their wheel coordinate.
            let corners = [(true, false, 3), (true, true, 4), (false, false, 5), (false, true, 6)];
            let axle = |front: bool, what: &str| field(&format!("{}_{what}", if front { "front" } else { "rear" }));
            let mut mass = vec![cv(field("body_mass")), cv(field("pitch_inertia")), cv(field("roll_inertia"))];
            let (mut kt, mut ct) = (vec![q(0); 3], vec![q(0); 3]);
            for &(front, _, _) in &corners {
                mass.push(cv(axle(front, "unsprung_mass")));
                kt.push(cv(axle(front, "tyre_stiffness")));
                ct.push(cv(axle(front, "tyre_damping")));
            }
            // u = (zr_fl, zr_fr, zr_rl, zr_rr, fs, mp, ms): each road under its corner, the
            // loads on heave, pitch and roll.
            let mut e0 = Mat::zeros(n, 7);
            let mut e1 = Mat::zeros(n, 7);
            for (c, &(_, _, w)) in corners.iter().enumerate() {
                e0.set(w, c, kt[w].clone());
                e1.set(w, c, ct[w].clone());
            }
            for body in 0..3 {
                e0.set(body, 4 + body, q(1));
            }
            let mut mech = Mechanics {
                coords: described.coordinates.to_vec(),
                inputs: described.inputs.iter().map(|i| i.name).collect(),
                mass: diag(&mass),
                damping: diag(&ct),
                stiffness: diag(&kt),
                e0,
                e1,
                mounts: Vec::new(),
            };
            // Each corner's strut: δ' = zu − body point (the travel's negative).
            let mount_l = |front: bool, right: bool, w: usize| {
                let mut l: Vec<T> = point(front, right).into_iter().map(|x| -x).collect();
                l[w] = q(1);
                l
            };
            let labels = ["strut_fl", "strut_fr", "strut_rl", "strut_rr"];
            for (c, &(front, right, w)) in corners.iter().enumerate() {
                let network = &vehicle.struts[c];
                let shared = (0..c).find(|&d| vehicle.struts[d] == *network && corners[d].0 == front);
                let model = match shared {
                    Some(d) => mech.mounts[d].model.clone(),
                    None => StrutModel::new(network, &strut(network), axle(front, "motion_ratio"))?,
                };
                mech.mounts.push(Mount { l: mount_l(front, right, w), model, label: labels[c].into() });
            }
            // Anti-roll bars: a rate K at the wheels acting on δ_L − δ_R, as a spring of K/2 on
            // that difference (so each wheel feels K·δ in pure roll, and nothing in heave).
            for (front, name) in [(true, "front_anti_roll"), (false, "rear_anti_roll")] {
                let rate = field(name);
                let device = vehicle.devices.get(name);
                if rate.is_zero() && device.is_none() {
                    continue;
                }
                let (left, right) = if front { (0, 1) } else { (2, 3) };
                let l: Vec<T> =
                    mech.mounts[left].l.iter().zip(&mech.mounts[right].l).map(|(x, y)| x.clone() - y.clone()).collect();
                // K/2 as an admittance: (K/2)/s for a rate, Q(s)/2 for a network (K = s·Q).
                let half = BigRational::new(1.into(), 2.into());
                let q_bar = match device {
                    Some(network) => strut(network).mul(&RationalFn::monomial(&half, 0)),
                    None => RationalFn::monomial(&(rate * half), -1),
                };
                let model = StrutModel::new(name, &q_bar, &BigRational::from_integer(1.into()))?;
                mech.mounts.push(Mount { l, model, label: name.into() });
            }
            let (zero, unit) = (|| vec![q(0); n], |i: usize| unit_vector(n, i));
            let output = |name, x, acc, u| OutputDef::linear(name, x, acc, u);
            let no_input = || vec![q(0); 7];
            let mut outputs = vec![
                output("z", unit(0), zero(), no_input()),
                output("z_acc", zero(), unit(0), no_input()),
                output("pitch", unit(1), zero(), no_input()),
                output("pitch_acc", zero(), unit(1), no_input()),
                output("roll", unit(2), zero(), no_input()),
                output("roll_acc", zero(), unit(2), no_input()),
            ];
            let corner_names = [
                ["zu_fl", "travel_fl", "tyre_fl", "strut_force_fl"],
                ["zu_fr", "travel_fr", "tyre_fr", "strut_force_fr"],
                ["zu_rl", "travel_rl", "tyre_rl", "strut_force_rl"],
                ["zu_rr", "travel_rr", "tyre_rr", "strut_force_rr"],
            ];
            for (c, &(_, _, w)) in corners.iter().enumerate() {
                outputs.push(output(corner_names[c][0], unit(w), zero(), no_input()));
            }
            for (c, &(front, right, w)) in corners.iter().enumerate() {
                let mut travel = point(front, right);
                travel[w] = q(-1);
                outputs.push(output(corner_names[c][1], travel, zero(), no_input()));
            }
            for (c, &(_, _, w)) in corners.iter().enumerate() {
                let mut road = no_input();
                road[c] = q(-1);
                outputs.push(output(corner_names[c][2], unit(w), zero(), road));
            }
            for (c, names) in corner_names.iter().enumerate() {
                outputs.push(strut_force(&mech, c, names[3]));
            }
            Ok((mech, outputs))
        }
    }
}

/// The `i`th unit vector of length `n`.
fn unit_vector<T: Scalar>(n: usize, i: usize) -> Vec<T> {
    let mut v = vec![q(0); n];
    v[i] = q(1);
    v
}

impl<T: Scalar> OutputDef<T> {
    /// An output that is a combination of positions `x`, accelerations `acc` and inputs `u`.
    fn linear(name: &'static str, x: Vec<T>, acc: Vec<T>, u: Vec<T>) -> OutputDef<T> {
        let v = vec![q(0); x.len()];
        OutputDef { name, x, v, acc, xi: vec![], u, strut: None }
    }
}

/// F = b∞ δ̈ + c∞ δ̇ + k∞ δ + C ξ for mount `index` of `mech`, whose inputs it takes (none
/// directly: the body loads reach it through the accelerations).
fn strut_force<T: Scalar>(mech: &Mechanics<T>, index: usize, name: &'static str) -> OutputDef<T> {
    let (m, all) = (&mech.mounts[index], &mech.mounts);
    let scale = |c: &T| m.l.iter().map(|x| x.clone() * c.clone()).collect::<Vec<_>>();
    let mut xi = Vec::new();
    for (i, other) in all.iter().enumerate() {
        if i == index {
            xi.extend(m.model.c.iter().cloned());
        } else {
            xi.extend(std::iter::repeat_n(q(0), other.model.c.len()));
        }
    }
    OutputDef {
        name,
        x: scale(&m.model.poly[0]),
        v: scale(&m.model.poly[1]),
        acc: scale(&m.model.poly[2]),
        xi,
        u: vec![q(0); mech.inputs.len()],
        strut: Some(index),
    }
}

/// `Ok` when a row of `len` coefficients has the `want` a model's shape gives it.
fn row_length(len: usize, want: usize) -> Result<(), mechnet_algebra::ShapeError> {
    if len == want {
        return Ok(());
    }
    let e = mechnet_algebra::ShapeError { left: (1, len), right: (1, want) };
    debug_assert!(false, "{e}");
    Err(e)
}

fn diag<T: Scalar>(d: &[T]) -> Mat<T> {
    let mut m = Mat::zeros(d.len(), d.len());
    for (i, x) in d.iter().enumerate() {
        m.set(i, i, x.clone());
    }
    m
}

fn from_rows<T: Scalar>(rows: &[Vec<T>]) -> Mat<T> {
    let mut m = Mat::zeros(rows.len(), rows[0].len());
    for (i, r) in rows.iter().enumerate() {
        for (j, x) in r.iter().enumerate() {
            m.set(i, j, x.clone());
        }
    }
    m
}

fn row<T: Scalar>(v: &[T]) -> Mat<T> {
    from_rows(&[v.to_vec()])
}

/// The four matrices and names of a model, in field `T`.
struct Assembled<T> {
    a: Mat<T>,
    b: Mat<T>,
    c: Mat<T>,
    d: Mat<T>,
    d_dot: Mat<T>,
    states: Vec<String>,
}

fn assemble<T: Scalar>(mech: &Mechanics<T>, outputs: &[OutputDef<T>]) -> Result<Assembled<T>, CodegenError> {
    let cv = |x: &T| x.clone();
    let cm = |m: &Mat<T>| m.clone();
    let cr = |v: &[T]| row(v);
    let n = mech.coords.len();
    let nu = mech.inputs.len();
    let (mut mass, mut damping, mut stiffness) = (cm(&mech.mass), cm(&mech.damping), cm(&mech.stiffness));
    let sizes: Vec<usize> = mech.mounts.iter().map(|m| m.model.c.len()).collect();
    let m_total: usize = sizes.iter().sum();
    let mut g: Mat<T> = Mat::zeros(n, m_total);
    let mut offset = 0;
    for (mount, &size) in mech.mounts.iter().zip(&sizes) {
        let mut llt: Mat<T> = Mat::zeros(n, n);
        for i in 0..n {
            for j in 0..n {
                llt.set(i, j, mount.l[i].clone() * mount.l[j].clone());
            }
        }
        stiffness = stiffness.add_scaled(&llt, &cv(&mount.model.poly[0]))?;
        damping = damping.add_scaled(&llt, &cv(&mount.model.poly[1]))?;
        mass = mass.add_scaled(&llt, &cv(&mount.model.poly[2]))?;
        // Generalized force −Lᵀ·(C ξ).
        for i in 0..n {
            for (k, ck) in mount.model.c.iter().enumerate() {
                g.set(i, offset + k, -(mount.l[i].clone() * ck.clone()));
            }
        }
        offset += size;
    }
    let minv = mass.inverse().ok_or_else(|| CodegenError::SingularMass(mech.mounts[0].label.clone()))?;
    let w = minv.mul(&cm(&mech.e1));
    let minus = -T::one();
    let e_eff = cm(&mech.e0).add_scaled(&damping.mul(&w), &minus)?;
    let ns = 2 * n + m_total;
    let mut a: Mat<T> = Mat::zeros(ns, ns);
    a.set_block(0, n, &Mat::identity(n));
    a.set_block(n, 0, &minv.mul(&stiffness).scale(&minus));
    a.set_block(n, n, &minv.mul(&damping).scale(&minus));
    a.set_block(n, 2 * n, &minv.mul(&g));
    let mut offset = 0;
    for (mount, &size) in mech.mounts.iter().zip(&sizes) {
        // ξ̇ = A ξ + e_m δ, δ = L x.
        a.set_block(2 * n + offset, 2 * n + offset, &cm(&mount.model.a));
        if size > 0 {
            for (j, lj) in mount.l.iter().enumerate() {
                a.set(2 * n + offset + size - 1, j, cv(lj));
            }
        }
        offset += size;
    }
    let mut b: Mat<T> = Mat::zeros(ns, nu);
    b.set_block(0, 0, &w);
    b.set_block(n, 0, &minv.mul(&e_eff));
    let p = outputs.len();
    let (mut c, mut d, mut d_dot): (Mat<T>, Mat<T>, Mat<T>) = (Mat::zeros(p, ns), Mat::zeros(p, nu), Mat::zeros(p, nu));
    let mk = minv.mul(&stiffness);
    let mc = minv.mul(&damping);
    let mg = minv.mul(&g);
    let me = minv.mul(&e_eff);
    for (r, o) in outputs.iter().enumerate() {
        // Each output's rows have the model's shape, whichever branch below reads them.
        row_length(o.x.len(), n)?;
        row_length(o.v.len(), n)?;
        row_length(o.acc.len(), n)?;
        row_length(o.u.len(), nu)?;
        if !o.xi.is_empty() {
            row_length(o.xi.len(), m_total)?;
        }
        if o.acc.iter().all(Zero::is_zero) && o.v.iter().all(Zero::is_zero) {
            // Positions and strut states only: the rows are the output's own coefficients.
            for (j, x) in o.x.iter().enumerate() {
                c.set(r, j, x.clone());
            }
            for (j, x) in o.xi.iter().enumerate() {
                c.set(r, 2 * n + j, x.clone());
            }
            for (j, x) in o.u.iter().enumerate() {
                d.set(r, j, x.clone());
            }
            continue;
        }
        let acc = cr(&o.acc);
        let x = cr(&o.x).add_scaled(&acc.mul(&mk), &minus)?;
        let v = cr(&o.v).add_scaled(&acc.mul(&mc), &minus)?;
        let xi_row = if o.xi.is_empty() { Mat::zeros(1, m_total) } else { cr(&o.xi) };
        let xi = xi_row.add_scaled(&acc.mul(&mg), &T::one())?;
        c.set_block(r, 0, &x);
        c.set_block(r, n, &v);
        if m_total > 0 {
            c.set_block(r, 2 * n, &xi);
        }
        let du = cr(&o.u).add_scaled(&cr(&o.v).mul(&w), &T::one())?.add_scaled(&acc.mul(&me), &T::one())?;
        d.set_block(r, 0, &du);
        d_dot.set_block(r, 0, &acc.mul(&w));
    }
    let mut states: Vec<String> = mech.coords.iter().map(|s| (*s).to_owned()).collect();
    states.extend(mech.coords.iter().map(|s| format!("{s}_dot")));
    for (mount, &size) in mech.mounts.iter().zip(&sizes) {
        states.extend((1..=size).map(|k| format!("{}_{k}", mount.label)));
    }
    Ok(Assembled { a, b, c, d, d_dot, states })
}

fn to_dmatrix(m: &Mat<f64>) -> DMatrix<f64> {
    DMatrix::from_row_slice(m.rows, m.cols, m.entries())
}

/// The largest condition number of the mass matrix accepted for an f64 model: its inverse then
/// keeps about four digits, and the pole certificate checks the rest.
pub const MAX_MASS_CONDITION: f64 = 1e12;

/// Builds the state-space model of a vehicle (in f64); `strut` gives each strut network's
/// exact Q(s).
pub fn build(vehicle: &Vehicle, strut: &impl Fn(&str) -> RationalFn) -> Result<StateSpace, CodegenError> {
    let (mech, outputs) = mechanics::<f64>(vehicle, &strut)?;
    // Whether the mass matrix (with the struts' b∞) is singular is an exact question: when
    // rounding could hide it (a large condition number), decide it in exact rationals.
    let n = mech.coords.len();
    let mut mass = mech.mass.clone();
    for mount in &mech.mounts {
        for i in 0..n {
            for j in 0..n {
                mass.add_at(i, j, &(mount.l[i] * mount.l[j] * mount.model.poly[2]));
            }
        }
    }
    let norm = |m: &Mat<f64>| m.entries().iter().fold(0.0f64, |a, x| a.max(x.abs()));
    let condition = mass.inverse().map_or(f64::INFINITY, |inv| norm(&mass) * norm(&inv));
    if condition.is_nan() || condition >= 1e10 {
        exact_state_matrix(vehicle, &strut)?;
        // Regular, exactly: whether f64 can still use it is a question of its conditioning.
        if condition.is_nan() || condition >= MAX_MASS_CONDITION {
            return Err(CodegenError::IllConditionedMass { condition });
        }
    }
    let m = assemble(&mech, &outputs)?;
    let dynamics = Dynamics {
        mass: mech.mass.clone(),
        damping: mech.damping.clone(),
        stiffness: mech.stiffness.clone(),
        e0: mech.e0.clone(),
        e1: mech.e1.clone(),
        struts: mech.mounts.iter().map(|m| (m.l.clone(), m.model.z.0.clone(), m.model.z.1.clone())).collect(),
        outputs: outputs.iter().map(|o| ([o.x.clone(), o.v.clone(), o.acc.clone(), o.u.clone()], o.strut)).collect(),
    };
    Ok(StateSpace {
        dynamics,
        a: to_dmatrix(&m.a),
        b: to_dmatrix(&m.b),
        c: to_dmatrix(&m.c),
        d: to_dmatrix(&m.d),
        d_dot: to_dmatrix(&m.d_dot),
        states: m.states,
        inputs: mech.inputs.iter().map(|s| (*s).to_owned()).collect(),
        outputs: outputs.iter().map(|o| o.name.to_owned()).collect(),
    })
}

/// The same model's state matrix in exact rationals, for exact verdicts.
pub fn exact_state_matrix(vehicle: &Vehicle, strut: &impl Fn(&str) -> RationalFn) -> Result<QMat, CodegenError> {
    let (mech, outputs) = mechanics::<BigRational>(vehicle, strut)?;
    Ok(assemble(&mech, &outputs)?.a)
}

/// The same model's A, B, C and D in exact rationals, for measures that f64 cannot resolve.
#[derive(Clone, Debug)]
pub struct ExactStateSpace {
    /// State matrix, n × n.
    pub a: QMat,
    /// Input matrix, n × m.
    pub b: QMat,
    /// Output matrix, p × n.
    pub c: QMat,
    /// Feedthrough, p × m.
    pub d: QMat,
}

/// The same model as [`build`]'s, in exact rationals.
pub fn exact_state_space(
    vehicle: &Vehicle,
    strut: &impl Fn(&str) -> RationalFn,
) -> Result<ExactStateSpace, CodegenError> {
    let (mech, outputs) = mechanics::<BigRational>(vehicle, strut)?;
    let m = assemble(&mech, &outputs)?;
    Ok(ExactStateSpace { a: m.a, b: m.b, c: m.c, d: m.d })
}

/// The SI unit of a model output, by name, for table and CSV headers and plot axes:
/// `m`, `m/s^2`, `rad`, `rad/s^2`, `N` (`None` for a name no model has).
pub fn output_unit(name: &str) -> Option<&'static str> {
    mechnet_network::models::any_output(name).map(|o| o.unit)
}

/// The SI unit of a model input, by name: road displacements (and modal road inputs such as
/// `heave`) in `m`, a body force in `N`, a body moment in `N*m` (`None` for a name no model
/// has).
pub fn input_unit(name: &str) -> Option<&'static str> {
    use mechnet_network::models::{any_input, any_mode};
    any_input(name).map(|i| i.unit()).or_else(|| any_mode(name).map(|_| "m"))
}

/// The unit of a frequency response from `input` to `output`: `m/m`, `(m/s^2)/m`.
pub fn response_unit(input: &str, output: &str) -> String {
    mechnet_network::models::gain_unit(output_unit(output).unwrap_or("SI"), input_unit(input).unwrap_or("SI"))
}

/// The physical dimension of a model output, by name (`None` for a name no model has).
pub fn output_dimension(name: &str) -> Option<mechnet_network::units::Dimension> {
    mechnet_network::models::any_output(name).map(|o| o.dimension)
}
