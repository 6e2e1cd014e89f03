//! Vehicle models as state space, generated for any strut admittance Q(s).
//!
//! Each strut's dynamic stiffness Z(s) = MR²·s·Q(s) (force per relative displacement) is
//! split into a polynomial part b∞s² + c∞s + k∞, which enters the mass, damping and stiffness
//! matrices, and a strictly proper rest R(s)/Dz(s) in lowest terms, realised minimally in
//! controllable canonical form with deg Dz internal strut states. The vehicle is then
//! M ẍ + C ẋ + K x = G ξ + E₀ u + E₁ u̇ (u̇ from tyre damping on the road input), made first
//! order with the state (x, ẋ − M⁻¹E₁u, ξ), so no input derivative enters the state equation.
//! Everything is built in exact rationals first: [`StateSpace::exact_a`] gives the exact
//! characteristic polynomial, and the f64 matrices are its rounding. The equations and sign
//! conventions are in `docs/models.md`.

use mechnet_algebra::{BigRational, QMat, RationalFn};
use mechnet_network::{Vehicle, VehicleModel};
use nalgebra::DMatrix;
use num_traits::{One, Zero};

/// The f64 matrix type of the models.
pub type Matrix = DMatrix<f64>;

/// Why a model could not be built.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum CodegenError {
    /// The strut's admittance grows faster than an inerter's (degree of N > degree of D + 1).
    #[error(
        "the admittance of strut `{0}` grows faster than b·s, so its force would depend on the third derivative of the travel"
    )]
    TooImproper(String),
    /// The mass matrix is singular (possible only with non-passive struts).
    #[error("the mass matrix is singular: strut `{0}` cancels a mass (a negative inertance?)")]
    SingularMass(String),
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
    /// The state matrix in exact rationals.
    pub exact_a: QMat,
    /// State names.
    pub states: Vec<String>,
    /// Input names.
    pub inputs: Vec<String>,
    /// Output names.
    pub outputs: Vec<String>,
}

impl StateSpace {
    /// The index of a named input.
    pub fn input(&self, name: &str) -> Option<usize> {
        self.inputs.iter().position(|n| n == name)
    }

    /// The index of a named output.
    pub fn output(&self, name: &str) -> Option<usize> {
        self.outputs.iter().position(|n| n == name)
    }
}

/// A strut's dynamic stiffness, split: polynomial part and minimal realisation of the rest.
struct StrutModel {
    /// k∞, c∞, b∞ (coefficients of s⁰, s¹, s² of the polynomial part).
    poly: [BigRational; 3],
    /// Companion matrix of the rest, m × m.
    a: QMat,
    /// Output row of the rest, 1 × m (input row is e_m).
    c: Vec<BigRational>,
}

impl StrutModel {
    fn new(name: &str, q: &RationalFn, motion_ratio: &BigRational) -> Result<StrutModel, CodegenError> {
        let z = q.mul(&RationalFn::monomial(&(motion_ratio * motion_ratio), 1));
        let to_q = |c: &[mechnet_algebra::BigInt]| -> Vec<BigRational> {
            c.iter().map(|x| BigRational::from_integer(x.clone())).collect()
        };
        let (mut n, d) = (to_q(z.num().coeffs()), to_q(z.den().coeffs()));
        let dd = d.len() - 1;
        let lead = d[dd].clone();
        let d: Vec<BigRational> = d.iter().map(|x| x / &lead).collect();
        for x in n.iter_mut() {
            *x /= &lead;
        }
        // Long division n = quotient·d + rest.
        let mut quotient = vec![BigRational::zero(); n.len().saturating_sub(dd).max(1)];
        while n.len() > dd && !n.is_empty() {
            let k = n.len() - 1 - dd;
            let t = n.last().cloned().expect("nonempty");
            for (i, dc) in d.iter().enumerate() {
                n[k + i] -= &t * dc;
            }
            quotient[k] = t;
            n.pop();
        }
        if quotient.len() > 3 && quotient[3..].iter().any(|x| !x.is_zero()) {
            return Err(CodegenError::TooImproper(name.to_owned()));
        }
        let get = |i: usize| quotient.get(i).cloned().unwrap_or_default();
        let mut a = QMat::zeros(dd, dd);
        for i in 0..dd.saturating_sub(1) {
            a.set(i, i + 1, BigRational::one());
        }
        for (j, dj) in d.iter().take(dd).enumerate() {
            a.set(dd - 1, j, -dj.clone());
        }
        let mut c = n;
        c.resize(dd, BigRational::zero());
        Ok(StrutModel { poly: [get(0), get(1), get(2)], a, c })
    }
}

/// A strut between generalized coordinates: relative displacement δ = L·x.
struct Mount {
    l: Vec<BigRational>,
    model: StrutModel,
    label: String,
}

/// An output as a combination of positions, velocities, accelerations, strut states, inputs.
struct OutputDef {
    name: &'static str,
    x: Vec<BigRational>,
    v: Vec<BigRational>,
    acc: Vec<BigRational>,
    xi: Vec<BigRational>,
    u: Vec<BigRational>,
}

/// The vehicle's second-order description before it is made first order.
struct Mechanics {
    coords: Vec<&'static str>,
    inputs: Vec<&'static str>,
    mass: QMat,
    damping: QMat,
    stiffness: QMat,
    e0: QMat,
    e1: QMat,
    mounts: Vec<Mount>,
}

fn q(x: i64) -> BigRational {
    BigRational::from_integer(x.into())
}

/// Builds the state-space model of a vehicle; `strut` gives each strut network's exact Q(s).
pub fn build(vehicle: &Vehicle, strut: impl Fn(&str) -> RationalFn) -> Result<StateSpace, CodegenError> {
    let mr = &vehicle.motion_ratio;
    let (kt, ct, mu) = (&vehicle.tyre_stiffness, &vehicle.tyre_damping, &vehicle.unsprung_mass);
    match vehicle.model {
        VehicleModel::QuarterCar => {
            // x = (zs, zu); u = (zr, fs).
            let mut mech = Mechanics {
                coords: vec!["zs", "zu"],
                inputs: vec!["zr", "fs"],
                mass: diag(&[vehicle.mass.clone(), mu.clone()]),
                damping: diag(&[q(0), ct.clone()]),
                stiffness: diag(&[q(0), kt.clone()]),
                e0: from_rows(&[vec![q(0), q(1)], vec![kt.clone(), q(0)]]),
                e1: from_rows(&[vec![q(0), q(0)], vec![ct.clone(), q(0)]]),
                mounts: Vec::new(),
            };
            mech.mounts.push(Mount {
                l: vec![q(-1), q(1)],
                model: StrutModel::new(&vehicle.strut_left, &strut(&vehicle.strut_left), mr)?,
                label: "strut".into(),
            });
            let zero = || vec![q(0); 2];
            let unit = |i: usize| {
                let mut v = zero();
                v[i] = q(1);
                v
            };
            let outputs = vec![
                OutputDef { name: "zs", x: unit(0), v: zero(), acc: zero(), xi: vec![], u: vec![q(0); 2] },
                OutputDef { name: "zs_acc", x: zero(), v: zero(), acc: unit(0), xi: vec![], u: vec![q(0); 2] },
                OutputDef { name: "zu", x: unit(1), v: zero(), acc: zero(), xi: vec![], u: vec![q(0); 2] },
                OutputDef {
                    name: "travel",
                    x: vec![q(1), q(-1)],
                    v: zero(),
                    acc: zero(),
                    xi: vec![],
                    u: vec![q(0); 2],
                },
                OutputDef { name: "tyre", x: unit(1), v: zero(), acc: zero(), xi: vec![], u: vec![q(-1), q(0)] },
                strut_force(&mech.mounts[0], 0, &mech.mounts, "strut_force"),
            ];
            assemble(&mech, outputs)
        }
        VehicleModel::HalfCar => {
            // x = (z, roll, zu_left, zu_right); body points z ∓ a·roll (roll > 0 lifts the right).
            let a = &vehicle.half_track;
            let mut mech = Mechanics {
                coords: vec!["z", "roll", "zu_left", "zu_right"],
                inputs: vec!["zr_left", "zr_right", "fs", "ms"],
                mass: diag(&[vehicle.mass.clone(), vehicle.roll_inertia.clone(), mu.clone(), mu.clone()]),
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
                model: StrutModel::new(&vehicle.strut_left, &strut(&vehicle.strut_left), mr)?,
                label: "strut_left".into(),
            });
            mech.mounts.push(Mount {
                l: vec![q(-1), -a.clone(), q(0), q(1)],
                model: StrutModel::new(&vehicle.strut_right, &strut(&vehicle.strut_right), mr)?,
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
                OutputDef { name: "z", x: unit(0), v: zero(), acc: zero(), xi: vec![], u: none() },
                OutputDef { name: "z_acc", x: zero(), v: zero(), acc: unit(0), xi: vec![], u: none() },
                OutputDef { name: "roll", x: unit(1), v: zero(), acc: zero(), xi: vec![], u: none() },
                OutputDef { name: "roll_acc", x: zero(), v: zero(), acc: unit(1), xi: vec![], u: none() },
                OutputDef {
                    name: "travel_left",
                    x: vec![q(1), -a.clone(), q(-1), q(0)],
                    v: zero(),
                    acc: zero(),
                    xi: vec![],
                    u: none(),
                },
                OutputDef {
                    name: "travel_right",
                    x: vec![q(1), a.clone(), q(0), q(-1)],
                    v: zero(),
                    acc: zero(),
                    xi: vec![],
                    u: none(),
                },
                OutputDef {
                    name: "tyre_left",
                    x: unit(2),
                    v: zero(),
                    acc: zero(),
                    xi: vec![],
                    u: vec![q(-1), q(0), q(0), q(0)],
                },
                OutputDef {
                    name: "tyre_right",
                    x: unit(3),
                    v: zero(),
                    acc: zero(),
                    xi: vec![],
                    u: vec![q(0), q(-1), q(0), q(0)],
                },
                strut_force(&mech.mounts[0], 0, &mech.mounts, "strut_force_left"),
                strut_force(&mech.mounts[1], 1, &mech.mounts, "strut_force_right"),
            ];
            assemble(&mech, outputs)
        }
    }
}

/// F = b∞ δ̈ + c∞ δ̇ + k∞ δ + C ξ for mount `index`.
fn strut_force(m: &Mount, index: usize, all: &[Mount], name: &'static str) -> OutputDef {
    let scale = |c: &BigRational| m.l.iter().map(|x| x * c).collect::<Vec<_>>();
    let mut xi = Vec::new();
    for (i, other) in all.iter().enumerate() {
        if i == index {
            xi.extend(m.model.c.iter().cloned());
        } else {
            xi.extend(std::iter::repeat_n(q(0), other.model.c.len()));
        }
    }
    let inputs = if all.len() == 1 { 2 } else { 4 };
    OutputDef {
        name,
        x: scale(&m.model.poly[0]),
        v: scale(&m.model.poly[1]),
        acc: scale(&m.model.poly[2]),
        xi,
        u: vec![q(0); inputs],
    }
}

fn diag(d: &[BigRational]) -> QMat {
    let mut m = QMat::zeros(d.len(), d.len());
    for (i, x) in d.iter().enumerate() {
        m.set(i, i, x.clone());
    }
    m
}

fn from_rows(rows: &[Vec<BigRational>]) -> QMat {
    let mut m = QMat::zeros(rows.len(), rows[0].len());
    for (i, r) in rows.iter().enumerate() {
        for (j, x) in r.iter().enumerate() {
            m.set(i, j, x.clone());
        }
    }
    m
}

fn row(v: &[BigRational]) -> QMat {
    from_rows(&[v.to_vec()])
}

fn to_dmatrix(m: &QMat) -> DMatrix<f64> {
    DMatrix::from_row_slice(m.rows, m.cols, &m.to_f64())
}

fn assemble(mech: &Mechanics, outputs: Vec<OutputDef>) -> Result<StateSpace, CodegenError> {
    let n = mech.coords.len();
    let nu = mech.inputs.len();
    let (mut mass, mut damping, mut stiffness) = (mech.mass.clone(), mech.damping.clone(), mech.stiffness.clone());
    let sizes: Vec<usize> = mech.mounts.iter().map(|m| m.model.c.len()).collect();
    let m_total: usize = sizes.iter().sum();
    let mut g = QMat::zeros(n, m_total);
    let mut offset = 0;
    for (mount, &size) in mech.mounts.iter().zip(&sizes) {
        let l = row(&mount.l);
        let mut llt = QMat::zeros(n, n);
        for i in 0..n {
            for j in 0..n {
                llt.set(i, j, &mount.l[i] * &mount.l[j]);
            }
        }
        stiffness = stiffness.add_scaled(&llt, &mount.model.poly[0]);
        damping = damping.add_scaled(&llt, &mount.model.poly[1]);
        mass = mass.add_scaled(&llt, &mount.model.poly[2]);
        // Generalized force −Lᵀ·(C ξ).
        for i in 0..n {
            for (k, ck) in mount.model.c.iter().enumerate() {
                g.set(i, offset + k, -(&mount.l[i] * ck));
            }
        }
        let _ = l;
        offset += size;
    }
    let minv = mass.inverse().ok_or_else(|| CodegenError::SingularMass(mech.mounts[0].label.clone()))?;
    let w = minv.mul(&mech.e1);
    let neg = |m: &QMat| m.scale(&q(-1));
    let e_eff = mech.e0.add_scaled(&damping.mul(&w), &q(-1));
    let ns = 2 * n + m_total;
    let mut a = QMat::zeros(ns, ns);
    a.set_block(0, n, &QMat::identity(n));
    a.set_block(n, 0, &neg(&minv.mul(&stiffness)));
    a.set_block(n, n, &neg(&minv.mul(&damping)));
    a.set_block(n, 2 * n, &minv.mul(&g));
    let mut offset = 0;
    for (mount, &size) in mech.mounts.iter().zip(&sizes) {
        // ξ̇ = A ξ + e_m δ, δ = L x.
        a.set_block(2 * n + offset, 2 * n + offset, &mount.model.a);
        if size > 0 {
            for (j, lj) in mount.l.iter().enumerate() {
                a.set(2 * n + offset + size - 1, j, lj.clone());
            }
        }
        offset += size;
    }
    let mut b = QMat::zeros(ns, nu);
    b.set_block(0, 0, &w);
    b.set_block(n, 0, &minv.mul(&e_eff));
    let p = outputs.len();
    let (mut c, mut d, mut d_dot) = (QMat::zeros(p, ns), QMat::zeros(p, nu), QMat::zeros(p, nu));
    let mk = minv.mul(&stiffness);
    let mc = minv.mul(&damping);
    let mg = minv.mul(&g);
    let me = minv.mul(&e_eff);
    for (r, o) in outputs.iter().enumerate() {
        let acc = row(&o.acc);
        let x = row(&o.x).add_scaled(&acc.mul(&mk), &q(-1));
        let v = row(&o.v).add_scaled(&acc.mul(&mc), &q(-1));
        let mut xi_row = QMat::zeros(1, m_total);
        if !o.xi.is_empty() {
            xi_row = row(&o.xi);
        }
        let xi = xi_row.add_scaled(&acc.mul(&mg), &q(1));
        c.set_block(r, 0, &x);
        c.set_block(r, n, &v);
        if m_total > 0 {
            c.set_block(r, 2 * n, &xi);
        }
        let du = row(&o.u).add_scaled(&row(&o.v).mul(&w), &q(1)).add_scaled(&acc.mul(&me), &q(1));
        d.set_block(r, 0, &du);
        d_dot.set_block(r, 0, &acc.mul(&w));
    }
    let mut states: Vec<String> = mech.coords.iter().map(|s| (*s).to_owned()).collect();
    states.extend(mech.coords.iter().map(|s| format!("{s}_dot")));
    for (mount, &size) in mech.mounts.iter().zip(&sizes) {
        states.extend((1..=size).map(|k| format!("{}_{k}", mount.label)));
    }
    Ok(StateSpace {
        a: to_dmatrix(&a),
        b: to_dmatrix(&b),
        c: to_dmatrix(&c),
        d: to_dmatrix(&d),
        d_dot: to_dmatrix(&d_dot),
        exact_a: a,
        states,
        inputs: mech.inputs.iter().map(|s| (*s).to_owned()).collect(),
        outputs: outputs.iter().map(|o| o.name.to_owned()).collect(),
    })
}
